// Exact comparison of trajectory records (golden vs produced): every recorded value, bit for
// bit, reporting the first difference.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lib/trajectory_record.h"

namespace fullcycle::lib {

// The first difference between two record lists.
struct Mismatch {
  std::size_t record_index = 0;  // 0-based among the records (the header not counted)
  std::string record_label;      // e.g. "step, episode 0, t 12"
  std::string path;              // e.g. "others[3].x"; empty for a record-count difference
  std::string expected;          // the value, doubles as %.17g
  std::string actual;
};

// Compares `actual` against `expected`: same number of records, and in each record the same
// keys and values (doubles by their bits, so 0.0 and -0.0 differ). Empty when identical.
std::optional<Mismatch> CompareRecords(const std::vector<TrajectoryRecord>& expected,
                                       const std::vector<TrajectoryRecord>& actual);

// "<file>: record <i> (line <i + 2>; <label>): <path>: expected <e>, actual <a>".
std::string FormatMismatch(const Mismatch& mismatch, const std::string& file);

}  // namespace fullcycle::lib
