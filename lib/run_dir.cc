// Run directories: checkpoint files, the resume check, CSV truncation.
#include "lib/run_dir.h"

#include <algorithm>
#include <fstream>

#include "lib/csv.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string>& CadenceKeys() {
  static const std::vector<std::string> keys = {"run.checkpoint_every", "run.checkpoint_minutes",
                                                "run.keep_checkpoints"};
  return keys;
}

// The key path of `key` below `path` ("a.b").
std::string ChildPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::optional<std::string> Difference(const Json& saved, const Json& current,
                                      const std::string& path) {
  const auto& cadence = CadenceKeys();
  if (std::find(cadence.begin(), cadence.end(), path) != cadence.end()) return std::nullopt;
  if (saved.is_object() && current.is_object()) {
    for (const auto& [key, value] : current.items()) {
      const std::string child = ChildPath(path, key);
      if (!saved.contains(key)) return child + " (not in the saved config)";
      if (auto diff = Difference(saved[key], value, child)) return diff;
    }
    for (const auto& [key, value] : saved.items()) {
      if (!current.contains(key)) return ChildPath(path, key).append(" (removed)");
    }
    return std::nullopt;
  }
  if (saved == current) return std::nullopt;
  return (path.empty() ? std::string("the config") : path) + " (saved " + saved.dump() + ", now " +
         current.dump() + ")";
}

// Reads the digits of `text` from `pos` up to `end_marker`; false unless there are 1 to 18.
bool ReadCount(const std::string& text, std::size_t& pos, const std::string& end_marker,
               std::int64_t& out) {
  const std::size_t end = text.find(end_marker, pos);
  if (end == std::string::npos || end == pos || end - pos > 18) return false;
  out = 0;
  for (; pos < end; ++pos) {
    if (text[pos] < '0' || text[pos] > '9') return false;
    out = out * 10 + (text[pos] - '0');
  }
  pos += end_marker.size();
  return true;
}

// update_<U>_episode_<E>.pt
bool ParseCheckpointName(const std::string& name, CheckpointFile& file) {
  const std::string prefix = "update_";
  if (name.rfind(prefix, 0) != 0) return false;
  std::size_t pos = prefix.size();
  return ReadCount(name, pos, "_episode_", file.updates) &&
         ReadCount(name, pos, ".pt", file.episodes) && pos == name.size();
}

void ClearRun(const RunDir& dir) {
  for (const fs::path& file :
       {dir.Summary(), dir.Episodes(), dir.Model(), dir.Failure(), dir.Config(), dir.Log()}) {
    fs::remove(file);
  }
  fs::remove_all(dir.Checkpoints());
  fs::remove_all(dir.Recordings());
}

// The saved config.yaml as resolved JSON (RunDirError if it cannot be read).
Json SavedConfig(const RunDir& dir) {
  try {
    return ExperimentToJson(LoadExperimentConfig(dir.Config()));
  } catch (const std::exception& error) {
    throw RunDirError(dir.root.string() + ": holds an unfinished run whose config.yaml cannot be " +
                      "read (" + error.what() + "); use --force to start over");
  }
}

}  // namespace

fs::path CheckpointPath(const RunDir& dir, std::int64_t updates, std::int64_t episodes) {
  return dir.Checkpoints() /
         ("update_" + std::to_string(updates) + "_episode_" + std::to_string(episodes) + ".pt");
}

std::vector<CheckpointFile> ListCheckpoints(const RunDir& dir) {
  std::vector<CheckpointFile> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir.Checkpoints(), error)) {
    CheckpointFile file{entry.path()};
    if (entry.is_regular_file() && ParseCheckpointName(entry.path().filename().string(), file)) {
      files.push_back(file);
    }
  }
  std::sort(files.begin(), files.end(), [](const CheckpointFile& a, const CheckpointFile& b) {
    return a.episodes > b.episodes;
  });
  return files;
}

void PruneCheckpoints(const RunDir& dir, std::int64_t keep) {
  if (keep <= 0) return;
  const std::vector<CheckpointFile> files = ListCheckpoints(dir);
  for (std::size_t i = static_cast<std::size_t>(keep); i < files.size(); ++i) {
    std::error_code error;
    fs::remove(files[i].path, error);
  }
}

std::optional<std::string> FirstConfigDifference(const Json& saved, const Json& current) {
  return Difference(saved, current, "");
}

std::vector<CheckpointFile> PrepareRunDir(const RunDir& dir, const ExperimentConfig& config,
                                          bool force) {
  const std::string where = dir.root.string();
  if (fs::exists(dir.Summary()) && !force) {
    throw RunDirError(where + ": holds a finished run (summary.csv); use --force to overwrite or " +
                      "--out to choose another directory");
  }
  std::vector<CheckpointFile> checkpoints;
  try {
    if (force || !fs::exists(dir.Config())) {
      ClearRun(dir);
    } else {
      if (const auto diff = FirstConfigDifference(SavedConfig(dir), ExperimentToJson(config))) {
        throw RunDirError(where + ": holds an unfinished run of another config or seed: " + *diff +
                          "; use --force to start over or --out to choose another " + "directory");
      }
      checkpoints = ListCheckpoints(dir);
    }
    fs::create_directories(dir.Checkpoints());
  } catch (const fs::filesystem_error& error) {
    throw RunDirError(where + ": cannot prepare the run directory: " + error.code().message());
  }
  return checkpoints;
}

bool TruncateCsvRows(const fs::path& path, std::int64_t rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::vector<std::string> cells;
  std::streamoff end = 0;
  for (std::int64_t record = 0; record <= rows; ++record) {  // the header, then `rows` rows
    try {
      if (!ReadCsvRecord(in, cells)) return false;
    } catch (const std::runtime_error&) {
      return false;  // a quote left open: the file ends inside that row
    }
    // A record counts only when its line ended (the last one may have been cut short).
    if (in.eof()) return false;
    end = in.tellg();
  }
  in.close();
  fs::resize_file(path, static_cast<std::uintmax_t>(end));
  return true;
}

}  // namespace fullcycle::lib
