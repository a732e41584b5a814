// Traffic behaviour of highway-env 1.12.1 IDMVehicle: IDM longitudinal control and MOBIL lane
// changes, evaluated sequentially in road order.
#pragma once

#include <vector>

#include "env/neighbours.h"
#include "env/road.h"
#include "env/vehicle.h"

namespace fullcycle::env {

// IDMVehicle class constants.
inline constexpr double kIdmAccMax = 6.0;          // [m/s^2] final clip of the command
inline constexpr double kIdmComfortAccMax = 3.0;   // [m/s^2] a
inline constexpr double kIdmComfortAccMin = -5.0;  // [m/s^2] b
inline constexpr double kIdmDistanceWanted = 5.0 + kVehicleLength;  // [m] jam distance d0
inline constexpr double kIdmTimeWanted = 1.5;                       // [s] T
inline constexpr double kIdmDeltaLow = 3.5;                         // exponent range drawn at spawn
inline constexpr double kIdmDeltaHigh = 4.5;
inline constexpr double kLaneChangeMinAccGain = 0.2;         // [m/s^2]
inline constexpr double kLaneChangeMaxBrakingImposed = 2.0;  // [m/s^2]
inline constexpr double kLaneChangeDelay = 1.0;              // [s]

// IDM acceleration of `ego` following `front` (either may be null), with the calling vehicle's
// exponent `delta`.
double IdmAcceleration(const Vehicle* ego, const Vehicle* front, double delta, double speed_limit);

// IdmAcceleration(&ego, &front, delta, speed_limit) < threshold, without the pow call where
// bounds on its result decide the comparison.
bool IdmAccelerationBelow(const Vehicle& ego, const Vehicle& front, double delta,
                          double speed_limit, double threshold);

// Reusable buffers of ActTraffic (no allocation per frame once warm).
struct TrafficScratch {
  std::vector<double> speed_ratio;  // per vehicle: v / v0 of its free-road term (1: not acting)
  std::vector<double> delta;        // per vehicle: its IDM exponent
  std::vector<double> ratio_power;  // (v / v0)^delta, for all vehicles at once
  std::vector<int> own_front;       // per vehicle: its front vehicle on its own lane (or none)
  std::vector<double> gap_ratio;    // per vehicle: IDM's d* / d behind that front (1.5: none)
  std::vector<double> gap_ratio_square;  // glibc's pow(gap_ratio, 2), for all vehicles at once
};

// IDMVehicle.act (lane-change decision, steering and acceleration) for every IDM vehicle, in road
// order, and the lane-change timer's advance by the frame's `dt` of IDMVehicle.step.
void ActTraffic(std::vector<Vehicle>& vehicles, const Road& road, const LaneIndex& lanes, double dt,
                TrafficScratch& scratch);

}  // namespace fullcycle::env
