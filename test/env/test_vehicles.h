// Hand-built vehicles for the env tests.
#pragma once

#include "env/vehicle.h"

namespace fullcycle::env::testing {

// A vehicle at (x, y) with `heading` and `speed`; other fields default.
inline Vehicle VehicleAt(double x, double y, double heading, double speed) {
  Vehicle v;
  v.x = x;
  v.y = y;
  v.heading.Set(heading);
  v.speed = speed;
  return v;
}

}  // namespace fullcycle::env::testing
