// highway-env 1.12.1 KinematicObservation: the ego row plus the nearest vehicles ahead, relative
// to the ego, normalised and clipped, as float32.
#pragma once

#include <vector>

#include "env/config.h"
#include "env/vehicle.h"

namespace fullcycle::env {

inline constexpr double kPerceptionDistance = 5.0 * kMaxVehicleSpeed;  // [m] AbstractEnv
inline constexpr double kSeeBehindDistance = 2.0 * kVehicleLength;     // [m] look-behind limit

// Writes config.vehicles_count x features floats (row-major) for vehicles[0] as observer.
void ObserveKinematics(const std::vector<Vehicle>& vehicles, const ObservationConfig& config,
                       int lanes_count, float* out);

// The bounds of every observation entry: [-1, 1] when normalised and clipped, else unbounded.
void KinematicsBounds(const ObservationConfig& config, float& low, float& high);

}  // namespace fullcycle::env
