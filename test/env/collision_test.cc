// The collision pass on hand-built pairs (side by side below and above a vehicle width apart,
// aligned and turned, and the impact displacement of an overlap), and its pruned form against the
// full polygon test on random scenes and around random contacts.
#include "env/collision.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "env/math_util.h"
#include "env/neighbours.h"
#include "env/numpy_rng.h"
#include "test/env/test_vehicles.h"

namespace fullcycle::env {
namespace {

using testing::VehicleAt;

TEST_CASE("side by side: a crash below a vehicle width apart, none above", "[env][collision]") {
  constexpr double kDt = 1.0 / 15;
  for (double gap : {1.9, 1.999, 2.001, 2.1, 4.0}) {
    Vehicle a = VehicleAt(100.0, 4.0, 0.0, 25.0);
    Vehicle b = VehicleAt(101.0, 4.0 + gap, 0.0, 25.0);
    HandleCollision(a, b, kDt);
    const bool expected = gap < 2.0;
    CHECK(a.crashed == expected);
    CHECK(b.crashed == expected);
    CHECK(a.has_impact == expected);
  }
}

TEST_CASE("a turned vehicle reaches across more than a width", "[env][collision]") {
  // Turned by 0.5 rad, the rectangle spans 2.5 sin 0.5 + cos 0.5 = 2.08 m to each side.
  Vehicle a = VehicleAt(100.0, 4.0, 0.0, 25.0);
  Vehicle b = VehicleAt(100.0, 6.5, 0.5, 25.0);
  HandleCollision(a, b, 1.0 / 15);
  CHECK(a.crashed);
  CHECK(b.crashed);
}

TEST_CASE("nearly aligned: a turn of 1e-3 rad reaches across, 1e-10 rad does not",
          "[env][collision]") {
  // The rectangle turned by t spans cos t + 2.5 sin t to each side: 1.0025 m for t = 1e-3, more
  // than the 1.001 m to the other vehicle's edge at 2.001 m; for t = 1e-10 it stays below.
  for (const double turn : {1e-3, -1e-3, 1e-10, -1e-10}) {
    for (const bool turned_first : {true, false}) {
      Vehicle a = VehicleAt(100.0, 4.0, turned_first ? turn : 0.0, 25.0);
      Vehicle b = VehicleAt(100.5, 6.001, turned_first ? 0.0 : turn, 24.0);
      HandleCollision(a, b, 1.0 / 15);
      const bool expected = std::fabs(turn) > 1e-6;
      CHECK(a.crashed == expected);
      CHECK(b.crashed == expected);
    }
  }
}

TEST_CASE("an overlap pushes the two vehicles apart along the separating axis",
          "[env][collision]") {
  Vehicle a = VehicleAt(100.0, 4.0, 0.0, 20.0);
  Vehicle b = VehicleAt(104.0, 4.0, 0.0, 20.0);  // 1 m overlap lengthwise, same speed
  HandleCollision(a, b, 0.1);
  REQUIRE(a.has_impact);
  CHECK(a.impact_x == Approx(-0.5));
  CHECK(b.impact_x == Approx(0.5));
  CHECK(a.impact_y == 0.0);
}

// What the collision pass writes: the same crashes and impacts.
void RequireSameOutcome(const Vehicle& got, const Vehicle& want) {
  REQUIRE(got.crashed == want.crashed);
  REQUIRE(got.has_impact == want.has_impact);
  REQUIRE(got.impact_x == want.impact_x);
  REQUIRE(got.impact_y == want.impact_y);
}

TEST_CASE("the pruned collision pass equals testing every pair in road order", "[env][collision]") {
  NumpyRng rng(23);
  CollisionScratch scratch;
  XOrder order;
  int crashes = 0;
  for (int scene = 0; scene < 2000; ++scene) {
    const int n = 2 + static_cast<int>(rng.Integers(25));
    std::vector<Vehicle> vehicles;
    for (int i = 0; i < n; ++i) {
      // Dense and often turned, so that many pairs pass the broad phase and some overlap.
      const double headings[] = {0.0, 0.0, rng.Uniform(-1e-9, 1e-9), rng.Uniform(-0.3, 0.3)};
      const double heading = headings[rng.Integers(std::size(headings))];
      vehicles.push_back(
          VehicleAt(rng.Uniform(0.0, 60.0),
                    4.0 * static_cast<double>(rng.Integers(3)) + rng.Uniform(-1.5, 1.5), heading,
                    rng.Uniform(-5.0, 35.0)));
      vehicles.back().check_collisions = rng.Integers(4) != 0;
    }
    std::vector<Vehicle> expected = vehicles;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        HandleCollision(expected[static_cast<std::size_t>(i)],
                        expected[static_cast<std::size_t>(j)], 0.1);
      }
    }
    order.index.clear();
    SortByX(vehicles, order);
    HandleCollisions(vehicles, order, 0.1, scratch);
    for (int i = 0; i < n; ++i) {
      const Vehicle& got = vehicles[static_cast<std::size_t>(i)];
      RequireSameOutcome(got, expected[static_cast<std::size_t>(i)]);
      if (got.crashed) ++crashes;
    }
  }
  CHECK(crashes > 1000);  // the narrow phase did work
}

TEST_CASE("pairs near contact, turned any way and far out: the pruned pass equals the polygon test",
          "[env][collision]") {
  // Two vehicles placed around the distance where their swept rectangles start to touch (found by
  // bisection on the reference), so that the separation tests' margins are what decides: the
  // pruned pass (its skips included) must give the reference's crashes and impacts.
  NumpyRng rng(31);
  CollisionScratch scratch;
  XOrder order;
  int touching = 0;
  int apart = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double origin = rng.Integers(2) == 0 ? rng.Uniform(0.0, 100.0) : rng.Uniform(-1e5, 1e5);
    const double direction = rng.Uniform(-kPi, kPi);
    const double heading_a = rng.Integers(3) == 0 ? rng.Uniform(-kPi, kPi) : rng.Uniform(-0.3, 0.3);
    const double heading_b = rng.Integers(3) == 0 ? rng.Uniform(-kPi, kPi) : rng.Uniform(-0.3, 0.3);
    const double speed_a = rng.Uniform(-5.0, 40.0);
    const double speed_b = rng.Uniform(-5.0, 40.0);
    const double dt = rng.Integers(2) == 0 ? 0.1 : 1.0 / 15;
    auto pair_at = [&](double distance) {
      return std::vector<Vehicle>{
          VehicleAt(origin, 4.0, heading_a, speed_a),
          VehicleAt(origin + distance * std::cos(direction), 4.0 + distance * std::sin(direction),
                    heading_b, speed_b)};
    };
    auto reference_touches = [&](double distance) {
      std::vector<Vehicle> v = pair_at(distance);
      HandleCollision(v[0], v[1], dt);
      return v[0].has_impact || v[0].crashed;
    };
    // The touching distance lies within [0, 20] m for these speeds: bisect it, then test around it.
    double lo = 0.0;
    double hi = 20.0;
    if (!reference_touches(lo) || reference_touches(hi)) continue;
    for (int step = 0; step < 60; ++step) {
      const double mid = 0.5 * (lo + hi);
      (reference_touches(mid) ? lo : hi) = mid;
    }
    const double offsets[] = {-1e-3, -1e-7, -1e-9, 0.0, 1e-9, 1e-7, 1e-5, 1e-3};
    for (const double offset : offsets) {
      std::vector<Vehicle> expected = pair_at(hi + offset);
      HandleCollision(expected[0], expected[1], dt);
      std::vector<Vehicle> got = pair_at(hi + offset);
      order.index.clear();
      SortByX(got, order);
      HandleCollisions(got, order, dt, scratch);
      for (std::size_t i = 0; i < 2; ++i) RequireSameOutcome(got[i], expected[i]);
      (expected[0].has_impact || expected[0].crashed ? touching : apart) += 1;
    }
  }
  // Both sides of the contact were tested, many times.
  CHECK(touching > 20000);
  CHECK(apart > 40000);
}

}  // namespace
}  // namespace fullcycle::env
