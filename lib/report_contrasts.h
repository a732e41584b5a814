// fullcycle-report's differences between attack settings: for each algorithm and each pair of
// its settings, the difference of the seeds' means of ALP, ASP, RR and SR with Welch's 95%
// interval (contrasts.md, contrasts.csv): the effect sizes behind statements such as "the
// observation attack lowers ALP".
#pragma once

#include <map>

#include "lib/report_data.h"
#include "lib/report_write.h"

namespace fullcycle::lib {

// Writes contrasts.md and contrasts.csv into options.out_dir (cells with a finished run only).
void WriteContrasts(const std::map<CellKey, CellRuns>& cells, const ReportOptions& options);

}  // namespace fullcycle::lib
