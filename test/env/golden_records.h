// Test helper: the recorded highway-env trajectories (test/data/highway/*.jsonl) as raw JSON.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test/lib/golden_files.h"

namespace fullcycle::test {

using lib::testing::GoldenFiles;

// Every line of a JSON-lines file, parsed.
inline std::vector<nlohmann::json> ReadJsonLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> records;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) records.push_back(nlohmann::json::parse(line));
  }
  return records;
}

}  // namespace fullcycle::test
