// The straight multi-lane road of highway-env's `straight_road_network`: lane geometry helpers.
#pragma once

namespace fullcycle::env {

inline constexpr double kLaneWidth = 4.0;          // [m] AbstractLane.DEFAULT_WIDTH
inline constexpr double kLaneLength = 10000.0;     // [m]
inline constexpr double kLaneVehicleLength = 5.0;  // [m] AbstractLane.VEHICLE_LENGTH

// Two lane ids, equal when only one candidate exists.
struct LanePair {
  int first;
  int second;
};

// The straight-road assumption: one static segment of parallel lanes along +x, each 4 m wide
// with heading 0, lane i from (0, 4 i) to (10000, 4 i), so that a world point (x, y) has
// s = x and r = y - 4 i exactly in lane i's frame. The fast paths rely on it (aligned steps,
// bracketing lanes, x-sorted lane rows, road-aligned collision pairs) and static_assert
// Road::kStraight where they do; docs/simulator.md, "The straight-road assumption", lists what
// a road of another shape must revisit.
struct StraightRoad {
  static constexpr bool kStraight = true;  // what the fast paths' static_asserts test

  int lanes_count = 4;
  double speed_limit = 30.0;  // [m/s]

  static double LaneCenter(int lane) { return static_cast<double>(lane) * kLaneWidth; }
  static double Lateral(double y, int lane) { return y - LaneCenter(lane); }

  // The lanes whose centres bracket y: floor(y / w) and floor(y / w) + 1, each clipped to
  // [0, lanes_count - 1] (both 0 for a NaN y). y / w is exact (w is a power of two), and for
  // 0 <= q < lanes_count - 1 truncation is floor, so no libm floor is needed.
  static LanePair BracketingLanes(double y, int lanes_count) {
    const double q = y / kLaneWidth;
    if (!(q >= 0.0)) return {0, 0};
    if (q >= lanes_count - 1) return {lanes_count - 1, lanes_count - 1};
    const int below = static_cast<int>(q);
    return {below, below + 1};
  }

  // The longitudinal half of lane.on_lane: -5 <= s < L + 5.
  static bool OnLaneLongitudinally(double x) {
    return -kLaneVehicleLength <= x && x < kLaneLength + kLaneVehicleLength;
  }

  // lane.on_lane(p, margin): |r| <= w/2 + margin and -5 <= s < L + 5.
  static bool OnLane(double x, double y, int lane, double margin) {
    const double r = Lateral(y, lane);
    return (r < 0 ? -r : r) <= kLaneWidth / 2 + margin && OnLaneLongitudinally(x);
  }

  // lane.is_reachable_from(p): |r| <= 2 w and 0 <= s < L + 5.
  static bool IsReachableFrom(double x, double y, int lane) {
    const double r = Lateral(y, lane);
    return (r < 0 ? -r : r) <= 2 * kLaneWidth && 0 <= x && x < kLaneLength + kLaneVehicleLength;
  }

  // network.get_closest_lane_index: argmin over lanes of lane.distance_with_heading.
  int ClosestLane(double x, double y, double heading) const;
};

// The model's road. The fast paths static_assert Road::kStraight (see StraightRoad).
using Road = StraightRoad;

}  // namespace fullcycle::env
