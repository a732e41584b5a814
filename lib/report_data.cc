// Reading run directories for fullcycle-report, and the statistics of the table.
#include "lib/report_data.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

#include "lib/csv.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;
namespace {

// A CSV file with a header row, read whole.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  // The index of a column, empty when the file has none.
  std::optional<std::size_t> Find(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) return std::nullopt;
    return static_cast<std::size_t>(it - columns.begin());
  }

  // The index of a column the file must have.
  std::size_t Column(const fs::path& file, const std::string& name) const {
    if (const auto index = Find(name)) return *index;
    throw ReportError(file.string() + ": no column \"" + name + "\"");
  }
};

CsvTable ReadCsv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ReportError(file.string() + ": cannot open");
  CsvTable table;
  try {
    if (!ReadCsvRecord(in, table.columns)) throw ReportError(file.string() + ": empty file");
    std::vector<std::string> cells;
    while (ReadCsvRecord(in, cells)) {
      if (cells.size() == 1 && cells.front().empty()) continue;  // a blank line
      table.rows.push_back(cells);
      if (table.rows.back().size() != table.columns.size()) {
        throw ReportError(file.string() + ": row " + std::to_string(table.rows.size()) + " has " +
                          std::to_string(table.rows.back().size()) + " cells, the header " +
                          std::to_string(table.columns.size()));
      }
    }
  } catch (const ReportError&) {
    throw;
  } catch (const std::runtime_error& e) {  // from ReadCsvRecord
    throw ReportError(file.string() + ": " + e.what());
  }
  return table;
}

// `text` as a number if all of it is one.
std::optional<double> WholeNumber(const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    return used == text.size() ? std::optional<double>(value) : std::nullopt;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
}

double ParseDouble(const fs::path& file, const std::string& column, const std::string& text) {
  if (const std::optional<double> value = WholeNumber(text)) return *value;
  throw ReportError(file.string() + ": column " + column + ": not a number: \"" + text + "\"");
}

RunSummary ReadSummary(const fs::path& file) {
  const CsvTable table = ReadCsv(file);
  if (table.rows.size() != 1) throw ReportError(file.string() + ": expected one data row");
  const auto& row = table.rows.front();
  auto number = [&](const std::string& column) {
    return ParseDouble(file, column, row[table.Column(file, column)]);
  };
  RunSummary s;
  s.alp = number("alp");
  const std::string& fse = row[table.Column(file, "fse")];
  if (!fse.empty()) s.fse = ParseDouble(file, "fse", fse);
  s.asp = number("asp");
  s.rr = number("rr");
  s.sr = number("sr");
  s.episodes = static_cast<std::int64_t>(number("episodes"));
  s.successes = static_cast<std::int64_t>(number("successes"));
  s.updates = static_cast<std::int64_t>(number("updates"));
  s.wall_seconds = number("wall_seconds");
  return s;
}

std::vector<EpisodePoint> ReadEpisodes(const fs::path& file) {
  const CsvTable table = ReadCsv(file);
  const auto column = [&](const std::string& name) { return table.Column(file, name); };
  const std::size_t phase = column("phase");
  const std::size_t reward = column("return");
  const std::size_t loss = column("mean_loss");
  const std::size_t speed = column("mean_speed");
  const std::size_t steps = column("steps");
  const std::size_t reasonable = column("reasonable_actions");
  const std::size_t crashed = column("crashed");
  const auto offroad = table.Find("offroad_steps");
  const auto truncated = table.Find("truncated");
  const auto number = [&](const std::vector<std::string>& row, std::size_t index) {
    return ParseDouble(file, table.columns[index], row[index]);
  };
  std::vector<EpisodePoint> points;
  for (const auto& row : table.rows) {
    if (row[phase] != "train") continue;
    EpisodePoint p;
    p.reward = number(row, reward);
    p.loss = number(row, loss);
    p.speed = number(row, speed);
    p.steps = static_cast<std::int64_t>(number(row, steps));
    p.reasonable_actions = static_cast<std::int64_t>(number(row, reasonable));
    p.crashed = number(row, crashed) != 0.0;
    if (offroad) p.offroad_steps = static_cast<std::int64_t>(number(row, *offroad));
    if (truncated) p.truncated = number(row, *truncated) != 0.0;
    points.push_back(p);
  }
  return points;
}

std::vector<EvalRow> ReadEvalMatrix(const fs::path& file) {
  const CsvTable table = ReadCsv(file);
  std::vector<EvalRow> rows;
  for (const auto& row : table.rows) {
    const auto number = [&](const std::string& column) {
      return ParseDouble(file, column, row[table.Column(file, column)]);
    };
    EvalRow r;
    r.test_setting = row[table.Column(file, "test_setting")];
    r.episodes = static_cast<std::int64_t>(number("episodes"));
    r.alp = number("alp");
    r.asp = number("asp");
    r.successes = static_cast<std::int64_t>(number("successes"));
    rows.push_back(r);
  }
  return rows;
}

std::string LastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

template <typename T>
T ConfigValue(const YAML::Node& root, const fs::path& file, const char* section, const char* key) {
  const YAML::Node node = section ? root[section][key] : root[key];
  if (!node) {
    throw ReportError(file.string() + ": " + (section ? std::string(section) + "." : "") + key +
                      ": missing (not a fullcycle-train config.yaml?)");
  }
  return node.as<T>();
}

}  // namespace

std::string AttackSetting(const std::vector<std::string>& attack_types) {
  const std::set<std::string> types(attack_types.begin(), attack_types.end());
  if (types.empty()) return "none";
  if (types == std::set<std::string>{"action", "observation", "reward"}) return "fullcycle";
  if (types.size() == 1 && attack_types.size() == 1) return *types.begin();
  std::string custom = "custom:";
  for (std::size_t i = 0; i < attack_types.size(); ++i) {
    custom += (i ? "+" : "") + attack_types[i];
  }
  return custom;
}

RunRecord ReadRun(const fs::path& dir) {
  const fs::path config_file = dir / "config.yaml";
  RunRecord run;
  run.dir = dir;
  YAML::Node root;
  try {
    root = YAML::LoadFile(config_file.string());
    run.name = ConfigValue<std::string>(root, config_file, nullptr, "name");
    run.seed = ConfigValue<std::uint64_t>(root, config_file, nullptr, "seed");
    run.algorithm = ConfigValue<std::string>(root, config_file, "agent", "algorithm");
    run.updates_budget = ConfigValue<std::int64_t>(root, config_file, "agent", "updates");
    std::vector<std::string> types;
    for (const auto& attack : root["attacks"]) types.push_back(attack["type"].as<std::string>());
    run.setting = AttackSetting(types);
  } catch (const YAML::Exception& e) {
    throw ReportError(config_file.string() + ": " + e.what());
  }
  if (fs::exists(dir / "summary.csv")) {
    run.summary = ReadSummary(dir / "summary.csv");
    run.episodes = ReadEpisodes(dir / "episodes.csv");
    if (fs::exists(dir / "eval_matrix.csv")) run.eval = ReadEvalMatrix(dir / "eval_matrix.csv");
  } else {
    // A run that failed before training wrote its error only to the sweep's log of the run.
    run.last_log_line = LastLine(dir / "train.log");
    const fs::path sweep_log = dir.parent_path() / "logs" / (dir.filename().string() + ".log");
    if (fs::exists(sweep_log)) run.last_log_line = LastLine(sweep_log);
    if (fs::exists(dir / "failed.txt")) run.failure = LastLine(dir / "failed.txt");
  }
  return run;
}

std::vector<RunRecord> FindRuns(const std::vector<fs::path>& inputs) {
  std::vector<RunRecord> runs;
  for (const fs::path& input : inputs) {
    if (!fs::is_directory(input)) throw ReportError(input.string() + ": not a directory");
    if (fs::exists(input / "config.yaml")) {
      runs.push_back(ReadRun(input));
      continue;
    }
    std::vector<fs::path> dirs;
    for (const auto& entry : fs::directory_iterator(input)) {
      if (entry.is_directory() && fs::exists(entry.path() / "config.yaml")) {
        dirs.push_back(entry.path());
      }
    }
    if (dirs.empty()) {
      throw ReportError(input.string() +
                        ": holds no run (no config.yaml in it or in its subdirectories)");
    }
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& dir : dirs) runs.push_back(ReadRun(dir));
  }
  return runs;
}

std::vector<SweepGap> FindSweepGaps(const std::vector<fs::path>& inputs) {
  std::vector<SweepGap> gaps;
  for (const fs::path& input : inputs) {
    const fs::path logs = input / "logs";
    if (!fs::is_directory(logs)) continue;
    std::vector<std::string> runs;
    for (const auto& entry : fs::directory_iterator(logs)) {
      if (entry.path().extension() != ".settings") continue;
      const std::string run = entry.path().stem().string();
      if (!fs::exists(input / run / "config.yaml")) runs.push_back(run);
    }
    std::sort(runs.begin(), runs.end());
    for (const std::string& run : runs) {
      const fs::path log = logs / (run + ".log");
      gaps.push_back({run, fs::exists(log), LastLine(log)});
    }
  }
  return gaps;
}

const std::vector<std::string>& PaperAlgorithms() {
  static const std::vector<std::string> names = {"dqn", "double_dqn", "dueling_dqn"};
  return names;
}

const std::vector<std::string>& PaperSettings() {
  static const std::vector<std::string> names = {"none", "reward", "observation", "action",
                                                 "fullcycle"};
  return names;
}

namespace {

// Table 2's spelling of the algorithms and settings; anything else keeps its own name.
std::string Label(const std::string& name) {
  static const std::map<std::string, std::string> labels = {
      {"dqn", "DQN"},
      {"double_dqn", "DDQN"},
      {"dueling_dqn", "DuDQN"},
      {"none", "No Attack"},
      {"reward", "Reward Attack"},
      {"observation", "Observation Attack"},
      {"action", "Action Attack"},
      {"fullcycle", "FullCycle Attack"},
  };
  const auto it = labels.find(name);
  return it == labels.end() ? name : it->second;
}

}  // namespace

std::string AlgorithmLabel(const std::string& algorithm) { return Label(algorithm); }

std::string SettingLabel(const std::string& setting) { return Label(setting); }

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {"alp", "fse", "asp", "rr", "sr"};
  return names;
}

std::optional<double> MetricValue(const RunSummary& s, const std::string& metric) {
  if (metric == "alp") return s.alp;
  if (metric == "fse") return s.fse;
  if (metric == "asp") return s.asp;
  if (metric == "rr") return s.rr;
  if (metric == "sr") return s.sr;
  throw std::invalid_argument("unknown metric " + metric);
}

std::optional<double> PaperValue(const std::string& algorithm, const std::string& setting,
                                 const std::string& metric) {
  // Table 2 of the paper: per setting, DQN / DDQN / DuDQN x ALP, FSE, ASP, RR, SR.
  static const std::map<std::string, std::array<double, 15>> table2 = {
      {"none",
       {40.33, 125, 30.36, 93.67, 43.92, 40.18, 100, 30.47, 100, 43.67, 41.41, 214, 30.55, 100,
        49.19}},
      {"reward",
       {50.40, 146, 28.20, 100, 34.85, 46.27, 258, 29.07, 93.49, 45.53, 41.16, 1045, 29.33, 92.82,
        41.39}},
      {"observation",
       {15.49, 55, 28.90, 90.99, 0.6, 15.67, 127, 29.08, 89.88, 0.64, 15.35, 540, 27.34, 83.47,
        0.5}},
      {"action",
       {39.33, 789, 29.57, 93.08, 13.02, 38.62, 1443, 29.60, 88.76, 5.72, 31.25, 5478, 28.83, 88.01,
        2.19}},
      {"fullcycle",
       {21.94, 1449, 27.57, 100, 0.07, 21.30, 2388, 26.94, 100, 0.05, 19.85, 2042, 26.67, 82.4,
        0.05}},
  };
  const auto& algorithms = PaperAlgorithms();
  const auto& metrics = MetricNames();
  const auto row = table2.find(setting);
  const auto a = std::find(algorithms.begin(), algorithms.end(), algorithm);
  const auto m = std::find(metrics.begin(), metrics.end(), metric);
  if (row == table2.end() || a == algorithms.end() || m == metrics.end()) return std::nullopt;
  const auto column =
      static_cast<std::size_t>((a - algorithms.begin()) * 5 + (m - metrics.begin()));
  return row->second[column];
}

double StudentT975(std::size_t dof) {
  static constexpr std::array<double, 30> kTable = {
      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof == 0) throw std::invalid_argument("StudentT975: dof must be >= 1");
  if (dof <= kTable.size()) return kTable[dof - 1];
  // Large dof: the normal quantile plus the first Cornish-Fisher term (error < 0.005).
  const double z = 1.959964;
  return z + (z * z * z + z) / (4.0 * static_cast<double>(dof));
}

MeanCi MeanAndCi(const std::vector<double>& values) {
  MeanCi out;
  out.n = values.size();
  if (values.empty()) return out;
  const double n = static_cast<double>(values.size());
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() < 2) return out;
  double squares = 0.0;
  for (const double v : values) squares += (v - out.mean) * (v - out.mean);
  out.sd = std::sqrt(squares / (n - 1.0));
  out.ci95 = StudentT975(values.size() - 1) * *out.sd / std::sqrt(n);
  return out;
}

std::map<CellKey, CellRuns> GroupRuns(const std::vector<RunRecord>& runs) {
  std::map<CellKey, CellRuns> cells;
  for (const RunRecord& run : runs) {
    CellRuns& cell = cells[{run.algorithm, run.setting}];
    (run.summary ? cell.finished : cell.unfinished).push_back(&run);
  }
  return cells;
}

}  // namespace fullcycle::lib
