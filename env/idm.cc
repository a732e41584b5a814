// IDM (Treiber et al.) car following and MOBIL (Kesting et al.) lane changes as highway-env
// 1.12.1 IDMVehicle implements them, politeness 0.
#include "env/idm.h"

#include <cmath>
#include <utility>

#include "env/certified_pow.h"
#include "env/dynamics.h"
#include "env/math_util.h"

namespace fullcycle::env {
namespace {

static_assert(Road::kStraight, "IDM and MOBIL gaps: the distance along a lane is the x difference");

// 2 sqrt(a * -b) of the desired gap: 2 * np.sqrt(15.0).
const double kTwoSqrtAb = 2 * std::sqrt(-kIdmComfortAccMax * kIdmComfortAccMin);

const Vehicle* At(const std::vector<Vehicle>& vehicles, int index) {
  return index == kNoVehicle ? nullptr : &vehicles[static_cast<std::size_t>(index)];
}

// IDM desired gap d* of `ego` behind `front` (projected relative speed; may be negative).
[[gnu::always_inline]] inline double DesiredGap(const Vehicle& ego, const Vehicle& front) {
  const double dv =
      (ego.vx() - front.vx()) * ego.heading.cos() + (ego.vy() - front.vy()) * ego.heading.sin();
  return kIdmDistanceWanted + ego.speed * kIdmTimeWanted + ego.speed * dv / kTwoSqrtAb;
}

// v / v0 of the free-road term: the speed over the target speed clipped to the speed limit.
double SpeedRatio(const Vehicle& ego, double speed_limit) {
  const double target_speed = Clip(ego.target_speed, 0.0, speed_limit);
  return PyMax(ego.speed, 0.0) / std::fabs(NotZero(target_speed));
}

// The free-road term a (1 - (v / v0)^delta) of IdmAcceleration, given (v / v0)^delta.
double FreeTerm(double ratio_power) { return kIdmComfortAccMax * (1 - ratio_power); }

double IdmFreeAcceleration(const Vehicle& ego, double delta, double speed_limit) {
  return FreeTerm(Pow(SpeedRatio(ego, speed_limit), delta));
}

// IDM's ratio d* / d of the desired gap to the gap for a front vehicle.
[[gnu::always_inline]] inline double GapRatio(const Vehicle& ego, const Vehicle& front) {
  const double d = front.x - ego.x;
  return DesiredGap(ego, front) / NotZero(d);
}

// The interaction term a (d* / d)^2 that IDM subtracts for a front vehicle.
[[gnu::always_inline]] inline double InteractionTerm(const Vehicle& ego, const Vehicle& front) {
  return kIdmComfortAccMax * Pow2(GapRatio(ego, front));
}

// IdmAcceleration(&ego, front, ...) given its free-road term (one pow for all fronts). Inlined:
// it is in every vehicle's decision.
[[gnu::always_inline]] inline double IdmAccelerationFrom(double free_acceleration,
                                                         const Vehicle& ego, const Vehicle* front) {
  double acceleration = free_acceleration;
  if (front != nullptr) acceleration -= InteractionTerm(ego, *front);
  return acceleration;
}

// Bounds lo <= pow(x, delta) <= hi on glibc's result, from the integer powers around delta and
// a 1e-12 margin; false (no bounds) outside the ranges where they hold (docs/simulator.md, "Why the
// shortcuts are exact": MOBIL's power bounds).
bool PowBounds(double x, double delta, double& lo, double& hi) {
  if (!(x >= 0x1p-16 && x <= 0x1p16 && delta >= 1.0 && delta < 16.0)) return false;
  const int exponent = static_cast<int>(delta);  // floor, delta > 0
  double power = 1.0;
  double square = x;  // x^(2^bit)
  for (int bit = 0; bit < 4; ++bit) {
    power *= (exponent >> bit) & 1 ? square : 1.0;
    square *= square;
  }
  double low_power = power;
  double high_power = power * (static_cast<double>(exponent) < delta ? x : 1.0);
  if (x < 1.0) std::swap(low_power, high_power);  // x^n falls with n
  constexpr double kMargin = 1e-12;
  lo = low_power * (1 - kMargin);
  hi = high_power * (1 + kMargin);
  return true;
}

// MOBIL: is a change of vehicles[self] to `lane` safe and advantageous enough? `self_a` is its
// IDM acceleration behind its current front vehicle.
bool Mobil(const std::vector<Vehicle>& vehicles, int self, int lane, double free_acceleration,
           double self_a, const Road& road, const LaneIndex& lanes) {
  const Vehicle& me = vehicles[static_cast<std::size_t>(self)];
  const Neighbours target = lanes.Find(vehicles, self, lane);
  // highway-env tests the safety first, then the gain; both are pure and the change needs both,
  // so the gain (the cheaper test, and the one that fails most often) goes first here.
  const double self_pred_a = IdmAccelerationFrom(free_acceleration, me, At(vehicles, target.front));
  if (self_pred_a - self_a < kLaneChangeMinAccGain) return false;
  // Safety: the new follower must not brake harder than allowed. (The politeness terms are
  // multiplied by POLITENESS = 0 and do not change the decision.)
  const Vehicle* new_following = At(vehicles, target.rear);
  return new_following == nullptr ||
         !IdmAccelerationBelow(*new_following, me, me.delta, road.speed_limit,
                               -kLaneChangeMaxBrakingImposed);
}

// IDMVehicle.change_lane_policy: abort a change that cuts in before a vehicle targeting the
// same lane, or every LANE_CHANGE_DELAY decide a new one with MOBIL (left first, then right).
void ChangeLanePolicy(std::vector<Vehicle>& vehicles, int self, double free_acceleration,
                      double self_a, const Road& road, const LaneIndex& lanes) {
  Vehicle& me = vehicles[static_cast<std::size_t>(self)];
  if (me.lane != me.target_lane) {
    for (int i = 0; i < static_cast<int>(vehicles.size()); ++i) {
      const Vehicle& other = vehicles[static_cast<std::size_t>(i)];
      if (i == self || other.lane == me.target_lane || !other.IsControlled() ||
          other.target_lane != me.target_lane) {
        continue;
      }
      const double d = other.x - me.x;
      const double d_star = DesiredGap(me, other);
      if (0 < d && d < d_star) {
        me.target_lane = me.lane;
        break;
      }
    }
    return;
  }
  if (!(kLaneChangeDelay < me.timer)) return;
  me.timer = 0.0;
  const int side_lanes[2] = {me.lane - 1, me.lane + 1};
  for (int lane : side_lanes) {
    if (lane < 0 || lane >= road.lanes_count) continue;
    if (!Road::IsReachableFrom(me.x, me.y, lane)) continue;
    if (std::fabs(me.speed) < 1) continue;
    if (Mobil(vehicles, self, lane, free_acceleration, self_a, road, lanes)) {
      me.target_lane = lane;
    }
  }
}

}  // namespace

bool IdmAccelerationBelow(const Vehicle& ego, const Vehicle& front, double delta,
                          double speed_limit, double threshold) {
  const double x = SpeedRatio(ego, speed_limit);
  const double interaction = InteractionTerm(ego, front);
  double pow_lo = 0.0;
  double pow_hi = 0.0;
  if (x != 1.0 && PowBounds(x, delta, pow_lo, pow_hi)) {
    // FreeTerm(p) - interaction is monotonic in p, rounding included: p's bounds bound it.
    if (FreeTerm(pow_lo) - interaction < threshold) return true;
    if (!(FreeTerm(pow_hi) - interaction < threshold)) return false;
  }
  return FreeTerm(Pow(x, delta)) - interaction < threshold;
}

double IdmAcceleration(const Vehicle* ego, const Vehicle* front, double delta, double speed_limit) {
  if (ego == nullptr) return 0.0;
  return IdmAccelerationFrom(IdmFreeAcceleration(*ego, delta, speed_limit), *ego, front);
}

namespace {

// IDMVehicle.act for vehicles[self]: lane-change decision, steering and acceleration, given
// (v / v0)^delta of its free-road term and the interaction term behind its own lane's front
// vehicle (0 without one: free - 0 is free, -0 and NaN included).
[[gnu::always_inline]] inline void IdmAct(std::vector<Vehicle>& vehicles, int self,
                                          double ratio_power, double own_interaction,
                                          const Road& road, const LaneIndex& lanes) {
  Vehicle& me = vehicles[static_cast<std::size_t>(self)];
  if (me.crashed) return;
  // Every acceleration of this vehicle in this decision shares one free-road term, and the one
  // behind its own front vehicle is needed twice (the lane change policy changes neither).
  const double free_acceleration = FreeTerm(ratio_power);
  const double own_acceleration = free_acceleration - own_interaction;
  ChangeLanePolicy(vehicles, self, free_acceleration, own_acceleration, road, lanes);
  // act's clip of the steering to +-pi/3 repeats steering_control's own: Clip is idempotent.
  me.steering = SteeringControl(me, me.target_lane);
  double acceleration = own_acceleration;
  if (me.lane != me.target_lane) {
    const Neighbours target = lanes.Find(vehicles, self, me.target_lane);
    acceleration =
        PyMin(acceleration, IdmAccelerationFrom(free_acceleration, me, At(vehicles, target.front)));
  }
  me.acceleration = Clip(acceleration, -kIdmAccMax, kIdmAccMax);
}

}  // namespace

void ActTraffic(std::vector<Vehicle>& vehicles, const Road& road, const LaneIndex& lanes, double dt,
                TrafficScratch& scratch) {
  // Two batches first (acting changes no position, speed, heading, lane, target speed or
  // exponent): the free-road terms' powers, and the squares of the IDM ratios d* / d behind each
  // vehicle's own-lane front vehicle (Pow2's test on vectors, without its late branch).
  const std::size_t count = vehicles.size();
  const auto size = static_cast<std::size_t>(CertifiedPowSize(static_cast<int>(count)));
  constexpr double kUnusedRatio = 1.5;  // no front, or not acting: decided (2.25), not read
  scratch.speed_ratio.resize(size, 1.0);
  scratch.delta.resize(size, 1.0);
  scratch.ratio_power.resize(size);
  scratch.own_front.resize(size);
  scratch.gap_ratio.resize(size, kUnusedRatio);
  scratch.gap_ratio_square.resize(size);
  for (std::size_t i = 0; i < count; ++i) {
    const Vehicle& v = vehicles[i];
    const bool acts = v.kind == VehicleKind::kIdm && !v.crashed;
    scratch.speed_ratio[i] = acts ? SpeedRatio(v, road.speed_limit) : 1.0;
    scratch.delta[i] = v.delta;
    const int front = acts ? lanes.FindOnOwnLane(vehicles, static_cast<int>(i)).front : kNoVehicle;
    scratch.own_front[i] = front;
    scratch.gap_ratio[i] =
        front == kNoVehicle ? kUnusedRatio : GapRatio(v, vehicles[static_cast<std::size_t>(front)]);
  }
  const int n = static_cast<int>(count);
  CertifiedPow(scratch.speed_ratio.data(), scratch.delta.data(), scratch.ratio_power.data(), n);
  CertifiedSquares(scratch.gap_ratio.data(), scratch.gap_ratio_square.data(), n);
  // glibc's pow for what the batches leave undecided, here rather than in the decisions, where
  // its test would wait for them.
  for (std::size_t i = 0; i < count; ++i) {
    double& square = scratch.gap_ratio_square[i];
    square = SquareFromCertified(square, scratch.gap_ratio[i]);
    double& power = scratch.ratio_power[i];
    power = PowFromCertified(power, scratch.speed_ratio[i], scratch.delta[i]);
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (vehicles[k].kind == VehicleKind::kIdm) {
      const double power = scratch.ratio_power[k];
      // InteractionTerm's value; none (the acceleration is the free-road term) without a front.
      const double own_interaction = scratch.own_front[k] == kNoVehicle
                                         ? 0.0
                                         : kIdmComfortAccMax * scratch.gap_ratio_square[k];
      IdmAct(vehicles, i, power, own_interaction, road, lanes);
      // IDMVehicle.step's timer += dt (crashed or not), here: no decision reads another's timer.
      vehicles[k].timer += dt;
    }
  }
}

}  // namespace fullcycle::env
