// Lane-bucketed neighbour search equivalent to highway-env's linear scan over road.vehicles.
#include "env/neighbours.h"

#include <cmath>

#include "env/road.h"

namespace fullcycle::env {

void LaneIndex::Build(const std::vector<Vehicle>& vehicles, int lanes_count) {
  const int n = static_cast<int>(vehicles.size());
  // Road order sorted by (x, index): insertion sort, as the order barely changes per frame.
  if (static_cast<int>(order_.size()) != n) {
    order_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order_[static_cast<std::size_t>(i)] = i;
  }
  auto before = [&vehicles](int a, int b) {
    const double xa = vehicles[static_cast<std::size_t>(a)].x;
    const double xb = vehicles[static_cast<std::size_t>(b)].x;
    return xa < xb || (xa == xb && a < b);
  };
  for (int k = 1; k < n; ++k) {
    const int moving = order_[static_cast<std::size_t>(k)];
    int m = k;
    while (m > 0 && before(moving, order_[static_cast<std::size_t>(m - 1)])) {
      order_[static_cast<std::size_t>(m)] = order_[static_cast<std::size_t>(m - 1)];
      --m;
    }
    order_[static_cast<std::size_t>(m)] = moving;
  }

  capacity_ = n;
  counts_.assign(static_cast<std::size_t>(lanes_count), 0);
  members_.resize(static_cast<std::size_t>(lanes_count) * static_cast<std::size_t>(n));
  constexpr double kMargin = 1.0;  // [m] on_lane margin of neighbour_vehicles
  for (int i : order_) {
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
  const int* members = members_.data() + static_cast<std::ptrdiff_t>(lane) * capacity_;
  const int count = counts_[static_cast<std::size_t>(lane)];
  auto x_at = [&](int k) { return vehicles[static_cast<std::size_t>(members[k])].x; };
  // First member with x >= s (members are sorted by (x, road index)).
  int low = 0;
  int high = count;
  while (low < high) {
    const int mid = (low + high) / 2;
    if (x_at(mid) < s) {
      low = mid + 1;
    } else {
      high = mid;
    }
  }
  Neighbours result;
  // Front: the smallest x >= s; among equal x the latest in road order (the last of the run).
  int k = low;
  if (k < count && members[k] == self) ++k;
  if (k < count) {
    const double front_x = x_at(k);
    int best = k;
    for (int m = k + 1; m < count && x_at(m) == front_x; ++m) {
      if (members[m] != self) best = m;
    }
    result.front = members[best];
  }
  // Rear: the largest x < s; among equal x the earliest in road order (the first of the run).
  if (low > 0) {
    const double rear_x = x_at(low - 1);
    int first = low - 1;
    while (first > 0 && x_at(first - 1) == rear_x) --first;
    result.rear = members[first];
  }
  return result;
}

}  // namespace fullcycle::env
