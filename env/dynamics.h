// Vehicle motion of highway-env 1.12.1: the kinematic bicycle step (Vehicle.step), the lane
// following steering law (ControlledVehicle.steering_control) and the ego's meta-actions and
// speed controller (MDPVehicle).
#pragma once

#include <vector>

#include "env/road.h"
#include "env/vehicle.h"

namespace fullcycle::env {

// ControlledVehicle controller gains.
inline constexpr double kTauHeading = 0.2;                            // [s]
inline constexpr double kTauLateral = 0.6;                            // [s]
inline constexpr double kKpHeading = 1.0 / kTauHeading;               // [1/s]
inline constexpr double kKpLateral = 1.0 / kTauLateral;               // [1/s]
inline constexpr double kMaxSteeringAngle = 3.141592653589793 / 3.0;  // [rad] np.pi / 3

// The ego's (MDPVehicle) speed set and speed controller.
struct EgoParams {
  std::vector<double> target_speeds = {20.0, 25.0, 30.0};  // [m/s]
  double kp_a = 1.0 / 0.6;                                 // [1/s] 1 / TAU_ACC
  double braking_factor = 1.0;                             // multiplies a negative speed command
};

// MDPVehicle.speed_to_index: nearest target speed index (half to even), clipped.
int SpeedToIndex(double speed, const std::vector<double>& target_speeds);

// SteeringControl for a vehicle off `target_lane`'s centre or not aligned with it.
double SteeringControlOffCentre(const Vehicle& vehicle, int target_lane);

// ControlledVehicle.steering_control towards `target_lane`, clipped to +-pi/3. On the lane
// centre and aligned with it (most vehicles, inlined), every term is (signed) zero.
static_assert(Road::kStraight, "SteeringControl: lanes along +x with heading 0");
inline double SteeringControl(const Vehicle& vehicle, int target_lane) {
  if (Road::Lateral(vehicle.y, target_lane) == 0.0 && vehicle.heading.angle() == 0.0) return 0.0;
  return SteeringControlOffCentre(vehicle, target_lane);
}

// Applies a meta-action to the ego's targets (MDPVehicle.act's high-level part).
void ApplyMetaAction(Vehicle& ego, int action, const Road& road, const EgoParams& params);

// The ego's low-level controllers (ControlledVehicle.act with no command): stores the action.
void EgoControl(Vehicle& ego, const EgoParams& params);

// Vehicle.step(dt): action clipping, bicycle kinematics, pending impact, lane update.
// `lane_is_current`: vehicle.lane is the closest lane of the position before the step (then the
// lane search is skipped where its result cannot change). Returns true only where the lanes whose
// rows LaneIndex::Build puts the vehicle in, and its own lane, are certainly those of before the
// step (false where they may have changed).
bool KinematicStep(Vehicle& vehicle, double dt, const Road& road, bool lane_is_current);

}  // namespace fullcycle::env
