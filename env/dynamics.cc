// Kinematic bicycle model, lane-following steering and the ego's meta-actions
// (highway-env 1.12.1 Vehicle, ControlledVehicle, MDPVehicle).
#include "env/dynamics.h"

#include <cmath>

#include "env/math_util.h"
#include "env/types.h"

namespace fullcycle::env {
namespace {

static_assert(Road::kStraight, "the lane updates and the aligned step: parallel lanes along +x");

constexpr double kHalfLength = kVehicleLength / 2;  // [m] LENGTH / 2 of the bicycle model

// Whether x lies where ClosestLane's longitudinal terms max(x - L, 0) and max(-x, 0) are both +0.
bool WithinLaneSpan(double x) { return 0.0 <= x && x <= kLaneLength; }

// Within 1 m of `lane`'s centre (|r| < 1).
bool NearCentre(double y, int lane) {
  const double lateral = Road::Lateral(y, lane);
  return lateral > -1.0 && lateral < 1.0;
}

// The closest lane after a step, where it may have changed: kept, without a search, within 1 m of
// its centre and the lanes' span (docs/simulator.md, "Why the shortcuts are exact": Lanes). Returns
// whether it was kept so.
bool UpdateLane(Vehicle& vehicle, const Road& road) {
  const bool near_centre = NearCentre(vehicle.y, vehicle.lane) &&
                           std::isfinite(vehicle.heading.angle()) && WithinLaneSpan(vehicle.x);
  if (!near_centre) vehicle.lane = road.ClosestLane(vehicle.x, vehicle.y, vehicle.heading.angle());
  return near_centre;
}

// KinematicStep's general step for a vehicle with heading and steering signed zeros, no impact
// pending and a finite speed, its libm values written out (docs/simulator.md, "Why the shortcuts
// are exact": The aligned step).
bool AlignedStep(Vehicle& vehicle, double dt, const Road& road, bool lane_is_current) {
  const double x_before = vehicle.x;
  const double beta = 0.5 * vehicle.steering;
  const double course = vehicle.heading.angle() + beta;
  vehicle.x += (vehicle.speed * 1.0) * dt;
  vehicle.y += (vehicle.speed * course) * dt;
  // (speed * beta) / (L/2) is a signed zero, as is (speed * beta) * (1 / (L/2)).
  vehicle.heading.AddSignedZero(((vehicle.speed * beta) * (1 / kHalfLength)) * dt);
  vehicle.speed += vehicle.acceleration * dt;
  const bool same_lane_rows =
      lane_is_current && WithinLaneSpan(x_before) && WithinLaneSpan(vehicle.x);
  if (!same_lane_rows) UpdateLane(vehicle, road);
  return same_lane_rows;
}

}  // namespace

int SpeedToIndex(double speed, const std::vector<double>& target_speeds) {
  const int n = static_cast<int>(target_speeds.size());
  if (n < 2) return 0;
  const double x = (speed - target_speeds.front()) / (target_speeds.back() - target_speeds.front());
  const double index = Clip(std::nearbyint(x * (n - 1)), 0.0, n - 1.0);
  return static_cast<int>(index);
}

double SteeringControlOffCentre(const Vehicle& vehicle, int target_lane) {
  const double lateral = Road::Lateral(vehicle.y, target_lane);
  const double lateral_speed_command = -kKpLateral * lateral;
  const double heading_command =
      Asin(Clip(lateral_speed_command / NotZero(vehicle.speed), -1.0, 1.0));
  // The lane heading ahead is 0 on a straight road.
  const double heading_ref = 0.0 + Clip(heading_command, -kPi / 4, kPi / 4);
  const double heading_rate_command = kKpHeading * WrapToPi(heading_ref - vehicle.heading.angle());
  const double slip_angle_command =
      Asin(Clip(kHalfLength / NotZero(vehicle.speed) * heading_rate_command, -1.0, 1.0));
  const double steering = Atan(2 * Tan(slip_angle_command));
  return Clip(steering, -kMaxSteeringAngle, kMaxSteeringAngle);
}

void ApplyMetaAction(Vehicle& ego, int action, const Road& road, const EgoParams& params) {
  if (action == kFaster || action == kSlower) {
    const int step = action == kFaster ? 1 : -1;
    const int last = static_cast<int>(params.target_speeds.size()) - 1;
    int index = SpeedToIndex(ego.speed, params.target_speeds) + step;
    index = index < 0 ? 0 : (index > last ? last : index);
    ego.speed_index = index;
    ego.target_speed = params.target_speeds[static_cast<std::size_t>(index)];
    return;
  }
  if (action == kLaneLeft || action == kLaneRight) {
    // The new target is computed from the current target lane, clipped to the road.
    int lane = ego.target_lane + (action == kLaneRight ? 1 : -1);
    lane = lane < 0 ? 0 : (lane > road.lanes_count - 1 ? road.lanes_count - 1 : lane);
    if (Road::IsReachableFrom(ego.x, ego.y, lane)) ego.target_lane = lane;
  }
}

void EgoControl(Vehicle& ego, const EgoParams& params) {
  // act's clip of the steering to +-pi/3 repeats steering_control's own: Clip is idempotent.
  ego.steering = SteeringControl(ego, ego.target_lane);
  double acceleration = params.kp_a * (ego.target_speed - ego.speed);
  if (params.braking_factor != 1.0 && acceleration < 0) acceleration *= params.braking_factor;
  ego.acceleration = acceleration;
}

bool KinematicStep(Vehicle& vehicle, double dt, const Road& road, bool lane_is_current) {
  if (vehicle.kind == VehicleKind::kStatic) return true;  // obstacles never move
  // clip_actions
  if (vehicle.crashed) {
    vehicle.steering = 0.0;
    vehicle.acceleration = -1.0 * vehicle.speed;
  }
  if (vehicle.speed > kMaxVehicleSpeed) {
    vehicle.acceleration = PyMin(vehicle.acceleration, 1.0 * (kMaxVehicleSpeed - vehicle.speed));
  } else if (vehicle.speed < kMinVehicleSpeed) {
    vehicle.acceleration = PyMax(vehicle.acceleration, 1.0 * (kMinVehicleSpeed - vehicle.speed));
  }

  if (vehicle.steering == 0.0 && vehicle.heading.angle() == 0.0 && !vehicle.has_impact &&
      std::isfinite(vehicle.speed)) {
    return AlignedStep(vehicle, dt, road, lane_is_current);
  }
  const double x_before = vehicle.x;
  const double y_before = vehicle.y;
  const double beta = Atan(0.5 * Tan(vehicle.steering));
  const double course = vehicle.heading.angle() + beta;
  double sin_course = 0.0;
  double cos_course = 0.0;
  SinCos(course, sin_course, cos_course);
  vehicle.x += (vehicle.speed * cos_course) * dt;
  vehicle.y += (vehicle.speed * sin_course) * dt;
  if (vehicle.has_impact) {
    vehicle.x += vehicle.impact_x;
    vehicle.y += vehicle.impact_y;
    vehicle.crashed = true;
    vehicle.has_impact = false;
  }
  const double heading_before = vehicle.heading.angle();
  vehicle.heading.Set(heading_before + ((vehicle.speed * Sin(beta)) / kHalfLength) * dt);
  vehicle.speed += vehicle.acceleration * dt;
  // Unchanged distances, unchanged argmin (Lanes).
  const bool same_distances = vehicle.y == y_before && vehicle.heading.angle() == heading_before &&
                              WithinLaneSpan(x_before) && WithinLaneSpan(vehicle.x);
  if (lane_is_current && same_distances) return true;
  // Near the same lane's centre before and after, within the span: in its own lane's row only.
  const bool near_before = NearCentre(y_before, vehicle.lane) && WithinLaneSpan(x_before);
  return UpdateLane(vehicle, road) && near_before;
}

}  // namespace fullcycle::env
