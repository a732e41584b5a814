// The native highway model: conformance, determinism, and the edge cases of SPEC section 11.
#include "env/highway_env.h"

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>

#include "env/dynamics.h"
#include "test/env/conformance.h"

namespace fullcycle::env {
namespace {

HighwayConfig PaperRoad() {
  HighwayConfig c = PresetConfig("highway-v0");
  c.lanes_count = 5;
  c.vehicles_count = 19;
  c.simulation_frequency = 10;
  c.reward_speed_range = {20.0, 32.0};
  return c;
}

// FNV-1a over the bits of every observation entry and reward of a random-action run.
std::uint64_t RunHash(const HighwayConfig& config, std::uint64_t seed, int steps) {
  HighwayEnv e(config);
  NumpyRng actions(seed + 100);
  std::uint64_t hash = 1469598103934665603ULL;
  auto mix = [&hash](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      hash ^= (v >> (8 * i)) & 0xff;
      hash *= 1099511628211ULL;
    }
  };
  auto mix_obs = [&](const std::vector<float>& obs) {
    for (float x : obs) mix(std::bit_cast<std::uint32_t>(x));
  };
  mix_obs(e.Reset(seed).obs);
  for (int t = 0; t < steps; ++t) {
    const StepResult r = e.Step(static_cast<int>(actions.Integers(kNumActions)));
    mix_obs(r.obs);
    mix(std::bit_cast<std::uint64_t>(r.reward));
    mix(static_cast<std::uint64_t>(r.terminated) * 2 + static_cast<std::uint64_t>(r.truncated));
    if (r.terminated || r.truncated) mix_obs(e.Reset(std::nullopt).obs);
  }
  return hash;
}

TEST_CASE("highway-v0 passes the env conformance suite", "[env][conformance]") {
  HighwayEnv e(PaperRoad());
  test::CheckEnvConformance(e);
}

TEST_CASE("highway-fast-v0 passes the env conformance suite", "[env][conformance]") {
  HighwayEnv e(PresetConfig("highway-fast-v0"));
  test::CheckEnvConformance(e);
}

TEST_CASE("unnormalised observations are unbounded in the spec", "[env][conformance]") {
  HighwayConfig c = PaperRoad();
  c.observation.normalize = false;
  HighwayEnv e(c);
  CHECK(std::isinf(e.Spec().obs_high));
  test::CheckEnvConformance(e, 100);
}

TEST_CASE("same seed same trajectory, other seed other trajectory", "[env][determinism]") {
  CHECK(RunHash(PaperRoad(), 3, 300) == RunHash(PaperRoad(), 3, 300));
  CHECK(RunHash(PaperRoad(), 3, 300) != RunHash(PaperRoad(), 4, 300));
}

constexpr std::uint64_t kGoldenHash = 10763398864230640419ULL;

TEST_CASE("golden hash of a long paper-road run", "[env][determinism]") {
  // Recorded from this model, which replays highway-env's trajectories bit for bit; a change
  // here means the simulation changed.
  const std::uint64_t observed = RunHash(PaperRoad(), 2024, 3000);
  INFO("observed hash: " << observed);
  CHECK(observed == kGoldenHash);
}

TEST_CASE("Step before Reset is an error", "[env]") {
  HighwayEnv e(PaperRoad());
  CHECK_THROWS_AS(e.Step(1), std::logic_error);
}

TEST_CASE("lane changes: border no-op, computed from the target lane", "[env][dynamics]") {
  HighwayConfig c = PaperRoad();
  c.initial_lane_id = 0;
  c.vehicles_count = 0;
  HighwayEnv e(c);
  e.Reset(1);
  CHECK(e.ego().target_lane == 0);
  e.Step(kLaneLeft);  // LANE_LEFT in lane 0: no-op
  CHECK(e.ego().target_lane == 0);
  CHECK(e.ego().lane == 0);
  EnvState state = e.state();
  Road road{5, 30.0};
  EgoParams params;
  ApplyMetaAction(state.vehicles[0], kLaneRight, road, params);
  ApplyMetaAction(state.vehicles[0], kLaneRight, road, params);
  CHECK(state.vehicles[0].target_lane == 2);  // from the target lane, both within 8 m
  ApplyMetaAction(state.vehicles[0], kLaneRight, road, params);
  CHECK(state.vehicles[0].target_lane == 2);  // lane 3 is more than 8 m away: not reachable
}

TEST_CASE("FASTER and SLOWER recompute the index from the actual speed", "[env][dynamics]") {
  const std::vector<double> speeds = {20.0, 25.0, 30.0};
  CHECK(SpeedToIndex(22.5, speeds) == 0);  // round half to even
  CHECK(SpeedToIndex(27.5, speeds) == 2);
  CHECK(SpeedToIndex(21.0, speeds) == 0);
  CHECK(SpeedToIndex(45.0, speeds) == 2);
  Vehicle ego;
  ego.kind = VehicleKind::kEgo;
  ego.speed = 21.0;
  ego.target_speed = 25.0;
  ego.speed_index = 1;
  Road road{4, 30.0};
  EgoParams params;
  ApplyMetaAction(ego, kFaster, road, params);
  CHECK(ego.target_speed == 25.0);  // index round(0.2) + 1 = 1
  ego.speed = 30.0;
  ApplyMetaAction(ego, kFaster, road, params);
  CHECK(ego.speed_index == 2);  // FASTER at the top index is a no-op
  ego.speed = 20.0;
  ApplyMetaAction(ego, kSlower, road, params);
  CHECK(ego.speed_index == 0);
  CHECK(ego.target_speed == 20.0);
}

TEST_CASE("the right-lane reward follows the target lane", "[env][reward]") {
  HighwayConfig c = PaperRoad();
  c.initial_lane_id = 2;
  c.vehicles_count = 0;
  HighwayEnv e(c);
  e.Reset(1);
  const StepResult r = e.Step(kLaneRight);
  CHECK(e.ego().target_lane == 3);
  CHECK(r.info.rewards.right_lane == 0.75);
}

// The authors' reward (docs/authors-code.md §2.5), computed by hand from the step's info.
double HandReferenceReward(const StepResult& r, bool reasonable) {
  const double speed = std::clamp((r.info.speed - 20.0) / 12.0, 0.0, 1.0);
  const double sum = (r.info.crashed ? -1.0 : 0.0) + 0.5 * speed + (reasonable ? 0.5 : 0.0);
  return (sum + 1.0) / 2.0;
}

TEST_CASE("the reference reward: speed, reasonable-action bonus and crash", "[env][reward]") {
  HighwayConfig c = PaperRoad();
  c.reward_function = RewardFunction::kReference;
  c.high_speed_reward = 0.5;
  c.initial_lane_id = 0;
  c.vehicles_count = 1;
  HighwayEnv e(c);
  e.Reset(1);
  // LANE_LEFT in the leftmost lane: no bonus; then LANE_RIGHT from lane 0 earns it.
  StepResult r = e.Step(kLaneLeft);
  REQUIRE_FALSE(r.info.crashed);
  CHECK(r.reward == Approx(HandReferenceReward(r, false)).margin(1e-12));
  r = e.Step(kLaneRight);
  CHECK(r.reward == Approx(HandReferenceReward(r, true)).margin(1e-12));
  CHECK(r.reward != Approx(HandReferenceReward(r, false)).margin(1e-3));
  // A crash costs collision_reward but keeps the speed and reasonable terms (0.354 at 25 m/s).
  EnvState state = e.state();
  state.vehicles[1].x = state.vehicles[0].x + 3.0;
  state.vehicles[1].y = state.vehicles[0].y;
  e.set_state(state);
  r = e.Step(kIdle);
  REQUIRE(r.info.crashed);
  CHECK(r.reward == Approx(HandReferenceReward(r, true)).margin(1e-12));
  CHECK(r.clean_reward == r.reward);
}

TEST_CASE("the ego's absolute x saturates at 1 in the observation", "[env][observation]") {
  HighwayEnv e(PaperRoad());
  const ResetResult r = e.Reset(1);
  REQUIRE(e.ego().x < 200.0);
  CHECK(r.obs[1] < 1.0f);
  StepResult s = e.Step(kIdle);
  for (int t = 0; t < 3 && e.ego().x <= 200.0; ++t) s = e.Step(kIdle);
  REQUIRE(e.ego().x > 200.0);
  CHECK(s.obs[1] == 1.0f);
  CHECK(s.obs[0] == 1.0f);  // presence
}

TEST_CASE("a crash ends the episode and the crashed ego brakes to a stop", "[env][collision]") {
  HighwayConfig c = PaperRoad();
  c.vehicles_count = 1;
  c.initial_lane_id = 0;
  HighwayEnv e(c);
  e.Reset(1);
  EnvState state = e.state();
  state.vehicles[1].x = state.vehicles[0].x + 3.0;  // overlapping, same lane
  state.vehicles[1].y = state.vehicles[0].y;
  e.set_state(state);
  const StepResult r = e.Step(kIdle);
  CHECK(r.terminated);
  CHECK(r.info.crashed);
  CHECK(e.state().vehicles[1].crashed);
  const double speed = e.ego().speed;
  e.Step(kFaster);
  CHECK(e.ego().speed < speed);  // a = -v while crashed
}

}  // namespace
}  // namespace fullcycle::env
