// Differential test: every recorded highway-env trajectory replays bit for bit through the C++
// API (lib::Replay on env::HighwayEnv), and the replay's episode bookkeeping matches.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "golden_files.h"
#include "lib/replay.h"
#include "lib/trajectory_compare.h"
#include "lib/trajectory_file.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;

using testing::GoldenFile;
using testing::GoldenFiles;

TEST_CASE("every golden trajectory replays exactly through the C++ API", "[differential]") {
  const auto files = GoldenFiles();
  REQUIRE(files.size() >= 20);
  for (const auto& path : files) {
    const TrajectoryFile golden = ReadTrajectoryFile(path);
    const std::vector<TrajectoryRecord> produced = Replay(golden.replay);
    const auto mismatch = CompareRecords(golden.records, produced);
    if (mismatch) FAIL_CHECK(FormatMismatch(*mismatch, path));
    SUCCEED(path);
  }
}

TEST_CASE("replays stream the same records as they collect", "[differential]") {
  const TrajectoryFile golden = ReadTrajectoryFile(GoldenFile("paper_multi_s0.jsonl"));
  std::vector<TrajectoryRecord> streamed;
  Replay(golden.replay, [&](const TrajectoryRecord& record) { streamed.push_back(record); });
  CHECK_FALSE(CompareRecords(Replay(golden.replay), streamed).has_value());
  // Three episodes, each ended by a crash; only the first reset is seeded.
  int resets = 0;
  for (const auto& record : streamed) {
    if (record.type != RecordType::kReset) continue;
    CHECK(record.seeded == (resets == 0));
    CHECK(record.episode == resets++);
  }
  CHECK(resets == 3);
}

TEST_CASE("episode ends: done stops an episode unless continue_after_done", "[differential]") {
  ReplaySpec spec;
  spec.env.preset = "highway-fast-v0";
  spec.env.config = env::PresetConfig("highway-fast-v0");
  spec.seed = 3;
  spec.episodes = 2;
  spec.steps = 2;
  spec.continue_after_done = true;
  spec.actions = {1, 1, 1, 1};
  std::vector<TrajectoryRecord> records = Replay(spec);
  REQUIRE(records.size() == 6);  // reset, step, step per episode
  CHECK(records[3].type == RecordType::kReset);
  CHECK(records[5].t == 2);

  // Truncation at the config's duration ends each episode when not continuing.
  spec.env.config.duration = 2.0;
  spec.steps = 5;
  spec.continue_after_done = false;
  records = Replay(spec);
  REQUIRE(records.size() == 6);
  CHECK(records[2].truncated);
  CHECK(StepsToTruncation(spec.env.config) == 2);

  spec.actions = {1, 1, 1};
  CHECK_THROWS_WITH(
      Replay(spec),
      "too few actions: 3 given, but episode 1 goes on to step 2 (at least 4 needed)");
  spec.continue_after_done = true;
  CHECK_THROWS_WITH(
      Replay(spec),
      "too few actions: 2 episode(s) of 5 steps, continued after done, need 10, got 3");
  spec.actions = {1, 7};
  CHECK_THROWS_WITH(Replay(spec), Contains("action 2 is 7; actions are 0 LANE_LEFT, 1 IDLE"));
}

TEST_CASE("steps to truncation follow highway-env's float clock", "[differential]") {
  env::HighwayConfig config = env::PresetConfig("highway-v0");
  CHECK(StepsToTruncation(config) == 40);
  config.policy_frequency = 3;
  config.duration = 1.0;
  CHECK(StepsToTruncation(config) == 3);
  // 1/3 accumulated 6 times is 1.9999999999999998 < 2: highway-env truncates one step later.
  config.duration = 2.0;
  CHECK(StepsToTruncation(config) == 7);
  config.duration = 0.01;
  CHECK(StepsToTruncation(config) == 1);
}

}  // namespace
}  // namespace fullcycle::lib
