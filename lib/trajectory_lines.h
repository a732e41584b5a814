// Reading trajectory files (JSON lines: a header record, then reset and step records) without
// interpreting the header: what every reader of them shares, the viewer included.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/json_text.h"
#include "lib/trajectory_record.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// A trajectory file that cannot be opened, read, parsed or written. The message is one line.
class TrajectoryFileError : public std::runtime_error {
 public:
  explicit TrajectoryFileError(const std::string& message) : std::runtime_error(OneLine(message)) {}
};

// A trajectory file's header object, as written, and its records in file order.
struct TrajectoryLines {
  Json header;
  std::vector<TrajectoryRecord> records;
};

// Checks a header object as soon as it is read, before any record; throws TrajectoryFileError
// naming `where` ("<file>:<line>").
using HeaderCheck = std::function<void(const Json& header, const std::string& where)>;

// Reads a trajectory file: blank lines are skipped, the first record must be the header
// ("type": "header"), every later one a reset or step record. Throws TrajectoryFileError
// ("<file>:<line>: <problem>", or "<file>: <problem>" for the file as a whole).
TrajectoryLines ReadTrajectoryLines(const std::string& path, const HeaderCheck& check_header = {});

}  // namespace fullcycle::lib
