// fullcycle-report: the Table-2-shaped table (mean and 95% CI over seeds, the paper's values
// beside ours) and the Fig. 4-style learning curves of a set of fullcycle-train runs.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/cli_checks.h"
#include "lib/report_data.h"
#include "lib/report_write.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Build the FullCycle report from fullcycle-train run directories: table.md and table.csv\n"
      "(rows: attack setting; columns: algorithm x ALP, FSE, ASP, RR, SR; mean and 95% CI over\n"
      "seeds beside the paper's Table 2), runs.csv (every run found), and Fig. 4-style curves\n"
      "(curves/*.dat, fig4.gp, and PNGs made with gnuplot when it is installed). Runs that are\n"
      "unfinished or missing from the paper's grid are listed, not fatal."};
  std::vector<std::string> inputs;
  fullcycle::lib::ReportOptions options;
  std::string out;
  bool no_plots = false;
  app.add_option("RUN_DIR", inputs,
                 "Run directories, or directories holding them (e.g. a scripts/sweep.sh --out)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Report directory (created; files in it are replaced)")->required();
  app.add_option("--smooth", options.smooth, "Trailing moving-average window of the curves")
      ->default_val(20)
      ->check(fullcycle::apps::PositiveInteger());
  app.add_flag("--no-plots", no_plots, "Write the curve data and fig4.gp but do not run gnuplot");
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-report"))
    return *code;
  options.out_dir = out;
  options.inputs = inputs;
  options.plots = !no_plots;
  try {
    std::vector<std::filesystem::path> dirs(inputs.begin(), inputs.end());
    const auto runs = fullcycle::lib::FindRuns(dirs);
    const auto gaps = fullcycle::lib::FindSweepGaps(dirs);
    const auto summary = fullcycle::lib::WriteReport(runs, options, gaps);
    std::printf(
        "report: %zu runs (%zu finished, %zu unfinished, %zu failed without a run directory, "
        "%zu queued), "
        "%zu missing from the paper grid -> %s\n",
        summary.runs, summary.finished, summary.unfinished, summary.failed, summary.queued,
        summary.missing, (options.out_dir / "table.md").string().c_str());
    if (!summary.plot_problem.empty()) {
      std::fprintf(stderr, "report: no PNGs: %s\n", summary.plot_problem.c_str());
    } else {
      std::printf("report: %zu PNGs, e.g. %s\n", summary.pngs.size(),
                  summary.pngs.back().string().c_str());
    }
  } catch (const fullcycle::lib::ReportError& e) {
    std::fprintf(stderr, "fullcycle-report: %s\n", e.what());
    return fullcycle::apps::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fullcycle-report: %s\n", e.what());
    return 1;
  }
  return 0;
}
