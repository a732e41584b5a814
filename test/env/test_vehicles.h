// Hand-built vehicles for the env tests.
#pragma once

#include <cmath>

#include "env/vehicle.h"

namespace fullcycle::env::testing {

// A vehicle at (x, y) with `heading` (its cos and sin in step) and `speed`; other fields default.
inline Vehicle VehicleAt(double x, double y, double heading, double speed) {
  Vehicle v;
  v.x = x;
  v.y = y;
  v.heading = heading;
  v.cos_h = std::cos(heading);
  v.sin_h = std::sin(heading);
  v.speed = speed;
  return v;
}

}  // namespace fullcycle::env::testing
