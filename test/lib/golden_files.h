// The recorded highway-env trajectories of test/data/highway (every *.jsonl there is replayed).
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace fullcycle::lib::testing {

inline constexpr const char* kGoldenDir = FULLCYCLE_TEST_DATA_DIR "/highway";

// A golden file by name.
inline std::string GoldenFile(const std::string& name) {
  return std::string(kGoldenDir) + "/" + name;
}

// Every golden file, sorted by name.
inline std::vector<std::string> GoldenFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kGoldenDir)) {
    if (entry.path().extension() == ".jsonl") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace fullcycle::lib::testing
