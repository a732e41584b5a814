// The outputs of fullcycle-report: the Table-2-shaped table (Markdown and CSV), the list of runs,
// and the Fig. 4-style learning curves (data files, a gnuplot script, PNGs when gnuplot exists);
// written by lib/report_tables.cc (the tables) and lib/report_plots.cc (the curves).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lib/report_data.h"

namespace fullcycle::lib {

struct ReportOptions {
  std::filesystem::path out_dir;
  std::vector<std::string> inputs;  // as given, for the report's header
  int smooth = 20;                  // [episodes] trailing moving-average window of the curves
  bool plots = true;                // run gnuplot (if found) to make the PNGs
};

// What the report found, for the caller's one-line summary.
struct ReportSummary {
  std::size_t runs = 0;
  std::size_t finished = 0;
  std::size_t unfinished = 0;
  std::size_t missing = 0;  // (cell, seed) pairs of the paper grid with no run directory
  std::size_t failed = 0;   // runs a sweep launched that left no run directory
  std::size_t queued = 0;   // runs a sweep queued that have not started
  std::vector<std::filesystem::path> pngs;
  std::string plot_problem;  // why no PNGs were made (empty when they were)
};

// The (algorithm, setting, seed) triples of the paper's 3 x 5 grid, over every seed that any run
// has, that have no run directory among `runs`: "DDQN x Action Attack, seed 2".
std::vector<std::string> MissingRuns(const std::vector<RunRecord>& runs);

// The mean curve of a cell over its finished seeds (truncated to the shortest), smoothed by a
// trailing moving average of `window` episodes.
std::vector<EpisodePoint> CellCurve(const CellRuns& cell, int window);

// Writes table.md, table.csv, runs.csv, curves/*.dat, fig4.gp and (with gnuplot) the PNGs;
// `gaps` (runs a sweep launched that left no run directory) are listed in table.md.
ReportSummary WriteReport(const std::vector<RunRecord>& runs, const ReportOptions& options,
                          const std::vector<SweepGap>& gaps = {});

}  // namespace fullcycle::lib
