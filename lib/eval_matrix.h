// The test-time robustness matrix: a trained agent's final model evaluated greedily under each
// of a fixed set of test-time attacks, whatever it was trained under.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "lib/eval_settings.h"

namespace fullcycle::lib {

struct EvalMatrixOptions {
  std::int64_t episodes = 100;
  std::uint64_t seed = 0;  // the env, attack and action streams of every setting
};

// The file a run directory's matrix row set is written to.
inline constexpr const char* kEvalMatrixFile = "eval_matrix.csv";
// Its columns: test_setting, episodes, seed, then fullcycle-eval's metric columns.
std::vector<std::string> EvalMatrixColumns();

// Evaluates RUN_DIR/model.pt with RUN_DIR/config.yaml (its env, network and success rule) under
// every test setting and writes RUN_DIR/eval_matrix.csv (through a temporary file: an
// interrupted evaluation leaves none). Throws ConfigError / std::runtime_error naming the file.
void EvaluateRunMatrix(const std::filesystem::path& run_dir, const EvalMatrixOptions& options);

}  // namespace fullcycle::lib
