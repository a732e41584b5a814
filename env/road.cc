// highway-env 1.12.1 RoadNetwork.get_closest_lane_index on the straight road.
#include "env/road.h"

#include <cmath>

#include "env/math_util.h"

namespace fullcycle::env {

int StraightRoad::ClosestLane(double x, double y, double heading) const {
  // distance_with_heading = |r| + max(s - L, 0) + max(-s, 0) + |wrap(heading - 0)|, summed in
  // that order; the first minimum in lane order wins.
  const double beyond_end = PyMax(x - kLaneLength, 0.0);
  const double before_start = PyMax(0.0 - x, 0.0);
  const double angle = std::fabs(WrapToPi(heading - 0.0));
  auto distance = [&](int lane) {
    return std::fabs(Lateral(y, lane)) + beyond_end + before_start + angle;
  };
  constexpr int kMaxLanesForShortcut = 100;
  if (beyond_end + before_start + angle < 1.0 && lanes_count <= kMaxLanesForShortcut) {
    // Then only the two lanes around y can be the minimum (docs/simulator.md, "Why the shortcuts
    // are exact": Lanes).
    const auto [first, second] = BracketingLanes(y, lanes_count);
    return second != first && distance(second) < distance(first) ? second : first;
  }
  int best_lane = 0;
  double best = 0.0;
  for (int lane = 0; lane < lanes_count; ++lane) {
    const double d = distance(lane);
    if (lane == 0 || d < best) {
      best = d;
      best_lane = lane;
    }
  }
  return best_lane;
}

}  // namespace fullcycle::env
