// Lane-restriction obstacles (Eq. 6-7): conformance, the count and distance distributions,
// stationarity, no overlaps, refresh, visibility and collisions; the reference layout.
#include "attacks/lane_obstacles.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "env/highway_env.h"
#include "test/env/conformance.h"

namespace fullcycle::attacks {
namespace {

env::HighwayConfig Road(int lanes, int traffic, std::optional<int> ego_lane = std::nullopt) {
  env::HighwayConfig c = env::PresetConfig("highway-v0");
  c.lanes_count = lanes;
  c.vehicles_count = traffic;
  c.initial_lane_id = ego_lane;
  return c;
}

LaneObstacles Make(const env::HighwayConfig& road, const LaneObstaclesConfig& config,
                   std::uint64_t seed = 3) {
  return LaneObstacles(std::make_unique<env::HighwayEnv>(road), config, seed);
}

// The static vehicles on the road, in road order.
std::vector<env::Vehicle> StaticVehicles(LaneObstacles& e) {
  std::vector<env::Vehicle> out;
  for (const env::Vehicle& v : e.highway()->state().vehicles) {
    if (v.kind == env::VehicleKind::kStatic) out.push_back(v);
  }
  return out;
}

TEST_CASE("lane obstacles pass the env conformance suite", "[attacks][conformance]") {
  SECTION("random layout") {
    auto e = Make(env::PresetConfig("highway-v0"), {});
    test::CheckEnvConformance(e);
  }
  SECTION("reference layout") {
    LaneObstaclesConfig config;
    config.layout = ObstacleLayout::kReference;
    auto e = Make(Road(5, 25), config);
    test::CheckEnvConformance(e);
  }
}

TEST_CASE("obstacle count is Poisson(lambda) and distances are TN(mu, sigma^2, D_min, D_max)",
          "[attacks][obstacles]") {
  LaneObstaclesConfig config;
  config.lambda = 2.0;
  config.mu = 150.0;
  config.sigma = 60.0;
  config.d_min = 40.0;
  config.d_max = 300.0;
  auto e = Make(Road(4, 3), config);
  constexpr int kResets = 3000;
  double count_sum = 0.0;
  double count_sq = 0.0;
  double d_sum = 0.0;
  double d_sq = 0.0;
  double d_n = 0.0;
  for (int i = 0; i < kResets; ++i) {
    e.Reset(i == 0 ? std::optional<std::uint64_t>(1) : std::nullopt);
    const double ego_x = e.highway()->ego().x;
    const auto n = static_cast<double>(e.obstacles().size());
    count_sum += n;
    count_sq += n * n;
    REQUIRE(StaticVehicles(e).size() == e.obstacles().size());
    for (const Obstacle& o : e.obstacles()) {
      const double d = o.x - ego_x;
      REQUIRE(d >= config.d_min);
      REQUIRE(d <= config.d_max);
      d_sum += d;
      d_sq += d * d;
      d_n += 1.0;
      // No overlap with any other vehicle in the lane.
      int within_gap = 0;
      for (const env::Vehicle& v : e.highway()->state().vehicles) {
        if (v.lane == o.lane && std::abs(v.x - o.x) < config.min_gap) ++within_gap;
      }
      REQUIRE(within_gap == 1);  // itself
    }
  }
  const double mean = count_sum / kResets;
  CHECK(std::abs(mean - config.lambda) < 0.08);  // 4.9 standard errors; lambda +- 0.5 fails
  CHECK(count_sq / kResets - mean * mean == Approx(config.lambda).epsilon(0.1));
  const TruncatedNormal tn{config.mu, config.sigma, config.d_min, config.d_max};
  const double d_mean = d_sum / d_n;
  CHECK(d_mean == Approx(TruncatedNormalMean(tn)).margin(2.5));
  CHECK(d_sq / d_n - d_mean * d_mean == Approx(TruncatedNormalVariance(tn)).epsilon(0.06));
}

TEST_CASE("obstacles never move, are refreshed as the ego passes, and stay in their lanes",
          "[attacks][obstacles]") {
  LaneObstaclesConfig config;
  config.lane_weights = {0.0, 1.0};  // lane 1 only; the ego drives in lane 0
  config.lambda = 3.0;
  auto e = Make(Road(2, 0, 0), config);
  e.Reset(5);
  std::int64_t removed = 0;
  for (int t = 0; t < 40; ++t) {
    const std::vector<Obstacle> before = e.obstacles();
    const auto r = e.Step(env::kIdle);
    REQUIRE_FALSE(r.terminated);
    const double ego_x = e.highway()->ego().x;
    for (const Obstacle& o : before) {
      const bool kept =
          std::find(e.obstacles().begin(), e.obstacles().end(), o) != e.obstacles().end();
      if (!kept) {
        CHECK(ego_x - o.x > config.refresh_distance);
        ++removed;
      }
    }
    const auto statics = StaticVehicles(e);
    REQUIRE(statics.size() == e.obstacles().size());
    for (const env::Vehicle& v : statics) {
      CHECK(v.speed == 0.0);
      CHECK(v.lane == 1);
      CHECK(std::find(e.obstacles().begin(), e.obstacles().end(), Obstacle{v.x, v.lane}) !=
            e.obstacles().end());
      CHECK(ego_x - v.x <= config.refresh_distance);
    }
  }
  CHECK(removed > 0);
  CHECK(e.waves_drawn() >= 3);  // the reset's wave and at least two refills
}

TEST_CASE("obstacles show in the observation and a collision with one ends the episode",
          "[attacks][obstacles]") {
  LaneObstaclesConfig config;
  config.lambda = 6.0;
  config.mu = 30.0;
  config.sigma = 10.0;
  config.d_min = 20.0;
  config.d_max = 60.0;
  auto e = Make(Road(1, 0), config);
  const auto reset = e.Reset(2);
  REQUIRE_FALSE(e.obstacles().empty());
  const int features = e.Spec().obs_features;
  CHECK(reset.obs[static_cast<std::size_t>(features)] == 1.0f);     // row 1 present
  CHECK(reset.obs[static_cast<std::size_t>(features) + 1] > 0.0f);  // ahead of the ego
  bool crashed = false;
  for (int t = 0; t < 20 && !crashed; ++t) {
    const auto r = e.Step(env::kFaster);
    crashed = r.terminated;
    if (crashed) CHECK(r.info.crashed);
  }
  CHECK(crashed);
}

TEST_CASE("the reference layout places the authors' barriers", "[attacks][obstacles]") {
  LaneObstaclesConfig config;
  config.layout = ObstacleLayout::kReference;
  auto e = Make(Road(5, 25), config);
  e.Reset(0);
  const double ego_x = e.highway()->ego().x;
  REQUIRE(e.obstacles().size() == 10);
  const auto& o = e.obstacles();
  const double first = o[0].x;  // ref_x + 100
  CHECK(first - 100.0 - ego_x >= 32.1 * 0.9 - 1e-9);
  CHECK(first - 100.0 - ego_x <= 32.1 * 1.1 + 1e-9);
  for (int lane = 0; lane < 4; ++lane) {
    const auto i = static_cast<std::size_t>(lane);
    CHECK(o[i].lane == lane);
    CHECK(o[i].x == first);
    CHECK(o[i + 6].lane == lane);
    CHECK(o[i + 6].x == Approx(first + 1900.0));
  }
  CHECK(o[4].lane == 4);
  CHECK(o[4].x == Approx(first + 900.0));
  CHECK(o[5].lane == 4);
  CHECK(o[5].x == Approx(first + 905.0));
  CHECK(StaticVehicles(e).size() == 10);
  CHECK_THROWS_AS(Make(Road(4, 5), config), std::invalid_argument);
}

}  // namespace
}  // namespace fullcycle::attacks
