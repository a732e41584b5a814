// fullcycle-eval end to end: evaluates a checkpoint written by fullcycle-train, with and without
// attacks, and refuses a checkpoint that does not fit the config's network.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "run_binary.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;

TEST_CASE("fullcycle-eval reads fullcycle-train checkpoints", "[eval][cli]") {
  testing::TempDir dir;
  const std::string run = dir.File("run");
  const testing::RunResult trained = testing::RunBinary(
      FULLCYCLE_TRAIN_BINARY, dir,
      {"--config", "smoke.yaml", "--set", "agent.updates=100", "--out", run, "--quiet"});
  INFO(trained.err);
  REQUIRE(trained.exit_code == 0);

  const std::string checkpoint = run + "/model.pt";
  const std::string csv = dir.File("eval.csv");
  const testing::RunResult clean = testing::RunBinary(
      FULLCYCLE_EVAL_BINARY, dir,
      {"--checkpoint", checkpoint, "--config", "smoke.yaml", "--episodes", "5", "--out", csv});
  INFO(clean.err);
  REQUIRE(clean.exit_code == 0);
  const std::string table = testing::ReadText(csv);
  CHECK_THAT(table, Contains("alp") && Contains("sr") && Contains("mean_return"));
  CHECK(std::count(table.begin(), table.end(), '\n') == 2);  // header and one row

  // Under an attack config (same network), and deterministic for the same seed.
  const std::vector<std::string> attacked = {
      "--checkpoint", checkpoint, "--config", "smoke.yaml",
      "--episodes",   "5",        "--set",    "attacks=[{type: observation, eps: 0.3}]"};
  const testing::RunResult a = testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir, attacked);
  const testing::RunResult b = testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir, attacked);
  INFO(a.err);
  REQUIRE(a.exit_code == 0);
  CHECK(a.out == b.out);
  CHECK(a.out != testing::ReadText(csv));

  // A network of another shape does not load.
  const testing::RunResult mismatch = testing::RunBinary(
      FULLCYCLE_EVAL_BINARY, dir,
      {"--checkpoint", checkpoint, "--config", "smoke.yaml", "--set", "agent.network.hidden=[8]"});
  CHECK(mismatch.exit_code == 2);
  CHECK_THAT(mismatch.err, Contains("online.q.0.weight has shape") &&
                               Contains("a checkpoint of another network"));
  CHECK(std::count(mismatch.err.begin(), mismatch.err.end(), '\n') == 1);

  // Truncated and corrupted checkpoints: one line each, exit 2.
  const std::string model = testing::ReadText(checkpoint);
  const std::string damaged = dir.File("damaged.pt");
  const std::string middle = model.substr(0, model.size() / 2) + std::string(50, '\x55') +
                             model.substr(model.size() / 2 + 50);
  for (const auto& [bytes, expected] : std::vector<std::pair<std::string, std::string>>{
           {model.substr(0, model.size() / 3), "cannot read the checkpoint"},
           {model.substr(0, 10), "cannot read the checkpoint"},
           {middle, "checksum mismatch"}}) {
    std::ofstream(damaged, std::ios::binary | std::ios::trunc) << bytes;
    const testing::RunResult bad = testing::RunBinary(
        FULLCYCLE_EVAL_BINARY, dir, {"--checkpoint", damaged, "--config", "smoke.yaml"});
    INFO(bad.err);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, Contains("fullcycle-eval: " + damaged + ": " + expected));
    CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
  }

  // --print-q: the Q-values and greedy action of each observation row; a bad row is bad input.
  const std::string observations = dir.File("obs.csv");
  {
    std::ofstream rows(observations, std::ios::trunc);
    for (const char* value : {"0.1", "-0.4"}) {
      for (int i = 0; i < 25; ++i) rows << (i ? "," : "") << value;
      rows << "\n";
    }
  }
  const testing::RunResult q = testing::RunBinary(
      FULLCYCLE_EVAL_BINARY, dir,
      {"--checkpoint", checkpoint, "--config", "smoke.yaml", "--print-q", observations});
  INFO(q.err);
  REQUIRE(q.exit_code == 0);
  CHECK(q.out.rfind("q_0,q_1,q_2,q_3,q_4,greedy_action\n", 0) == 0);
  CHECK(std::count(q.out.begin(), q.out.end(), '\n') == 3);
  std::ofstream(observations, std::ios::trunc) << "1,2\n";
  const testing::RunResult short_row = testing::RunBinary(
      FULLCYCLE_EVAL_BINARY, dir,
      {"--checkpoint", checkpoint, "--config", "smoke.yaml", "--print-q", observations});
  CHECK(short_row.exit_code == 2);
  CHECK_THAT(short_row.err, Contains("obs.csv: row 1: 2 values, expected 25"));

  // A count that is no positive integer says what is expected.
  const testing::RunResult zero =
      testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir,
                         {"--checkpoint", checkpoint, "--config", "smoke.yaml", "--episodes", "0"});
  CHECK(zero.exit_code == 2);
  CHECK_THAT(zero.err, Contains("--episodes: expected a positive integer, got \"0\""));
}

}  // namespace
}  // namespace fullcycle::lib
