// fullcycle-report's tables: table.md, table.csv and runs.csv.
#include "lib/report_tables.h"

#include <cstdio>
#include <set>
#include <tuple>

#include "lib/csv.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;
namespace {

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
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

// table.md's title, inputs, run counts, seeds, budgets and the legend of the table.
void WriteMarkdownHeader(std::ostream& md, const std::vector<RunRecord>& runs,
                         const ReportOptions& options) {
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
}

// The table's header row (algorithm x metric columns) and its alignment row.
void WriteTableHead(std::ostream& md, const std::vector<std::string>& algorithms) {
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
}

// Per setting, a row of ours and a row of the paper's values.
void WriteTableRows(std::ostream& md, const std::map<CellKey, CellRuns>& cells,
                    const std::vector<std::string>& algorithms) {
  for (const auto& setting : NamesInOrder<&CellKey::second>(cells, PaperSettings())) {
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
}

// A cell's warnings: pooled configs or budgets, a seed more than once.
void WriteCellWarnings(std::ostream& md, const CellRuns& cell) {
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

// "## Runs per cell": each cell's runs, then its warnings.
void WriteRunsPerCell(std::ostream& md, const std::map<CellKey, CellRuns>& cells) {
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
    WriteCellWarnings(md, cell);
  }
}

// The sections of runs not in the table: failed sweep runs, missing runs, unfinished runs.
void WriteAbsentRuns(std::ostream& md, const std::vector<RunRecord>& runs,
                     const std::vector<std::string>& missing, const std::vector<SweepGap>& gaps) {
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

void WriteMarkdown(const std::vector<RunRecord>& runs, const std::map<CellKey, CellRuns>& cells,
                   const std::vector<std::string>& missing, const std::vector<SweepGap>& gaps,
                   const ReportOptions& options) {
  std::ofstream md = OpenReportFile(options.out_dir / "table.md");
  const auto algorithms = NamesInOrder<&CellKey::first>(cells, PaperAlgorithms());
  WriteMarkdownHeader(md, runs, options);
  WriteTableHead(md, algorithms);
  WriteTableRows(md, cells, algorithms);
  WriteRunsPerCell(md, cells);
  WriteAbsentRuns(md, runs, missing, gaps);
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

}  // namespace

std::ofstream OpenReportFile(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw ReportError(file.string() + ": cannot write");
  return out;
}

void WriteTables(const std::vector<RunRecord>& runs, const std::map<CellKey, CellRuns>& cells,
                 const std::vector<std::string>& missing, const std::vector<SweepGap>& gaps,
                 const ReportOptions& options) {
  WriteMarkdown(runs, cells, missing, gaps, options);
  WriteTableCsv(cells, options.out_dir / "table.csv");
  WriteRunsCsv(runs, options.out_dir / "runs.csv");
}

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

}  // namespace fullcycle::lib
