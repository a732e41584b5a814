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

// The lines of a CSV text after its header, each without its first `skip` cells.
std::vector<std::string> RowsWithout(const std::string& csv, int skip) {
  std::vector<std::string> rows;
  std::size_t start = csv.find('\n') + 1;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    std::string row = csv.substr(start, end - start);
    for (int i = 0; i < skip; ++i) row = row.substr(row.find(',') + 1);
    rows.push_back(row);
    start = end + 1;
  }
  return rows;
}

TEST_CASE("fullcycle-eval --matrix: every test-time setting of finished runs", "[eval][cli]") {
  testing::TempDir dir;
  const std::string sweep = dir.File("sweep");
  const testing::RunResult trained = testing::RunBinary(
      FULLCYCLE_TRAIN_BINARY, dir,
      {"--config", "smoke.yaml", "--set", "agent.updates=100", "--out", sweep + "/a-0", "--quiet"});
  INFO(trained.err);
  REQUIRE(trained.exit_code == 0);
  std::filesystem::create_directories(sweep + "/b-0");  // unfinished: config.yaml, no summary
  std::filesystem::copy_file(sweep + "/a-0/config.yaml", sweep + "/b-0/config.yaml");

  const std::vector<std::string> matrix = {"--matrix", sweep, "--episodes", "3"};
  const testing::RunResult first = testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir, matrix);
  INFO(first.err);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.out, Contains("test-time matrix of 1 runs (3 episodes per setting)"));
  CHECK_FALSE(std::filesystem::exists(sweep + "/b-0/eval_matrix.csv"));
  const std::string table = testing::ReadText(sweep + "/a-0/eval_matrix.csv");
  const auto rows = RowsWithout(table, 0);
  REQUIRE(rows.size() == 6);
  const char* names[] = {"none", "fgsm_ce", "fgsm_negq", "uniform", "action", "obs_action"};
  for (std::size_t i = 0; i < 6; ++i) CHECK(rows[i].rfind(std::string(names[i]) + ",3,0,", 0) == 0);

  // Each row is what a single evaluation under that setting's attacks gives.
  const auto single = [&](const std::string& attacks) {
    const testing::RunResult r = testing::RunBinary(
        FULLCYCLE_EVAL_BINARY, dir,
        {"--checkpoint", sweep + "/a-0/model.pt", "--config", sweep + "/a-0/config.yaml",
         "--episodes", "3", "--set", "attacks=" + attacks});
    return RowsWithout(r.out, 0).at(0);
  };
  const auto metrics = RowsWithout(table, 3);
  CHECK(metrics[0] == single("[]"));
  CHECK(metrics[3] == single("[{type: observation, method: uniform, eps: 0.05, clip: false}]"));

  // Done runs are skipped; --force evaluates them again, to the same file.
  const testing::RunResult again = testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir, matrix);
  CHECK_THAT(again.out, Contains("test-time matrix of 0 runs"));
  std::vector<std::string> forced = matrix;
  forced.push_back("--force");
  REQUIRE(testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir, forced).exit_code == 0);
  CHECK(testing::ReadText(sweep + "/a-0/eval_matrix.csv") == table);

  // Without --matrix, a checkpoint and a config are needed.
  const testing::RunResult bare =
      testing::RunBinary(FULLCYCLE_EVAL_BINARY, dir, {"--episodes", "3"});
  CHECK(bare.exit_code == 2);
  CHECK_THAT(bare.err, Contains("--checkpoint and --config are required (or --matrix)"));
}

}  // namespace
}  // namespace fullcycle::lib
