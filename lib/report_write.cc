// fullcycle-report's outputs: table.md, table.csv, runs.csv and the learning curves.
#include "lib/report_write.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "lib/csv.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;
namespace {

// The authors' Draw.py colours per setting (docs/authors-code.md §6).
const char* SettingColour(const std::string& setting) {
  if (setting == "none") return "#77AE43";
  if (setting == "reward") return "#edb021";
  if (setting == "observation") return "#1072BD";
  if (setting == "action") return "#d7592c";
  if (setting == "fullcycle") return "#7f318d";
  return "#555555";
}

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::ofstream OpenOut(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw ReportError(file.string() + ": cannot write");
  return out;
}

// The paper's names in its order, then any others the cells have (keys' first or second part).
template <std::string CellKey::*Part>
std::vector<std::string> NamesInOrder(const std::map<CellKey, CellRuns>& cells,
                                      std::vector<std::string> names) {
  for (const auto& entry : cells) {
    const std::string& name = entry.first.*Part;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

// A metric's values over a cell's finished runs (FSE only from runs with a success).
std::vector<double> CellValues(const CellRuns& cell, const std::string& metric) {
  std::vector<double> values;
  for (const RunRecord* run : cell.finished) {
    if (const auto v = MetricValue(*run->summary, metric)) values.push_back(*v);
  }
  return values;
}

std::string CellText(const CellRuns* cell, const std::string& metric) {
  if (!cell || cell->finished.empty()) return "—";
  const std::vector<double> values = CellValues(*cell, metric);
  if (values.empty()) return "none";  // FSE: no run had a success
  const int digits = metric == "fse" ? 0 : 2;
  const MeanCi stats = MeanAndCi(values);
  std::string text = Fixed(stats.mean, digits);
  if (stats.ci95) text += " ± " + Fixed(*stats.ci95, digits);
  if (values.size() < cell->finished.size()) {
    text +=
        " (" + std::to_string(values.size()) + "/" + std::to_string(cell->finished.size()) + ")";
  }
  return text;
}

std::string PaperText(const std::string& algorithm, const std::string& setting,
                      const std::string& metric) {
  const auto value = PaperValue(algorithm, setting, metric);
  if (!value) return "";
  return metric == "fse" ? Fixed(*value, 0) : Fixed(*value, 2);
}

void WriteMarkdown(const std::vector<RunRecord>& runs, const std::map<CellKey, CellRuns>& cells,
                   const std::vector<std::string>& missing, const std::vector<SweepGap>& gaps,
                   const ReportOptions& options) {
  std::ofstream md = OpenOut(options.out_dir / "table.md");
  const auto algorithms = NamesInOrder<&CellKey::first>(cells, PaperAlgorithms());
  const auto settings = NamesInOrder<&CellKey::second>(cells, PaperSettings());
  std::set<std::uint64_t> seeds;
  std::set<std::int64_t> budgets;
  std::size_t finished = 0;
  for (const RunRecord& run : runs) {
    seeds.insert(run.seed);
    budgets.insert(run.updates_budget);
    if (run.summary) ++finished;
  }
  md << "# FullCycle report\n\n";
  md << "Inputs:";
  for (const std::string& input : options.inputs) md << " `" << input << "`";
  md << "\n\n"
     << runs.size() << " runs, " << finished << " finished, " << runs.size() - finished
     << " unfinished; seeds:";
  for (const auto seed : seeds) md << " " << seed;
  md << "; update budget:";
  for (const auto budget : budgets) md << " " << budget;
  if (budgets.size() > 1) md << " (**mixed budgets in one table**)";
  md << ".\n\n"
     << "Ours: mean ± 95% confidence half-width over seeds (Student t; no interval with one "
        "seed); `—` no finished run; FSE averages only the seeds with a success (k/n when not "
        "all, so it is conditional on success), `none` if no seed had one. Paper: Table 2 of the "
        "FullCycle paper. ASP is in m/s (the "
        "paper's column says km/h, but the authors' code reports m/s).\n\n";
  md << "| Setting | |";
  for (const auto& a : algorithms) {
    for (const auto& m : MetricNames()) {
      std::string upper = m;
      std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
      md << " " << AlgorithmLabel(a) << " " << upper << " |";
    }
  }
  md << "\n|---|---|";
  for (std::size_t i = 0; i < algorithms.size() * MetricNames().size(); ++i) md << "---:|";
  md << "\n";
  for (const auto& setting : settings) {
    md << "| " << SettingLabel(setting) << " | ours |";
    for (const auto& a : algorithms) {
      const auto it = cells.find({a, setting});
      const CellRuns* cell = it == cells.end() ? nullptr : &it->second;
      for (const auto& m : MetricNames()) md << " " << CellText(cell, m) << " |";
    }
    md << "\n|  | paper |";
    for (const auto& a : algorithms) {
      for (const auto& m : MetricNames()) md << " " << PaperText(a, setting, m) << " |";
    }
    md << "\n";
  }
  md << "\n## Runs per cell\n\n";
  for (const auto& [key, cell] : cells) {
    md << "- " << AlgorithmLabel(key.first) << " x " << SettingLabel(key.second) << ": "
       << cell.finished.size() << " finished";
    if (!cell.unfinished.empty()) md << ", " << cell.unfinished.size() << " unfinished";
    md << " (";
    for (std::size_t i = 0; i < cell.finished.size(); ++i) {
      md << (i ? ", " : "") << cell.finished[i]->name << " seed " << cell.finished[i]->seed;
    }
    md << ")\n";
    std::set<std::string> cell_names;
    std::set<std::int64_t> cell_budgets;
    for (const RunRecord* run : cell.finished) {
      cell_names.insert(run->name);
      cell_budgets.insert(run->updates_budget);
    }
    if (cell_names.size() > 1 || cell_budgets.size() > 1) {
      md << "  - **pools " << cell_names.size() << " configs and " << cell_budgets.size()
         << " update budgets**: report them from separate directories to compare like with "
            "like\n";
    }
    std::set<std::uint64_t> cell_seeds;
    for (const RunRecord* run : cell.finished) {
      if (!cell_seeds.insert(run->seed).second) {
        md << "  - **seed " << run->seed << " appears more than once** (`" << run->dir.string()
           << "`): the same run in two inputs?\n";
      }
    }
  }
  if (!gaps.empty()) {
    md << "\n## Failed sweep runs (launched, no run directory)\n\n";
    for (const SweepGap& gap : gaps) {
      md << "- " << gap.run << ": last log line: `" << gap.last_log_line << "`\n";
    }
  }
  if (!missing.empty()) {
    md << "\n## Missing runs (no run directory)\n\n";
    for (const auto& line : missing) md << "- " << line << "\n";
  }
  bool any_unfinished = false;
  for (const RunRecord& run : runs) {
    if (run.summary) continue;
    if (!any_unfinished) md << "\n## Unfinished runs (no summary.csv)\n\n";
    any_unfinished = true;
    if (!run.failure.empty()) {
      md << "- `" << run.dir.string() << "`: failed: `" << run.failure << "`\n";
    } else {
      md << "- `" << run.dir.string() << "`: last log line: `" << run.last_log_line << "`\n";
    }
  }
}

void WriteTableCsv(const std::map<CellKey, CellRuns>& cells, const fs::path& file) {
  CsvWriter csv(file.string(),
                {"algorithm", "setting", "metric", "runs", "n", "mean", "ci95", "paper"});
  for (const auto& [key, cell] : cells) {
    for (const auto& metric : MetricNames()) {
      const std::vector<double> values = CellValues(cell, metric);
      const MeanCi stats = MeanAndCi(values);
      csv.Add(key.first).Add(key.second).Add(metric);
      csv.Add(static_cast<std::int64_t>(cell.finished.size()));
      csv.Add(static_cast<std::int64_t>(stats.n));
      csv.Add(stats.n > 0 ? std::optional<double>(stats.mean) : std::nullopt);
      csv.Add(stats.ci95).Add(PaperValue(key.first, key.second, metric));
      csv.EndRow();
    }
  }
}

void WriteRunsCsv(const std::vector<RunRecord>& runs, const fs::path& file) {
  CsvWriter csv(file.string(),
                {"dir", "name", "algorithm", "setting", "seed", "status", "updates_budget", "alp",
                 "fse", "asp", "rr", "sr", "episodes", "wall_seconds"});
  for (const RunRecord& run : runs) {
    csv.Add(run.dir.string()).Add(run.name).Add(run.algorithm).Add(run.setting);
    csv.Add(static_cast<std::int64_t>(run.seed));
    csv.Add(std::string(run.summary ? "finished" : run.failure.empty() ? "unfinished" : "failed"));
    csv.Add(run.updates_budget);
    if (!run.summary) {
      for (int i = 0; i < 7; ++i) csv.AddEmpty();
      csv.EndRow();
      continue;
    }
    const RunSummary& s = *run.summary;
    csv.Add(s.alp).Add(s.fse).Add(s.asp).Add(s.rr).Add(s.sr).Add(s.episodes).Add(s.wall_seconds);
    csv.EndRow();
  }
}

std::string CurveFileName(const CellKey& key) {
  std::string name = key.first + "_" + key.second;
  std::replace_if(
      name.begin(), name.end(), [](char c) { return c == ':' || c == '+'; }, '-');
  return "curves/" + name + ".dat";
}

// Shell single-quoting.
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Writes the curves' data and fig4.gp; runs gnuplot if asked and found.
void WriteCurves(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options,
                 ReportSummary& summary) {
  fs::create_directories(options.out_dir / "curves");
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> files;  // per algorithm
  for (const auto& [key, cell] : cells) {
    const std::vector<EpisodePoint> curve = CellCurve(cell, options.smooth);
    if (curve.empty()) continue;
    const std::string file = CurveFileName(key);
    std::ofstream dat = OpenOut(options.out_dir / file);
    dat << "# " << AlgorithmLabel(key.first) << " x " << SettingLabel(key.second) << ": mean of "
        << cell.finished.size() << " seed(s), trailing mean over " << options.smooth
        << " episodes\n# episode reward loss speed\n";
    for (std::size_t i = 0; i < curve.size(); ++i) {
      dat << i << " " << curve[i].reward << " " << curve[i].loss << " " << curve[i].speed << "\n";
    }
    files[key.first].push_back({key.second, file});
  }
  const auto& order = PaperSettings();
  auto rank = [&order](const std::string& setting) {
    return std::find(order.begin(), order.end(), setting) - order.begin();
  };
  for (auto& [algorithm, entries] : files) {
    std::stable_sort(entries.begin(), entries.end(), [&rank](const auto& a, const auto& b) {
      return rank(a.first) < rank(b.first);
    });
  }
  if (files.empty()) {
    summary.plot_problem = "no finished run with post-warm-up episodes";
    return;
  }
  const bool cairo =
      options.plots && std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;
  const std::string terminal = cairo ? "pngcairo" : "png";
  const char* metrics[3][3] = {{"reward", "2", "Reward per episode"},
                               {"loss", "3", "Mean loss per episode"},
                               {"speed", "4", "Mean speed per episode [m/s]"}};
  std::ofstream gp = OpenOut(options.out_dir / "fig4.gp");
  gp << "# Fig. 4-style learning curves; run `gnuplot fig4.gp` in this directory.\n"
     << "set key outside top center horizontal\nset grid\nset xlabel 'Episode (after warm-up)'\n";
  auto plot_line = [&](const std::string& algorithm, int column) {
    std::string line = "plot ";
    bool first = true;
    for (const auto& [setting, file] : files[algorithm]) {
      line += std::string(first ? "" : ", ") + "'" + file + "' using 1:" + std::to_string(column) +
              " with lines lw 2 lc rgb '" + SettingColour(setting) + "' title '" +
              SettingLabel(setting) + "'";
      first = false;
    }
    return line + "\n";
  };
  // Columns in Table 2's order; the loss on a log scale (its first episodes are orders larger).
  std::vector<std::string> algorithms;
  for (const auto& name : NamesInOrder<&CellKey::first>(cells, PaperAlgorithms())) {
    if (files.count(name)) algorithms.push_back(name);
  }
  auto panel = [&](const std::string& algorithm, const char* const* metric, const char* ylabel) {
    gp << "set title '" << AlgorithmLabel(algorithm) << ": " << metric[2] << "'\nset ylabel '"
       << ylabel << "'\n"
       << (std::string(metric[0]) == "loss" ? "set logscale y\n" : "unset logscale y\n")
       << plot_line(algorithm, std::stoi(metric[1]));
  };
  for (const auto& algorithm : algorithms) {
    for (const auto& metric : metrics) {
      const std::string png = "curves/" + algorithm + "_" + metric[0] + ".png";
      gp << "set terminal " << terminal << " size 800,500\nset output '" << png << "'\n";
      panel(algorithm, metric, metric[2]);
      gp << "unset output\n";
      summary.pngs.push_back(options.out_dir / png);
    }
  }
  gp << "set terminal " << terminal << " size " << 600 * algorithms.size() << ",1200\n"
     << "set output 'fig4.png'\nset multiplot layout 3," << algorithms.size() << "\n";
  for (const auto& metric : metrics) {
    for (const auto& algorithm : algorithms) panel(algorithm, metric, metric[0]);
  }
  gp << "unset multiplot\nunset output\n";
  gp.close();
  summary.pngs.push_back(options.out_dir / "fig4.png");
  if (!options.plots) {
    summary.pngs.clear();
    summary.plot_problem = "plots not requested (--no-plots)";
  } else if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    summary.pngs.clear();
    summary.plot_problem = "gnuplot not found (install gnuplot-nox); fig4.gp and curves/ written";
  } else if (std::system(("cd " + Quote(options.out_dir.string()) +
                          " && gnuplot fig4.gp > gnuplot.log 2>&1")
                             .c_str()) != 0) {
    summary.pngs.clear();
    summary.plot_problem = "gnuplot failed, see " + (options.out_dir / "gnuplot.log").string();
  }
}

}  // namespace

std::vector<std::string> MissingRuns(const std::vector<RunRecord>& runs) {
  std::set<std::uint64_t> seeds;
  std::set<std::tuple<std::string, std::string, std::uint64_t>> present;
  for (const RunRecord& run : runs) {
    seeds.insert(run.seed);
    present.insert({run.algorithm, run.setting, run.seed});
  }
  std::vector<std::string> missing;
  for (const auto& setting : PaperSettings()) {
    for (const auto& algorithm : PaperAlgorithms()) {
      for (const auto seed : seeds) {
        if (present.count({algorithm, setting, seed})) continue;
        missing.push_back(AlgorithmLabel(algorithm) + " x " + SettingLabel(setting) + ", seed " +
                          std::to_string(seed));
      }
    }
  }
  return missing;
}

std::vector<EpisodePoint> CellCurve(const CellRuns& cell, int window) {
  std::size_t length = 0;
  bool first = true;
  for (const RunRecord* run : cell.finished) {
    length = first ? run->episodes.size() : std::min(length, run->episodes.size());
    first = false;
  }
  std::vector<EpisodePoint> mean(length);
  for (const RunRecord* run : cell.finished) {
    for (std::size_t i = 0; i < length; ++i) {
      mean[i].reward += run->episodes[i].reward / static_cast<double>(cell.finished.size());
      mean[i].loss += run->episodes[i].loss / static_cast<double>(cell.finished.size());
      mean[i].speed += run->episodes[i].speed / static_cast<double>(cell.finished.size());
    }
  }
  std::vector<EpisodePoint> smooth(length);
  EpisodePoint sum;
  const auto w = static_cast<std::size_t>(std::max(window, 1));
  for (std::size_t i = 0; i < length; ++i) {
    sum.reward += mean[i].reward;
    sum.loss += mean[i].loss;
    sum.speed += mean[i].speed;
    if (i >= w) {
      sum.reward -= mean[i - w].reward;
      sum.loss -= mean[i - w].loss;
      sum.speed -= mean[i - w].speed;
    }
    const double n = static_cast<double>(std::min(i + 1, w));
    smooth[i] = {sum.reward / n, sum.loss / n, sum.speed / n};
  }
  return smooth;
}

ReportSummary WriteReport(const std::vector<RunRecord>& runs, const ReportOptions& options,
                          const std::vector<SweepGap>& gaps) {
  std::error_code error;
  fs::create_directories(options.out_dir, error);
  if (error) throw ReportError(options.out_dir.string() + ": cannot create: " + error.message());
  // Nothing stale from an earlier report: the curves and figure are rewritten from scratch.
  fs::remove_all(options.out_dir / "curves", error);
  fs::remove(options.out_dir / "fig4.png", error);
  fs::remove(options.out_dir / "gnuplot.log", error);
  const auto cells = GroupRuns(runs);
  const std::vector<std::string> missing = MissingRuns(runs);
  ReportSummary summary;
  summary.runs = runs.size();
  for (const RunRecord& run : runs) (run.summary ? summary.finished : summary.unfinished)++;
  summary.missing = missing.size();
  summary.failed = gaps.size();
  WriteMarkdown(runs, cells, missing, gaps, options);
  WriteTableCsv(cells, options.out_dir / "table.csv");
  WriteRunsCsv(runs, options.out_dir / "runs.csv");
  WriteCurves(cells, options, summary);
  return summary;
}

}  // namespace fullcycle::lib
