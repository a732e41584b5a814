// KinematicStep against highway-env's Vehicle.step written out with glibc's calls and none of the
// simulator's shortcuts (tiny angles, the aligned step, cached cos/sin of the heading).
#include "env/dynamics.h"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>

#include "env/numpy_rng.h"
#include "env/road.h"
#include "test/env/test_vehicles.h"

namespace fullcycle::env {
namespace {

// What a step leaves: the vehicle, and the cosine and sine its heading should hold.
struct Stepped {
  Vehicle vehicle;
  double cos_h = 1.0;
  double sin_h = 0.0;
};

// Vehicle.step(dt) (clip_actions included), the heading's cosine and sine recomputed with glibc's
// calls where the heading changed.
// (Takes a reference: a Vehicle by value, 64-byte aligned, makes GCC print an ABI note.)
Stepped ReferenceStep(const Vehicle& before, double dt, const Road& road) {
  Stepped stepped{before, before.heading.cos(), before.heading.sin()};
  Vehicle& v = stepped.vehicle;
  if (v.kind == VehicleKind::kStatic) return stepped;
  if (v.crashed) {
    v.steering = 0.0;
    v.acceleration = -1.0 * v.speed;
  }
  if (v.speed > kMaxVehicleSpeed) {
    const double bound = 1.0 * (kMaxVehicleSpeed - v.speed);  // Python's min: the first wins ties
    v.acceleration = bound < v.acceleration ? bound : v.acceleration;
  } else if (v.speed < kMinVehicleSpeed) {
    const double bound = 1.0 * (kMinVehicleSpeed - v.speed);
    v.acceleration = bound > v.acceleration ? bound : v.acceleration;
  }
  const double beta = std::atan(0.5 * std::tan(v.steering));
  v.x += (v.speed * std::cos(v.heading.angle() + beta)) * dt;
  v.y += (v.speed * std::sin(v.heading.angle() + beta)) * dt;
  if (v.has_impact) {
    v.x += v.impact_x;
    v.y += v.impact_y;
    v.crashed = true;
    v.has_impact = false;
  }
  const double heading_before = v.heading.angle();
  const double heading = heading_before + ((v.speed * std::sin(beta)) / (kVehicleLength / 2)) * dt;
  if (heading != heading_before) {
    stepped.cos_h = std::cos(heading);
    stepped.sin_h = std::sin(heading);
  }
  v.heading.Set(heading);
  v.speed += v.acceleration * dt;
  v.lane = road.ClosestLane(v.x, v.y, heading);
  return stepped;
}

// The same double, signed zeros told apart; any two NaNs count as the same (their sign and
// payload depend on the compiler's operand order, and highway-env's output cannot show them).
bool SameBits(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void RequireSameState(const Vehicle& v, const Stepped& stepped) {
  const Vehicle& expected = stepped.vehicle;
  REQUIRE(SameBits(v.x, expected.x));
  REQUIRE(SameBits(v.y, expected.y));
  REQUIRE(SameBits(v.heading.angle(), expected.heading.angle()));
  REQUIRE(SameBits(v.heading.cos(), stepped.cos_h));
  REQUIRE(SameBits(v.heading.sin(), stepped.sin_h));
  REQUIRE(SameBits(v.speed, expected.speed));
  REQUIRE(SameBits(v.steering, expected.steering));
  REQUIRE(SameBits(v.acceleration, expected.acceleration));
  REQUIRE(v.crashed == expected.crashed);
  REQUIRE(v.has_impact == expected.has_impact);
  REQUIRE(v.lane == expected.lane);
}

TEST_CASE("a kinematic step equals Vehicle.step with glibc's calls, signed zeros included",
          "[env][dynamics]") {
  NumpyRng rng(37);
  int aligned = 0;
  for (int k = 0; k < 200000; ++k) {
    Road road;
    road.lanes_count = 1 + static_cast<int>(rng.Integers(5));
    auto pick = [&](const auto& values) { return values[rng.Integers(std::size(values))]; };
    // Signed zeros and angles around the tiny-angle thresholds as often as ordinary ones.
    const double angles[] = {0.0,          -0.0,
                             1e-12,        -3e-9,
                             0x1p-27,      -0x1p-27,
                             0x1.fp-28,
                             -0x1.fffp-11,  // the small-angle series up to 2^-10
                             3e-5,         std::exp2(rng.Uniform(-27.0, -10.0)),
                             1e-4,         -0.02,
                             0.3,          rng.Uniform(-0.6, 0.6)};
    // Offsets on the lane centre and at the 1 m of the near-centre shortcut.
    const double offsets[] = {0.0, -0.0, 1e-13, -0.7, 1.0, -1.0, rng.Uniform(-3.0, 3.0)};
    // Non-finite speeds take the general step.
    const double speeds[] = {0.0,
                             -0.0,
                             45.0,
                             -45.0,
                             1000.0,  // far enough in one step to enter the lanes' span
                             std::numeric_limits<double>::infinity(),
                             std::nan(""),
                             rng.Uniform(0.0, 35.0),
                             rng.Uniform(-5.0, 35.0)};
    // x's near both ends of the lanes, where a step leaves or enters their span.
    // (Far before the start, the lanes' distances round to ties that a step into the span
    // resolves.)
    const double ends[] = {-100.0,     -0.5, -0.0, 0.0, kLaneLength - 2.0, kLaneLength - 0.5,
                           kLaneLength};
    const int lane = static_cast<int>(rng.Integers(road.lanes_count));
    const int x_kind = static_cast<int>(rng.Integers(10));
    const double x = x_kind == 0   ? rng.Uniform(-10.0, 10010.0)
                     : x_kind == 1 ? pick(ends)
                                   : rng.Uniform(0.0, 500.0);
    // y = -0 (on lane 0's centre) shows the sign of the zero y moves by; one double off the
    // midpoint between two lanes, only one of them is the closest.
    const int y_kind = static_cast<int>(rng.Integers(8));
    const double midpoint = Road::LaneCenter(lane) + 2.0;
    const double y = lane == 0 && y_kind == 0 ? -0.0
                     : y_kind == 1 ? std::nextafter(midpoint, rng.Integers(2) ? 1e9 : -1e9)
                                   : Road::LaneCenter(lane) + pick(offsets);
    Vehicle v = testing::VehicleAt(x, y, pick(angles), pick(speeds));
    v.steering = pick(angles);
    v.acceleration = rng.Uniform(-6.0, 6.0);
    v.kind = rng.Integers(10) == 0 ? VehicleKind::kStatic : VehicleKind::kIdm;
    v.crashed = rng.Integers(8) == 0;
    if (rng.Integers(8) == 0) {
      v.has_impact = true;
      v.impact_x = rng.Uniform(-0.5, 0.5);
      v.impact_y = rng.Integers(2) == 0 ? 0.0 : rng.Uniform(-0.5, 0.5);
    }
    const bool lane_is_current = rng.Integers(2) == 0;
    v.lane = lane_is_current ? road.ClosestLane(v.x, v.y, v.heading.angle())
                             : static_cast<int>(rng.Integers(road.lanes_count));
    const double dts[] = {0.1, 1.0 / 15, 1.0, 1.0 / 30};
    const double dt = pick(dts);
    if (v.kind != VehicleKind::kStatic && v.heading.angle() == 0.0 &&
        (v.steering == 0.0 || v.crashed) && !v.has_impact && std::isfinite(v.speed)) {
      ++aligned;  // takes the aligned step
    }

    const Stepped expected = ReferenceStep(v, dt, road);
    KinematicStep(v, dt, road, lane_is_current);
    INFO("case " << k);
    RequireSameState(v, expected);
  }
  CHECK(aligned > 3000);  // the aligned step is exercised
}

TEST_CASE("an aligned step into the lanes' span from far outside it updates the lane",
          "[env][dynamics]") {
  // 100 m before the start (or beyond the end) the lanes' distances are |r| + 100, which rounds
  // the two lanes around a midpoint to a tie (the lower lane wins); inside the span the one
  // truly closer wins.
  int changed = 0;
  for (const int lanes_count : {2, 3, 5}) {
    Road road;
    road.lanes_count = lanes_count;
    for (int lane = 0; lane + 1 < lanes_count; ++lane) {
      const double midpoint = Road::LaneCenter(lane) + 2.0;
      for (const double y : {std::nextafter(midpoint, 1e9), std::nextafter(midpoint, -1e9)}) {
        for (const bool forward : {true, false}) {
          Vehicle v = testing::VehicleAt(forward ? -100.0 : kLaneLength + 100.0, y, 0.0,
                                         forward ? 1000.0 : -1000.0);
          v.lane = road.ClosestLane(v.x, v.y, v.heading.angle());
          const Stepped expected = ReferenceStep(v, 0.1, road);
          if (expected.vehicle.lane != v.lane) ++changed;
          KinematicStep(v, 0.1, road, true);
          RequireSameState(v, expected);
        }
      }
    }
  }
  CHECK(changed > 0);
}

}  // namespace
}  // namespace fullcycle::env
