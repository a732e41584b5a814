// Trajectory files (JSON lines: a header with the replay block, then reset and step records),
// read and written in the schema of highway/golden/*.jsonl.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "lib/json_text.h"
#include "lib/replay.h"
#include "lib/trajectory_lines.h"
#include "lib/trajectory_record.h"

namespace fullcycle::lib {

// A parsed trajectory file.
struct TrajectoryFile {
  Json header;                            // the header line as written
  ReplaySpec replay;                      // its `replay` block
  std::vector<TrajectoryRecord> records;  // every reset and step record, in file order
};

// Reads a trajectory file with a replay block (ReadTrajectoryLines, then the header's `replay`).
// Throws TrajectoryFileError ("<file>:<line>: <problem>", or "<file>: <problem>" for the file as
// a whole) for a file that cannot be read or parsed, a missing or bad replay block included.
TrajectoryFile ReadTrajectoryFile(const std::string& path);

// What every header of this project's files says: the env id, the seed, the program that wrote
// it, the effective env config (highway-env key names), the action names and frames per step.
Json MakeBaseHeader(const EnvSection& env, std::uint64_t seed, const std::string& generator);
// The header line of a replay: MakeBaseHeader (generator fullcycle-sim) and the replay block.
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
  void WriteHeader(const Json& header) { WriteLine(header); }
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
