// fullcycle-report's test-time robustness matrix: from the runs' eval_matrix.csv files
// (fullcycle-eval --matrix), eval_table.md, eval_table.csv and the SR heat map eval_sr.png.
#pragma once

#include <map>

#include "lib/report_data.h"
#include "lib/report_write.h"

namespace fullcycle::lib {

// Writes the matrix files when any finished run has eval rows (nothing otherwise); the heat map
// is added to summary.pngs when gnuplot made it, else its problem to summary.plot_problem.
void WriteEvalTables(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options,
                     ReportSummary& summary);

}  // namespace fullcycle::lib
