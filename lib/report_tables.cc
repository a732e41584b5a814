// fullcycle-report's tables: table.md, table.csv and runs.csv.
#include "lib/report_tables.h"

#include <cstdio>
#include <set>
#include <tuple>

#include "lib/csv.h"
#include "lib/report_stats.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;
namespace {

// A metric's values over a cell's finished runs (FSE only from runs with a success).
std::vector<double> CellValues(const CellRuns& cell, const std::string& metric) {
  std::vector<double> values;
  for (const RunRecord* run : cell.finished) {
    if (const auto v = MetricValue(*run->summary, metric)) values.push_back(*v);
  }
  return values;
}

bool IsRate(const std::string& metric) { return metric == "sr" || metric == "rr"; }

RateInterval CellRate(const CellRuns& cell, const std::string& metric) {
  std::vector<SeedCount> counts;
  for (const RunRecord* run : cell.finished) {
    counts.push_back(metric == "sr" ? SuccessCount(*run->summary) : ReasonableCount(*run->summary));
  }
  return PooledRate(counts);
}

CensoredFse CellFse(const CellRuns& cell) {
  std::vector<std::optional<double>> fse;
  for (const RunRecord* run : cell.finished) fse.push_back(run->summary->fse);
  return FseOverSeeds(fse);
}

std::string CellText(const CellRuns* cell, const std::string& metric) {
  if (!cell || cell->finished.empty()) return "—";
  if (metric == "fse") {
    const CensoredFse fse = CellFse(*cell);
    const std::string count =
        " (" + std::to_string(fse.with_success) + "/" + std::to_string(fse.seeds) + ")";
    return (fse.median ? Fixed(*fse.median, 0) : std::string("none")) + count;
  }
  if (IsRate(metric)) {
    const RateInterval rate = CellRate(*cell, metric);
    return Fixed(rate.rate, 2) + " [" + Fixed(rate.low, 2) + ", " + Fixed(rate.high, 2) + "]";
  }
  const MeanCi stats = MeanAndCi(CellValues(*cell, metric));
  std::string text = Fixed(stats.mean, 2);
  if (stats.ci95) text += " ± " + Fixed(*stats.ci95, 2);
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
     << "Ours: ALP and ASP are the mean ± 95% confidence half-width over seeds (Student t; "
        "no interval with one seed). SR and RR are pooled over seeds (all successes / all "
        "episodes, all reasonable actions / all actions) with a 95% interval [low, high] that "
        "stays in [0, 100]: Wilson's score interval on the trials divided by the design effect "
        "of the spread between seeds, z = Student t of seeds - 1 degrees of freedom. FSE is the "
        "median over seeds with a seed without success ranked above any episode number, `none` "
        "when the median is such a seed, (k/n): k of n seeds had a success. `—`: no finished "
        "run. Paper: Table 2 of the FullCycle paper. ASP is in m/s (the paper's column says "
        "km/h, but the authors' code reports m/s).\n\n";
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
  const auto list_gaps = [&](bool started, const char* title) {
    bool any = false;
    for (const SweepGap& gap : gaps) {
      if (gap.started != started) continue;
      if (!any) md << title;
      any = true;
      md << "- " << gap.run;
      if (started) md << ": last log line: `" << gap.last_log_line << "`";
      md << "\n";
    }
  };
  list_gaps(true, "\n## Failed sweep runs (launched, no run directory)\n\n");
  list_gaps(false, "\n## Queued sweep runs (not started yet)\n\n");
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

// "## How the episodes ended": each cell's failure breakdown, pooled over its seeds.
void WriteFailures(std::ostream& md, const std::map<CellKey, CellRuns>& cells,
                   const fs::path& csv_file) {
  CsvWriter csv(csv_file.string(), {"algorithm", "setting", "runs", "episodes", "crashed",
                                    "offroad", "unreasonable", "clean_limit", "other_end"});
  md << "\n## How the episodes ended\n\n"
     << "Post-warm-up episodes of the finished runs, pooled over seeds, in %: ended by a crash; "
        "had a step that ended off the road; had an unreasonable action; reached the time limit "
        "with neither (the paper's success); ended otherwise (the clear-road rule). The classes "
        "overlap.\n\n"
     << "| Algorithm | Setting | episodes | crash | off road | unreasonable action | clean time "
        "limit | other end |\n|---|---|---:|---:|---:|---:|---:|---:|\n";
  bool incomplete = false;
  for (const CellKey& key : CellsInPaperOrder(cells)) {
    const CellRuns& cell = cells.at(key);
    if (cell.finished.empty()) continue;
    const FailureBreakdown b = BreakDown(cell.finished);
    incomplete = incomplete || !b.complete;
    md << "| " << AlgorithmLabel(key.first) << " | " << SettingLabel(key.second) << " | "
       << b.episodes << " | " << Fixed(b.crashed, 1) << " | " << Fixed(b.offroad, 1) << " | "
       << Fixed(b.unreasonable, 1) << " | " << Fixed(b.clean_limit, 1) << " | "
       << Fixed(b.other_end, 1) << " |\n";
    csv.Add(key.first).Add(key.second).Add(static_cast<std::int64_t>(cell.finished.size()));
    csv.Add(b.episodes).Add(b.crashed).Add(b.offroad).Add(b.unreasonable).Add(b.clean_limit);
    csv.Add(b.other_end);
    csv.EndRow();
  }
  if (incomplete) {
    md << "\nSome episodes.csv files lack the offroad_steps and truncated columns (written by an "
          "older fullcycle-train): their off-road, time-limit and other-end shares count as 0.\n";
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
  WriteFailures(md, cells, options.out_dir / "failures.csv");
  WriteRunsPerCell(md, cells);
  WriteAbsentRuns(md, runs, missing, gaps);
}

// One table.csv row: a metric of a cell; `estimate` the mean (ALP, ASP), the pooled rate (SR,
// RR) or the censored median (FSE).
void AddCellRow(CsvWriter& csv, const CellKey& key, const CellRuns& cell,
                const std::string& metric) {
  csv.Add(key.first).Add(key.second).Add(metric);
  csv.Add(static_cast<std::int64_t>(cell.finished.size()));
  const std::optional<double> none;
  if (metric == "fse") {
    const CensoredFse fse = CellFse(cell);
    csv.Add(static_cast<std::int64_t>(fse.with_success)).Add(fse.median).Add(none).Add(none);
    csv.Add(none);
  } else if (IsRate(metric)) {
    const RateInterval rate = CellRate(cell, metric);
    csv.Add(static_cast<std::int64_t>(rate.seeds)).Add(rate.rate).Add(none);
    csv.Add(rate.low).Add(rate.high);
  } else {
    const MeanCi stats = MeanAndCi(CellValues(cell, metric));
    csv.Add(static_cast<std::int64_t>(stats.n)).Add(stats.mean).Add(stats.ci95);
    csv.Add(stats.ci95 ? std::optional<double>(stats.mean - *stats.ci95) : none);
    csv.Add(stats.ci95 ? std::optional<double>(stats.mean + *stats.ci95) : none);
  }
  csv.Add(PaperValue(key.first, key.second, metric));
  csv.EndRow();
}

void WriteTableCsv(const std::map<CellKey, CellRuns>& cells, const fs::path& file) {
  CsvWriter csv(file.string(), {"algorithm", "setting", "metric", "runs", "n", "estimate", "ci95",
                                "low", "high", "paper"});
  for (const auto& [key, cell] : cells) {
    if (cell.finished.empty()) continue;
    for (const auto& metric : MetricNames()) AddCellRow(csv, key, cell, metric);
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

std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::vector<CellKey> CellsInPaperOrder(const std::map<CellKey, CellRuns>& cells) {
  std::vector<CellKey> keys;
  for (const auto& algorithm : NamesInOrder<&CellKey::first>(cells, PaperAlgorithms())) {
    for (const auto& setting : NamesInOrder<&CellKey::second>(cells, PaperSettings())) {
      if (cells.count({algorithm, setting})) keys.push_back({algorithm, setting});
    }
  }
  return keys;
}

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
