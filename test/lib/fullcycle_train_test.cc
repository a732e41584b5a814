// fullcycle-train end to end: a smoke run from a bare config name, and bad input (exit code 2,
// one line naming the file and key, nothing written).
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "run_binary.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

constexpr const char* kTrainBinary = FULLCYCLE_TRAIN_BINARY;

TEST_CASE("fullcycle-train runs a shipped config found by its bare name", "[train][cli]") {
  testing::TempDir dir;
  const std::string out = dir.File("run");
  const testing::RunResult r = testing::RunBinary(
      kTrainBinary, dir, {"--config", "smoke.yaml", "--set", "agent.updates=60", "--out", out});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("ALP") && Contains("SR"));
  for (const char* file : {"config.yaml", "episodes.csv", "summary.csv", "train.log", "model.pt"}) {
    CHECK(std::filesystem::exists(out + "/" + file));
  }
  // A finished run is not overwritten without --force.
  const testing::RunResult again = testing::RunBinary(
      kTrainBinary, dir, {"--config", "smoke.yaml", "--set", "agent.updates=60", "--out", out});
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("--force"));
}

TEST_CASE("fullcycle-train rejects bad input with exit code 2 and writes nothing", "[train][cli]") {
  testing::TempDir dir;
  const std::string out = dir.File("run");
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--config", "smoke.yaml", "--set", "agent.lrr=1"}, "agent.lrr"},
      {{"--config", "smoke.yaml", "--set", "env.lanes_count=0"}, "env.lanes_count"},
      {{"--config", "smoke.yaml", "--set", "agent.algorithm=ppo"}, "dqn | double_dqn"},
      {{"--config", "no_such_config.yaml"}, "no_such_config.yaml"},
      {{"--config", "smoke.yaml", "--bogus"},
       "fullcycle-train: The following argument was not expected: --bogus (see --help)\n"},
      {{"--config", "smoke.yaml", "--seed", "x"},
       "fullcycle-train: Could not convert: --seed = x (see --help)\n"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", out});
    const testing::RunResult r = testing::RunBinary(kTrainBinary, dir, args);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains(c.expected));
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("fullcycle-train --list-configs and --list-keys say what there is", "[train][cli]") {
  testing::TempDir dir;
  const testing::RunResult configs = testing::RunBinary(kTrainBinary, dir, {"--list-configs"});
  CHECK(configs.exit_code == 0);
  CHECK_THAT(configs.out, Contains("dqn_fullcycle.yaml ") &&
                              Contains("Table 2 cell: DQN, FullCycle") &&
                              Contains("variants/textbook_dqn_none.yaml ") && !Contains("parts/"));
  const testing::RunResult keys = testing::RunBinary(kTrainBinary, dir, {"--list-keys"});
  CHECK(keys.exit_code == 0);
  CHECK_THAT(keys.out, Contains("## `agent:`\n") && Contains("| `lr` | number | `0.001` | > 0 |"));
  // Without --config and without a list flag there is nothing to do.
  const testing::RunResult none = testing::RunBinary(kTrainBinary, dir, {});
  CHECK(none.exit_code == 2);
  CHECK(none.err == "fullcycle-train: --config is required (see --help)\n");
}

TEST_CASE("fullcycle-train takes an old config name, saying what it is now", "[train][cli]") {
  testing::TempDir dir;
  // The bad key stops the run once the config is found.
  const testing::RunResult renamed =
      testing::RunBinary(kTrainBinary, dir, {"--config", "ddqn.yaml", "--set", "agent.lrr=1"});
  CHECK(renamed.exit_code == 2);
  CHECK_THAT(renamed.err, StartsWith("fullcycle-train: note: ddqn.yaml was renamed to "
                                     "variants/textbook_ddqn_none.yaml; using that\n"));
  CHECK_THAT(renamed.err, Contains("textbook_ddqn_none.yaml: agent.lrr: unknown key"));
}

}  // namespace
}  // namespace fullcycle::lib
