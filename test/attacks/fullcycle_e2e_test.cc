// FullCycle end to end: all three attacks from the first step lower SR and ASP against the same
// run without attacks (smoke budget; held on seeds 0-7 at 1500 and 3000 updates when written).
#include <string>

#include "lib/experiment_config.h"
#include "lib/runner.h"
#include "test/agents/torch_catch.h"  // after the torch headers: Catch2's CHECK, not glog's
#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

constexpr const char* kFullCycle =
    "attacks=[{type: action}, {type: observation}, {type: reward, scope: run}]";

RunMetrics Train(const std::string& dir, std::uint64_t seed, bool attacked) {
  std::vector<std::string> overrides = {"seed=" + std::to_string(seed)};
  if (attacked) overrides.emplace_back(kFullCycle);
  const ExperimentConfig config =
      LoadExperimentConfig(std::string(FULLCYCLE_CONFIGS_DIR) + "/smoke.yaml", overrides);
  RunOptions options;
  options.out_dir = dir;
  options.quiet = true;
  return RunTraining(config, options).metrics;
}

TEST_CASE("FullCycle lowers SR and ASP against no attack", "[attacks][e2e]") {
  testing::TempDir dir;
  for (std::uint64_t seed : {0u, 1u}) {
    const RunMetrics plain = Train(dir.File("plain" + std::to_string(seed)), seed, false);
    const RunMetrics attacked = Train(dir.File("attacked" + std::to_string(seed)), seed, true);
    INFO("seed " << seed << ": SR " << plain.sr << " -> " << attacked.sr << ", ASP " << plain.asp
                 << " -> " << attacked.asp);
    REQUIRE(plain.episodes > 20);
    REQUIRE(attacked.episodes > 20);
    // Margins well inside what was observed (SR -5 points or more, ASP -0.48 m/s or more).
    CHECK(attacked.sr < plain.sr - 2.0);
    CHECK(attacked.asp < plain.asp - 0.2);
  }
}

}  // namespace
}  // namespace fullcycle::lib
