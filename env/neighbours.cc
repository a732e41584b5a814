// Lane-bucketed neighbour search equivalent to highway-env's linear scan over road.vehicles.
#include "env/neighbours.h"

#include <cmath>

#include "env/road.h"

namespace fullcycle::env {

void LaneIndex::Build(const std::vector<Vehicle>& vehicles, int lanes_count) {
  const int n = static_cast<int>(vehicles.size());
  capacity_ = n;
  counts_.assign(static_cast<std::size_t>(lanes_count), 0);
  members_.resize(static_cast<std::size_t>(lanes_count) * static_cast<std::size_t>(n));
  constexpr double kMargin = 1.0;  // [m] on_lane margin of neighbour_vehicles
  for (int i = 0; i < n; ++i) {
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    // Centres are 4 m apart, so only the lanes just below and above y can be within 3 m.
    const int below = static_cast<int>(std::floor(v.y / kLaneWidth));
    for (int lane = below < 0 ? 0 : below; lane <= below + 1 && lane < lanes_count; ++lane) {
      if (Road::OnLane(v.x, v.y, lane, kMargin)) {
        int& count = counts_[static_cast<std::size_t>(lane)];
        members_[static_cast<std::size_t>(lane * n + count)] = i;
        ++count;
      }
    }
  }
}

Neighbours LaneIndex::Find(const std::vector<Vehicle>& vehicles, int self, int lane) const {
  const double s = vehicles[static_cast<std::size_t>(self)].x;
  Neighbours result;
  double s_front = 0.0;
  double s_rear = 0.0;
  const int* members = members_.data() + static_cast<std::ptrdiff_t>(lane) * capacity_;
  const int count = counts_[static_cast<std::size_t>(lane)];
  for (int k = 0; k < count; ++k) {
    const int i = members[k];
    if (i == self) continue;
    const double s_v = vehicles[static_cast<std::size_t>(i)].x;
    if (s <= s_v && (result.front == kNoVehicle || s_v <= s_front)) {
      s_front = s_v;
      result.front = i;
    }
    if (s_v < s && (result.rear == kNoVehicle || s_v > s_rear)) {
      s_rear = s_v;
      result.rear = i;
    }
  }
  return result;
}

}  // namespace fullcycle::env
