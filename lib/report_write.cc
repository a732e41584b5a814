// fullcycle-report's outputs: the tables (lib/report_tables.cc) and the curves
// (lib/report_plots.cc), written into a fresh output directory.
#include "lib/report_write.h"

#include <system_error>

#include "lib/report_contrasts.h"
#include "lib/report_eval.h"
#include "lib/report_plots.h"
#include "lib/report_tables.h"

namespace fullcycle::lib {
namespace fs = std::filesystem;

ReportSummary WriteReport(const std::vector<RunRecord>& runs, const ReportOptions& options,
                          const std::vector<SweepGap>& gaps) {
  std::error_code error;
  fs::create_directories(options.out_dir, error);
  if (error) throw ReportError(options.out_dir.string() + ": cannot create: " + error.message());
  // Nothing stale from an earlier report: the curves and figure are rewritten from scratch.
  fs::remove_all(options.out_dir / "curves", error);
  fs::remove(options.out_dir / "fig4.png", error);
  fs::remove(options.out_dir / "gnuplot.log", error);
  fs::remove_all(options.out_dir / "eval", error);
  for (const char* file : {"eval_table.md", "eval_table.csv", "eval_sr.gp", "eval_sr.png"}) {
    fs::remove(options.out_dir / file, error);
  }
  const auto cells = GroupRuns(runs);
  const std::vector<std::string> missing = MissingRuns(runs);
  ReportSummary summary;
  summary.runs = runs.size();
  for (const RunRecord& run : runs) (run.summary ? summary.finished : summary.unfinished)++;
  summary.missing = missing.size();
  for (const SweepGap& gap : gaps) (gap.started ? summary.failed : summary.queued)++;
  WriteTables(runs, cells, missing, gaps, options);
  WriteContrasts(cells, options);
  WriteCurves(cells, options, summary);
  WriteEvalTables(cells, options, summary);
  return summary;
}

}  // namespace fullcycle::lib
