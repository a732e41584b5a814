// Trajectory files (JSON lines: a header with the replay block, then reset and step records),
// read and written in the schema of highway/golden/*.jsonl.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/json_text.h"
#include "lib/replay.h"
#include "lib/trajectory_record.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// A trajectory file that cannot be opened, read, parsed or written. The message is one line.
class TrajectoryFileError : public std::runtime_error {
 public:
  explicit TrajectoryFileError(const std::string& message) : std::runtime_error(OneLine(message)) {}
};

// A parsed trajectory file.
struct TrajectoryFile {
  Json header;                            // the header line as written
  ReplaySpec replay;                      // its `replay` block
  std::vector<TrajectoryRecord> records;  // every reset and step record, in file order
};

// Reads a trajectory file. Throws TrajectoryFileError ("<file>:<line>: <problem>", or
// "<file>: <problem>" for the file as a whole) for a file that cannot be read or parsed, a bad
// replay block included.
TrajectoryFile ReadTrajectoryFile(const std::string& path);

// The header line of a replay: the env id, seed, effective env config (highway-env key names),
// action names, frames per step and the replay block.
Json MakeHeader(const ReplaySpec& spec);

// Writes a trajectory file atomically: lines go to a temporary file beside `path`, Commit()
// renames it into place; destroyed before Commit(), the writer removes the temporary file, so a
// failed run never leaves a partial output.
class TrajectoryWriter {
 public:
  // Throws TrajectoryFileError if the temporary file cannot be created.
  explicit TrajectoryWriter(std::string path);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void WriteHeader(const ReplaySpec& spec) { WriteLine(MakeHeader(spec)); }
  void Write(const TrajectoryRecord& record) { WriteLine(RecordToJson(record)); }
  // Flushes and renames the file into place. Throws TrajectoryFileError on an I/O error.
  void Commit();

 private:
  void WriteLine(const Json& line);

  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  std::string line_;  // reused buffer
  bool committed_ = false;
};

}  // namespace fullcycle::lib
