// fullcycle-report's plots: the Fig. 4-style learning curves (curves/*.dat), the gnuplot script
// fig4.gp and, with gnuplot, the PNGs.
#pragma once

#include <map>

#include "lib/report_data.h"
#include "lib/report_write.h"

namespace fullcycle::lib {

// Writes the curves' data and fig4.gp into options.out_dir; runs gnuplot if asked and found.
// Fills summary.pngs (the PNGs made) or summary.plot_problem (why none were).
void WriteCurves(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options,
                 ReportSummary& summary);

// Runs `gnuplot SCRIPT` in options.out_dir (output to gnuplot.log) if options.plots and gnuplot
// is installed; returns why no PNGs were made, empty when gnuplot ran fine.
std::string RunGnuplotScript(const ReportOptions& options, const std::string& script);

// The PNG terminal: pngcairo when gnuplot has it, else png.
std::string PngTerminal(const ReportOptions& options);

}  // namespace fullcycle::lib
