// The test-time robustness matrix of fullcycle-report.
#include "lib/report_eval.h"

#include <cstdio>
#include <set>

#include "lib/csv.h"
#include "lib/eval_settings.h"
#include "lib/report_plots.h"
#include "lib/report_stats.h"
#include "lib/report_tables.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;
namespace {

// One matrix cell: a trained cell's seeds evaluated under one test setting.
struct EvalCell {
  std::size_t seeds = 0;
  RateInterval sr;
  MeanCi alp;
  MeanCi asp;
};

EvalCell Summarize(const CellRuns& cell, const std::string& test_setting) {
  std::vector<SeedCount> successes;
  std::vector<double> alp;
  std::vector<double> asp;
  for (const RunRecord* run : cell.finished) {
    for (const EvalRow& row : run->eval) {
      if (row.test_setting != test_setting || row.episodes <= 0) continue;
      successes.push_back({static_cast<double>(row.successes), static_cast<double>(row.episodes)});
      alp.push_back(row.alp);
      asp.push_back(row.asp);
    }
  }
  return {successes.size(), PooledRate(successes), MeanAndCi(alp), MeanAndCi(asp)};
}

std::string MeanText(const MeanCi& m) {
  return Fixed(m.mean, 1) + (m.ci95 ? " ± " + Fixed(*m.ci95, 1) : "");
}

std::string CellText(const EvalCell& c) {
  if (c.seeds == 0) return "—";
  return "SR " + Fixed(c.sr.rate, 1) + " [" + Fixed(c.sr.low, 1) + ", " + Fixed(c.sr.high, 1) +
         "]<br>ALP " + MeanText(c.alp) + "<br>ASP " + MeanText(c.asp);
}

// The algorithms with eval rows, in the paper's order.
std::vector<std::string> EvaluatedAlgorithms(const std::map<CellKey, CellRuns>& cells) {
  std::set<std::string> with_rows;
  for (const auto& [key, cell] : cells) {
    for (const RunRecord* run : cell.finished) {
      if (!run->eval.empty()) with_rows.insert(key.first);
    }
  }
  std::vector<std::string> out;
  for (const auto& a : NamesInOrder<&CellKey::first>(cells, PaperAlgorithms())) {
    if (with_rows.count(a)) out.push_back(a);
  }
  return out;
}

void WriteMarkdown(std::ostream& md, const std::map<CellKey, CellRuns>& cells,
                   const std::vector<std::string>& algorithms) {
  md << "# Test-time robustness matrix\n\n"
     << "Each trained agent's final model, greedy (epsilon 0, no learning), under each test-time "
        "setting; rows: the setting it was trained under (n: its seeds evaluated), columns: the "
        "test-time setting. SR "
        "pooled over seeds with its 95% interval (Wilson with the design effect of the seeds, "
        "as in table.md), ALP and ASP (m/s) mean ± 95% Student-t half-width over seeds.\n\n";
  for (const TestSetting& t : TestSettings()) {
    md << "- `" << t.name << "`: " << t.description << "\n";
  }
  for (const auto& algorithm : algorithms) {
    md << "\n## " << AlgorithmLabel(algorithm) << "\n\n| Trained under |";
    for (const TestSetting& t : TestSettings()) md << " " << t.name << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < TestSettings().size(); ++i) md << "---|";
    md << "\n";
    for (const auto& setting : NamesInOrder<&CellKey::second>(cells, PaperSettings())) {
      const auto it = cells.find({algorithm, setting});
      if (it == cells.end()) continue;
      std::size_t evaluated = 0;
      for (const RunRecord* run : it->second.finished) evaluated += !run->eval.empty();
      if (evaluated == 0) continue;
      md << "| " << SettingLabel(setting) << " (n = " << evaluated << ") |";
      for (const TestSetting& t : TestSettings()) {
        md << " " << CellText(Summarize(it->second, t.name)) << " |";
      }
      md << "\n";
    }
  }
}

void WriteCsv(const fs::path& file, const std::map<CellKey, CellRuns>& cells) {
  CsvWriter csv(file.string(), {"algorithm", "trained_setting", "test_setting", "seeds", "sr",
                                "sr_low", "sr_high", "alp", "alp_ci95", "asp", "asp_ci95"});
  for (const auto& [key, cell] : cells) {
    for (const TestSetting& t : TestSettings()) {
      const EvalCell c = Summarize(cell, t.name);
      if (c.seeds == 0) continue;
      csv.Add(key.first).Add(key.second).Add(t.name).Add(static_cast<std::int64_t>(c.seeds));
      csv.Add(c.sr.rate).Add(c.sr.low).Add(c.sr.high);
      csv.Add(c.alp.mean).Add(c.alp.ci95).Add(c.asp.mean).Add(c.asp.ci95);
      csv.EndRow();
    }
  }
}

// eval/sr_<algorithm>.dat ("column row SR" per cell) and eval_sr.gp: one heat-map panel per
// algorithm, the SR written in each cell.
void WriteHeatMap(const ReportOptions& options, const std::map<CellKey, CellRuns>& cells,
                  const std::vector<std::string>& algorithms) {
  fs::create_directories(options.out_dir / "eval");
  const auto settings = NamesInOrder<&CellKey::second>(cells, PaperSettings());
  std::ofstream gp = OpenReportFile(options.out_dir / "eval_sr.gp");
  gp << "# Test-time SR heat maps; run `gnuplot eval_sr.gp` in this directory.\n"
     << "set terminal " << PngTerminal(options) << " size " << 560 * algorithms.size()
     << ",520 noenhanced\nset output 'eval_sr.png'\nset multiplot layout 1," << algorithms.size()
     << "\n"
     << "set cbrange [0:100]\nset palette defined (0 '#b2182b', 50 '#f7f7f7', 100 '#2166ac')\n"
     << "set xlabel 'test-time setting'\nset ylabel 'trained under'\nset xtics rotate by 30 "
        "right\nset xtics (";
  for (std::size_t i = 0; i < TestSettings().size(); ++i) {
    gp << (i ? ", " : "") << "'" << TestSettings()[i].name << "' " << i;
  }
  gp << ")\nset ytics (";
  for (std::size_t i = 0; i < settings.size(); ++i) {
    gp << (i ? ", " : "") << "'" << SettingLabel(settings[i]) << "' " << i;
  }
  gp << ")\nset xrange [-0.5:" << TestSettings().size()
     << "-0.5]\nset yrange [-0.5:" << settings.size() << "-0.5]\n";
  for (const auto& algorithm : algorithms) {
    const std::string dat = "eval/sr_" + algorithm + ".dat";
    std::ofstream out = OpenReportFile(options.out_dir / dat);
    out << "# test-setting-index trained-setting-index SR[%]\n";
    for (std::size_t y = 0; y < settings.size(); ++y) {
      const auto it = cells.find({algorithm, settings[y]});
      for (std::size_t x = 0; x < TestSettings().size(); ++x) {
        const EvalCell c =
            it == cells.end() ? EvalCell{} : Summarize(it->second, TestSettings()[x].name);
        if (c.seeds > 0) out << x << " " << y << " " << Fixed(c.sr.rate, 2) << "\n";
      }
    }
    gp << "set title '" << AlgorithmLabel(algorithm) << ": SR [%] at test time'\nplot '" << dat
       << "' using 1:2:(0.5):(0.5):3 with boxxyerror fillcolor palette fillstyle solid "
          "notitle, '' using 1:2:(sprintf('%.1f', $3)) with labels notitle\n";
  }
  gp << "unset multiplot\nunset output\n";
}

}  // namespace

void WriteEvalTables(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options,
                     ReportSummary& summary) {
  const std::vector<std::string> algorithms = EvaluatedAlgorithms(cells);
  if (algorithms.empty()) return;
  std::ofstream md = OpenReportFile(options.out_dir / "eval_table.md");
  WriteMarkdown(md, cells, algorithms);
  WriteCsv(options.out_dir / "eval_table.csv", cells);
  WriteHeatMap(options, cells, algorithms);
  const std::string problem = RunGnuplotScript(options, "eval_sr.gp");
  if (problem.empty()) {
    summary.pngs.push_back(options.out_dir / "eval_sr.png");
  } else if (summary.plot_problem.empty()) {
    summary.plot_problem = problem;
  }
}

}  // namespace fullcycle::lib
