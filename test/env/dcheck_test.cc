// FULLCYCLE_DCHECK in the Debug build: a run with consistent caches fails no check, and a cache
// made inconsistent on purpose is caught. Skipped (exit 77) where the checks are compiled out.
#define CATCH_CONFIG_RUNNER
#include "env/dcheck.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "env/highway_env.h"

namespace fullcycle::env {
namespace testing {

// Reaches past the interfaces that keep the caches consistent.
struct DcheckAccess {
  static void SetCosSin(Heading& heading, double cos, double sin) {
    heading.cos_ = cos;
    heading.sin_ = sin;
  }
  static EnvState& State(HighwayEnv& env) { return env.state_; }
  static bool XOrderCurrent(const HighwayEnv& env) { return env.caches_.x_order_current; }
  static bool LaneIndexCurrent(const HighwayEnv& env) { return env.caches_.lane_index_current; }
  static bool LanesCurrent(const HighwayEnv& env) { return env.caches_.lanes_current; }
};

}  // namespace testing
namespace {

using testing::DcheckAccess;

std::vector<std::string> failed_checks;  // the conditions the recording handler saw

void RecordFailure(const char* condition, const char* /*file*/, int /*line*/) {
  failed_checks.emplace_back(condition);
}

// Records failed checks instead of aborting, for one scope.
class RecordFailures {
 public:
  RecordFailures() : previous_(SetDcheckHandler(RecordFailure)) { failed_checks.clear(); }
  ~RecordFailures() { SetDcheckHandler(previous_); }
  RecordFailures(const RecordFailures&) = delete;
  RecordFailures& operator=(const RecordFailures&) = delete;

 private:
  DcheckHandler previous_;
};

bool Failed(const std::string& check) {
  for (const std::string& condition : failed_checks) {
    if (condition.find(check) != std::string::npos) return true;
  }
  return false;
}

bool AllCachesCurrent(const HighwayEnv& env) {
  return DcheckAccess::LanesCurrent(env) && DcheckAccess::XOrderCurrent(env) &&
         DcheckAccess::LaneIndexCurrent(env);
}

// A few cars, stepped until a step ends with every cache held valid.
HighwayEnv QuietRoad() {
  HighwayConfig config = PresetConfig("highway-v0");
  config.vehicles_count = 3;
  HighwayEnv env(config);
  env.Reset(5);
  for (int t = 0; t < 40 && !(t > 0 && AllCachesCurrent(env)); ++t) env.Step(kIdle);
  return env;
}

TEST_CASE("a run with consistent caches fails no check", "[env][dcheck]") {
  RecordFailures record;
  HighwayEnv env(PresetConfig("highway-v0"));
  env.Reset(1);
  for (int t = 0; t < 40; ++t) env.Step(t % kNumActions);
  CHECK(failed_checks.empty());
}

TEST_CASE("a stale sine of a heading is caught", "[env][dcheck]") {
  RecordFailures record;
  Heading heading;
  heading.Set(0.5);
  REQUIRE(failed_checks.empty());
  DcheckAccess::SetCosSin(heading, std::cos(0.5), 0.0);
  heading.Set(0.5);  // the same angle: the cosine and sine are kept, not recomputed
  CHECK(Failed("CacheMatches()"));

  failed_checks.clear();
  HighwayEnv env = QuietRoad();
  DcheckAccess::SetCosSin(DcheckAccess::State(env).vehicles[1].heading, 1.0, 0.25);
  env.Step(kIdle);
  CHECK(Failed("HeadingsMatch()"));
}

TEST_CASE("a vehicle moved behind the caches' back is caught in the next frame", "[env][dcheck]") {
  RecordFailures record;
  HighwayEnv env = QuietRoad();
  REQUIRE(failed_checks.empty());
  REQUIRE(AllCachesCurrent(env));
  // The ego jumps ahead of every car and one lane over: its lane, the x order and the lane
  // rows are all stale.
  Vehicle& ego = DcheckAccess::State(env).vehicles.front();
  ego.x += 1000.0;
  ego.y += kLaneWidth;
  env.Step(kIdle);
  CHECK(Failed("LanesMatch()"));
  CHECK(Failed("XOrderMatches()"));
  CHECK(Failed("LaneIndexMatches()"));
}

TEST_CASE("set_state drops the caches: a restored state fails no check", "[env][dcheck]") {
  RecordFailures record;
  HighwayEnv env = QuietRoad();
  EnvState state = env.state();
  state.vehicles.front().x += 1000.0;
  state.vehicles.front().y += kLaneWidth;
  env.set_state(state);
  env.Step(kIdle);
  CHECK(failed_checks.empty());
}

}  // namespace
}  // namespace fullcycle::env

int main(int argc, char** argv) {
  if (!fullcycle::env::kDebugChecks) {
    std::printf("skipped: the debug checks are compiled out in this build type (Debug has them)\n");
    return 77;  // CTest's SKIP_RETURN_CODE
  }
  return Catch::Session().run(argc, argv);
}
