// fullcycle-sim end to end: every golden trajectory replayed through the built binary (config
// file, seed, actions, episodes, steps flags) compares exactly; bad input exits 2 with one line.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "env/certified_pow.h"
#include "golden_files.h"
#include "lib/env_config_yaml.h"
#include "lib/trajectory_compare.h"
#include "lib/trajectory_file.h"
#include "run_binary.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

using testing::GoldenFile;
using testing::GoldenFiles;

// The binary under test (fullcycle-sim as built).
constexpr const char* kSimBinary = FULLCYCLE_SIM_BINARY;

using testing::Quote;
using testing::ReadText;
using testing::RunResult;

// Runs fullcycle-sim with `args`, capturing its exit code and output.
RunResult RunSim(const testing::TempDir& dir, const std::vector<std::string>& args) {
  return testing::RunBinary(kSimBinary, dir, args);
}

std::string ActionsFlag(const std::vector<int>& actions) {
  std::string text;
  for (const int action : actions) {
    if (!text.empty()) text += ',';
    text += std::to_string(action);
  }
  return text;
}

// The flags that replay `spec` from a config file, as a held-out trajectory would be run.
std::vector<std::string> ReplayArgs(const ReplaySpec& spec, const std::string& config,
                                    const std::string& out) {
  std::vector<std::string> args = {"--config",   config,
                                   "--seed",     std::to_string(spec.seed),
                                   "--actions",  ActionsFlag(spec.actions),
                                   "--episodes", std::to_string(spec.episodes),
                                   "--steps",    std::to_string(spec.steps),
                                   "--out",      out};
  if (spec.continue_after_done) args.push_back("--continue-after-done");
  return args;
}

void CheckSameReplay(const ReplaySpec& expected, const ReplaySpec& actual) {
  CHECK(EnvSectionToJson(actual.env) == EnvSectionToJson(expected.env));
  CHECK(actual.seed == expected.seed);
  CHECK(actual.episodes == expected.episodes);
  CHECK(actual.steps == expected.steps);
  CHECK(actual.continue_after_done == expected.continue_after_done);
  CHECK(actual.actions == expected.actions);
}

int LineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST_CASE("every golden trajectory replays exactly through fullcycle-sim", "[differential]") {
  const auto files = GoldenFiles();
  REQUIRE(files.size() >= 20);
  const testing::TempDir dir;
  for (const auto& path : files) {
    INFO(path);
    const TrajectoryFile golden = ReadTrajectoryFile(path);
    const std::string config = dir.File("config.yaml");
    std::ofstream(config) << EnvSectionToYamlText(golden.replay.env);
    const std::string out = dir.File("out.jsonl");
    const RunResult run = RunSim(dir, ReplayArgs(golden.replay, config, out));
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const TrajectoryFile produced = ReadTrajectoryFile(out);
    CheckSameReplay(golden.replay, produced.replay);
    const auto mismatch = CompareRecords(golden.records, produced.records);
    if (mismatch) FAIL_CHECK(FormatMismatch(*mismatch, path));
  }
}

TEST_CASE("--replay replays a recording's replay block exactly", "[differential]") {
  const testing::TempDir dir;
  for (const std::string name : {"paper_multi_s0.jsonl", "fast_s2.jsonl", "v0_s1.jsonl"}) {
    INFO(name);
    const TrajectoryFile golden = ReadTrajectoryFile(GoldenFile(name));
    const std::string out = dir.File("out.jsonl");
    const RunResult run = RunSim(dir, {"--replay", GoldenFile(name), "--out", out});
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const TrajectoryFile produced = ReadTrajectoryFile(out);
    CheckSameReplay(golden.replay, produced.replay);
    const auto mismatch = CompareRecords(golden.records, produced.records);
    if (mismatch) FAIL_CHECK(FormatMismatch(*mismatch, name));
  }
  // Bad input: a broken file, --replay with the flags it replaces, neither.
  const std::string broken = dir.File("broken.jsonl");
  std::ofstream(broken) << "{\"type\": \"header\"\n";
  const std::string out = dir.File("none.jsonl");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--replay", broken, "--out", out}, broken + ":1: not JSON: "},
      {{"--replay", GoldenFile("fast_s2.jsonl"), "--seed", "1", "--out", out},
       "--replay excludes --seed"},
      {{"--actions", "1", "--out", out}, "--seed is required without --replay"},
  };
  for (const auto& [args, message] : cases) {
    const RunResult run = RunSim(dir, args);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, StartsWith("fullcycle-sim: ") && Contains(message));
    CHECK(LineCount(run.err) == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("FULLCYCLE_POW_KERNEL changes no bit of a replay, and a bad value is bad input",
          "[differential]") {
  const testing::TempDir dir;
  const std::string out = dir.File("out.jsonl");
  for (const char* name : {"v0_s1.jsonl", "fast_s3.jsonl"}) {
    for (const char* path : {"none", "avx2"}) {
      if (std::string_view(path) == "avx2" && !env::PowPathAvailable(env::PowPath::kAvx2)) continue;
      INFO(name << " with FULLCYCLE_POW_KERNEL=" << path);
      const TrajectoryFile golden = ReadTrajectoryFile(GoldenFile(name));
      const std::string config = dir.File("config.yaml");
      std::ofstream(config) << EnvSectionToYamlText(golden.replay.env);
      setenv("FULLCYCLE_POW_KERNEL", path, 1);
      const RunResult run = RunSim(dir, ReplayArgs(golden.replay, config, out));
      unsetenv("FULLCYCLE_POW_KERNEL");
      INFO(run.err);
      REQUIRE(run.exit_code == 0);
      const auto mismatch = CompareRecords(golden.records, ReadTrajectoryFile(out).records);
      if (mismatch) FAIL_CHECK(FormatMismatch(*mismatch, name));
      std::filesystem::remove(out);
    }
  }
  setenv("FULLCYCLE_POW_KERNEL", "fastest", 1);
  const RunResult run = RunSim(dir, {"--seed", "0", "--actions", "1", "--out", out});
  unsetenv("FULLCYCLE_POW_KERNEL");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, StartsWith("fullcycle-sim: FULLCYCLE_POW_KERNEL=fastest: expected avx512"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("preset defaults replay without a config file or --steps", "[differential]") {
  const testing::TempDir dir;
  for (const char* name : {"v0_s1.jsonl", "fast_s3.jsonl"}) {
    const std::string path = GoldenFile(name);
    INFO(path);
    const TrajectoryFile golden = ReadTrajectoryFile(path);
    REQUIRE(EnvConfigToJson(golden.replay.env.config) ==
            EnvConfigToJson(env::PresetConfig(golden.replay.env.preset)));
    std::vector<std::string> args = {"--preset",  golden.replay.env.preset,
                                     "--seed",    std::to_string(golden.replay.seed),
                                     "--actions", ActionsFlag(golden.replay.actions),
                                     "--out",     dir.File("out.jsonl")};
    if (golden.replay.continue_after_done) args.push_back("--continue-after-done");
    const RunResult run = RunSim(dir, args);
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const TrajectoryFile produced = ReadTrajectoryFile(dir.File("out.jsonl"));
    CHECK(produced.replay.steps == golden.replay.steps);  // the preset's duration in steps
    const auto mismatch = CompareRecords(golden.records, produced.records);
    if (mismatch) FAIL_CHECK(FormatMismatch(*mismatch, path));
  }
}

TEST_CASE("fullcycle-sim rejects bad input with exit code 2 and one line", "[sim]") {
  const testing::TempDir dir;
  const std::string out = dir.File("out.jsonl");
  const std::string bad_key = dir.File("bad_key.yaml");
  std::ofstream(bad_key) << "env:\n  preset: highway-fast-v0\n  lane_count: 3\n";
  const std::string bad_range = dir.File("bad_range.yaml");
  std::ofstream(bad_range) << "env:\n  policy_frequency: 30\n";
  struct Case {
    std::vector<std::string> args;
    std::string message;  // expected in the one stderr line
  };
  const std::vector<Case> cases = {
      {{"--config", bad_key, "--seed", "0", "--actions", "1", "--out", out},
       bad_key + ": env.lane_count: unknown key; valid keys: preset, observation, "},
      {{"--config", bad_range, "--seed", "0", "--actions", "1", "--out", out},
       bad_range + ": env.policy_frequency: must be <= simulation_frequency (15), got 30"},
      {{"--seed", "0", "--actions", "1,7,0", "--out", out},
       "--actions: item 2 is \"7\"; actions are 0 LANE_LEFT, 1 IDLE, 2 LANE_RIGHT, 3 FASTER, "
       "4 SLOWER"},
      {{"--seed", "0", "--actions", "1,x", "--out", out}, "--actions: item 2 is \"x\""},
      {{"--seed", "0", "--actions", "", "--out", out}, "--actions: item 1 is \"\""},
      {{"--config", dir.File("missing.yaml"), "--seed", "0", "--actions", "1", "--out", out},
       "missing.yaml"},
      {{"--preset", "highway-v9", "--seed", "0", "--actions", "1", "--out", out}, "--preset"},
      {{"--seed", "-1", "--actions", "1", "--out", out},
       "--seed: expected an integer in [0, 18446744073709551615], got \"-1\""},
      {{"--seed", "1.5", "--actions", "1", "--out", out}, "--seed: expected an integer"},
      {{"--seed", "0", "--actions", "1", "--episodes", "0", "--out", out},
       "--episodes: expected a positive integer, got \"0\""},
      {{"--seed", "0", "--actions", "1", "--steps", "2.5", "--out", out},
       "--steps: expected a positive integer, got \"2.5\""},
      {{"--seed", "0", "--actions", "1", "--steps", "+", "--out", out},
       "--steps: expected a positive integer, got \"+\""},
      {{"--seed", "0", "--actions", "1", "--steps", "+-3", "--out", out},
       "--steps: expected a positive integer, got \"+-3\""},
      {{"--seed", "0", "--actions", "1", "--episodes", "99999999999999999999", "--out", out},
       "--episodes: expected a positive integer below 2^63, got \"99999999999999999999\""},
      {{"--seed", "0", "--actions", "1"}, "--out"},
      {{"--seed", "0", "--actions", "1,1", "--continue-after-done", "--steps", "3", "--out", out},
       "too few actions: 1 episode(s) of 3 steps, continued after done, need 3, got 2"},
      {{"--seed", "0", "--actions", "1,1", "--out", out},
       "too few actions: 2 given, but episode 0 goes on to step 3 (at least 3 needed)"},
      {{"--seed", "0", "--actions", "1", "--out", dir.File("no/dir/out.jsonl")},
       "cannot create the output file"},
  };
  for (const Case& c : cases) {
    std::string joined;
    for (const auto& arg : c.args) joined += " " + arg;
    INFO("fullcycle-sim" << joined);
    const RunResult run = RunSim(dir, c.args);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, StartsWith("fullcycle-sim: ") && Contains(c.message));
    CHECK(LineCount(run.err) == 1);
    CHECK_FALSE(std::filesystem::exists(out));  // never a partial output file
  }
  // No temporary files are left behind either.
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(out).parent_path())) {
    CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
  }
}

TEST_CASE("fullcycle-sim takes experiment configs: includes and env attacks", "[sim]") {
  testing::TempDir dir;
  const std::string configs = FULLCYCLE_CONFIGS_DIR;
  const std::vector<std::string> run = {"--seed", "3", "--actions", "1,1,1,1,1", "--steps", "5"};
  auto replay = [&](const std::string& config, const std::string& out) {
    std::vector<std::string> args = {"--config", configs + "/" + config, "--out", dir.File(out)};
    args.insert(args.end(), run.begin(), run.end());
    const RunResult r = RunSim(dir, args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return ReadTrajectoryFile(dir.File(out));
  };
  // A textbook variant takes its env from textbook_base.yaml: the paper road.
  const TrajectoryFile plain = replay("variants/textbook_dqn_none.yaml", "plain.jsonl");
  CHECK(plain.replay.env.config.lanes_count == 5);
  CHECK(plain.replay.env.config.vehicles_count == 19);
  CHECK(plain.replay.attacks.empty());
  CHECK(plain.records.front().others.size() == 19);
  // The action attack adds lane obstacles: stationary vehicles beyond the 19 cars.
  const TrajectoryFile action = replay("variants/textbook_dqn_action.yaml", "action.jsonl");
  CHECK(action.replay.attacks.size() == 1);
  const auto& others = action.records.back().others;
  REQUIRE(others.size() > 19);
  for (std::size_t i = 19; i < others.size(); ++i) CHECK(others[i].speed == 0.0);
  // The observation attack needs an agent.
  const RunResult r = RunSim(dir, {"--config", configs + "/dqn_observation.yaml", "--seed", "1",
                                   "--actions", "1", "--out", dir.File("obs.jsonl")});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("observation attack"));
}

TEST_CASE("fullcycle-sim --help explains the flags", "[sim]") {
  const testing::TempDir dir;
  const RunResult run = RunSim(dir, {"--help"});
  CHECK(run.exit_code == 0);
  for (const char* flag :
       {"--replay", "--config", "--preset", "--seed", "--actions", "--episodes", "--steps",
        "--continue-after-done", "--out", "highway-fast-v0", "4 SLOWER"}) {
    CHECK_THAT(run.out, Contains(flag));
  }
}

}  // namespace
}  // namespace fullcycle::lib
