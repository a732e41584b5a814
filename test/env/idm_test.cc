// IDM acceleration comparisons decided from bounds on pow against the computed acceleration.
#include "env/idm.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "env/numpy_rng.h"
#include "test/env/test_vehicles.h"

namespace fullcycle::env {
namespace {

// A road-aligned-or-turned vehicle at x with a speed and a target speed.
Vehicle Traffic(double x, double speed, double target_speed, double heading) {
  Vehicle v = testing::VehicleAt(x, 0.0, heading, speed);
  v.target_speed = target_speed;
  return v;
}

TEST_CASE("IdmAccelerationBelow is the comparison of IdmAcceleration", "[env][idm]") {
  NumpyRng rng(21);
  constexpr double kSpeedLimit = 30.0;
  int near_threshold = 0;
  int mismatches = 0;
  for (int i = 0; i < 300000; ++i) {
    const double target = rng.Uniform(0.0, 35.0);
    // Speeds around the target (ratios near 1 and far from it), some at it exactly, some zero.
    const int kind = static_cast<int>(rng.Integers(8));
    double speed = kind == 0 ? target : (kind == 1 ? 0.0 : rng.Uniform(-2.0, 45.0));
    if (kind == 2) speed = target * (1 + rng.Uniform(-1e-6, 1e-6));
    const double delta = kind == 3 ? 4.0 : rng.Uniform(kIdmDeltaLow, kIdmDeltaHigh);
    const Vehicle ego = Traffic(0.0, speed, target, rng.Uniform(-0.2, 0.2));
    const Vehicle front =
        Traffic(rng.Uniform(-1.0, 120.0), rng.Uniform(0.0, 40.0), 25.0, rng.Uniform(-0.2, 0.2));
    const double acceleration = IdmAcceleration(&ego, &front, delta, kSpeedLimit);
    // Thresholds far away, close by, and exactly at the value.
    const int where = static_cast<int>(rng.Integers(3));
    const double threshold = where == 0   ? rng.Uniform(-20.0, 5.0)
                             : where == 1 ? acceleration + rng.Uniform(-1e-9, 1e-9)
                                          : acceleration;
    if (std::fabs(threshold - acceleration) < 1e-6) ++near_threshold;
    const bool below = IdmAccelerationBelow(ego, front, delta, kSpeedLimit, threshold);
    if (below != (acceleration < threshold)) ++mismatches;
  }
  CHECK(mismatches == 0);
  CHECK(near_threshold > 150000);
}

TEST_CASE("IdmAccelerationBelow outside the bounded ranges and with NaN", "[env][idm]") {
  const Vehicle front = Traffic(20.0, 20.0, 25.0, 0.0);
  for (const double delta : {0.5, 4.0, 20.0, std::nan("")}) {
    for (const double speed : {0.0, 1e-9, 10.0, 25.0, 1e9, std::nan("")}) {
      const Vehicle ego = Traffic(0.0, speed, 25.0, 0.0);
      const double acceleration = IdmAcceleration(&ego, &front, delta, 30.0);
      for (const double threshold : {-100.0, -2.0, 0.0, acceleration}) {
        CHECK(IdmAccelerationBelow(ego, front, delta, 30.0, threshold) ==
              (acceleration < threshold));
      }
    }
  }
}

}  // namespace
}  // namespace fullcycle::env
