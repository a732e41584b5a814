// fullcycle-report's tables: table.md (the Table-2-shaped table and the notes on the runs),
// table.csv and runs.csv; and what the plots share with them (the output files' opening, the
// paper's order of names).
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "lib/report_data.h"
#include "lib/report_write.h"

namespace fullcycle::lib {

// `value` with `digits` digits after the point ("%.*f").
std::string Fixed(double value, int digits);

// Opens `file` for writing; ReportError when it cannot.
std::ofstream OpenReportFile(const std::filesystem::path& file);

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

// The cells' keys in the paper's order: algorithm by algorithm, then by attack setting.
std::vector<CellKey> CellsInPaperOrder(const std::map<CellKey, CellRuns>& cells);

// Writes table.md, table.csv and runs.csv into options.out_dir; `missing` (MissingRuns) and
// `gaps` are listed in table.md.
void WriteTables(const std::vector<RunRecord>& runs, const std::map<CellKey, CellRuns>& cells,
                 const std::vector<std::string>& missing, const std::vector<SweepGap>& gaps,
                 const ReportOptions& options);

}  // namespace fullcycle::lib
