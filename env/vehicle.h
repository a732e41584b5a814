// Vehicle state of the native highway model (highway-env 1.12.1 Vehicle / ControlledVehicle /
// MDPVehicle / IDMVehicle), as plain data.
#pragma once

#include <cstdint>

#include "env/dcheck.h"
#include "env/math_util.h"

namespace fullcycle::env {

// What drives a vehicle.
enum class VehicleKind : std::uint8_t {
  kEgo,     // MDPVehicle: meta-actions + lane/speed controllers
  kIdm,     // IDMVehicle traffic: IDM longitudinal, MOBIL lane changes
  kStatic,  // a stationary road vehicle (obstacle): never acts, never moves
};

// Vehicle dimensions and speed bounds (highway-env Vehicle class constants).
inline constexpr double kVehicleLength = 5.0;                  // [m]
inline constexpr double kVehicleWidth = 2.0;                   // [m]
inline constexpr double kVehicleDiagonal = 5.385164807134504;  // [m] sqrt(5^2 + 2^2)
inline constexpr double kMaxVehicleSpeed = 40.0;               // [m/s] MAX_SPEED
inline constexpr double kMinVehicleSpeed = -40.0;              // [m/s] MIN_SPEED

// A heading [rad] (from +x towards +y, never wrapped) with its cosine and sine, which IDM, the
// collision test and the observation read every frame: only Set computes them, so they stay in
// step (and a heading that does not change costs no libm call).
class Heading {
 public:
  double angle() const { return angle_; }
  double cos() const { return cos_; }
  double sin() const { return sin_; }

  // Sets the angle; the cosine and sine are recomputed unless it compares equal to the old one
  // (a zero of the other sign included: they are then an equal angle's).
  void Set(double angle) {
    const double before = angle_;
    angle_ = angle;
    if (angle_ != before) SinCos(angle_, sin_, cos_);
    FULLCYCLE_DCHECK(CacheMatches());
  }

  // Adds a signed zero (the aligned step's turn): the angle keeps its value, only a zero angle's
  // sign may change, and the cosine and sine stay.
  void AddSignedZero(double zero) {
    FULLCYCLE_DCHECK(zero == 0.0);
    angle_ += zero;
  }

  // Whether the cosine and sine equal SinCos's for the angle (the debug builds' check).
  bool CacheMatches() const {
    double sin_now = 0.0;
    double cos_now = 0.0;
    SinCos(angle_, sin_now, cos_now);
    return EqualOrBothNan(cos_, cos_now) && EqualOrBothNan(sin_, sin_now);
  }

 private:
  friend struct testing::DcheckAccess;

  double angle_ = 0.0;
  double cos_ = 1.0;
  double sin_ = 0.0;
};

// One vehicle. Fields the kind does not use keep their defaults. The doubles first, then the
// ints and the flags: 128 bytes, aligned to two cache lines.
struct alignas(64) Vehicle {
  double x = 0.0;             // [m] longitudinal world position
  double y = 0.0;             // [m] lateral world position (grows towards higher lane ids)
  Heading heading;            // [rad] with its cosine and sine
  double speed = 0.0;         // [m/s]
  double steering = 0.0;      // [rad] stored action
  double acceleration = 0.0;  // [m/s^2] stored action
  double target_speed = 0.0;  // [m/s]
  double delta = 4.0;         // IDM acceleration exponent
  double timer = 0.0;         // [s] IDM lane-change timer
  double impact_x = 0.0;      // [m] pending impact displacement (has_impact)
  double impact_y = 0.0;      // [m]
  int lane = 0;               // closest lane id
  int target_lane = 0;        // lane the controllers steer to
  int speed_index = 0;        // ego: index into the target speeds
  VehicleKind kind = VehicleKind::kIdm;
  bool crashed = false;
  bool has_impact = false;       // an impact displacement is pending for the next step
  bool check_collisions = true;  // false for traffic in highway-fast-v0
  bool collidable = true;

  double vx() const { return speed * heading.cos(); }  // highway-env `velocity` = speed * direction
  double vy() const { return speed * heading.sin(); }
  // Whether the vehicle runs the ControlledVehicle controllers (ego and IDM traffic).
  bool IsControlled() const { return kind != VehicleKind::kStatic; }
};
static_assert(sizeof(Vehicle) == 128);

}  // namespace fullcycle::env
