// The run directory: its files, the resumable checkpoints in it, and the checks made before a
// run starts or resumes there.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/experiment_config.h"

namespace fullcycle::lib {

// The run directory cannot be used: a finished run without --force, an unfinished run of
// another config, no checkpoint that loads, or not writable. One line.
class RunDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunDir {
  std::filesystem::path root;
  std::filesystem::path Config() const { return root / "config.yaml"; }
  std::filesystem::path Episodes() const { return root / "episodes.csv"; }
  std::filesystem::path Summary() const { return root / "summary.csv"; }
  std::filesystem::path Log() const { return root / "train.log"; }
  std::filesystem::path Model() const { return root / "model.pt"; }
  // One line saying why the run failed (divergence or another error); absent otherwise.
  std::filesystem::path Failure() const { return root / "failed.txt"; }
  std::filesystem::path Checkpoints() const { return root / "checkpoints"; }
  // Recorded episodes (fullcycle-train --record-every), one trajectory file each.
  std::filesystem::path Recordings() const { return root / "recordings"; }
};

// A resumable checkpoint: checkpoints/update_<updates>_episode_<episodes>.pt.
struct CheckpointFile {
  std::filesystem::path path;
  std::int64_t updates = 0;
  std::int64_t episodes = 0;  // episodes ended when it was written (its order)
};

std::filesystem::path CheckpointPath(const RunDir& dir, std::int64_t updates,
                                     std::int64_t episodes);
// The resumable checkpoints of the directory, newest first.
std::vector<CheckpointFile> ListCheckpoints(const RunDir& dir);
// Deletes all but the newest `keep` checkpoints (keep 0: deletes none).
void PruneCheckpoints(const RunDir& dir, std::int64_t keep);

// The first key (dotted path) where two resolved configs differ, with both values, e.g.
// "agent.lr (saved 0.001, now 0.0005)"; nullopt if they agree. The checkpoint cadence keys
// (run.checkpoint_every, run.checkpoint_minutes, run.keep_checkpoints) are not compared: they
// do not change what a run computes.
std::optional<std::string> FirstConfigDifference(const Json& saved, const Json& current);

// Prepares `dir` for `config`. With `force`, or when the directory holds no run, clears it for a
// fresh start and returns no checkpoints. An unfinished run of the same config (config.yaml
// equal but for the cadence keys) returns its checkpoints, newest first (none if it was stopped
// before its first one). Throws RunDirError for a finished run without `force`, an unfinished
// run of another config, or a directory that cannot be created.
std::vector<CheckpointFile> PrepareRunDir(const RunDir& dir, const ExperimentConfig& config,
                                          bool force);

// Keeps the header and the first `rows` records of a CSV file, removing what follows (rows
// written after a checkpoint, or a row cut short). False if the file has fewer records.
bool TruncateCsvRows(const std::filesystem::path& path, std::int64_t rows);

}  // namespace fullcycle::lib
