// Lane-bucketed neighbour search equivalent to highway-env's linear scan over road.vehicles.
#include "env/neighbours.h"

#include <cmath>

#include "env/road.h"

namespace fullcycle::env {

void SortByX(const std::vector<Vehicle>& vehicles, XOrder& order) {
  const std::size_t n = vehicles.size();
  std::vector<int>& index = order.index;
  bool moved = false;
  if (index.size() != n) {
    index.resize(n);
    for (std::size_t i = 0; i < n; ++i) index[i] = static_cast<int>(i);
    moved = true;
  }
  std::vector<double>& xs = order.x;
  xs.resize(n);
  double max_speed = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vehicle& v = vehicles[static_cast<std::size_t>(index[k])];
    xs[k] = v.x;
    const double speed = std::fabs(v.speed);
    max_speed = speed > max_speed ? speed : max_speed;
  }
  order.max_speed = max_speed;
  bool ties = false;
  for (std::size_t k = 1; k < n; ++k) {
    const double x = xs[k];
    if (x > xs[k - 1]) continue;  // in place, and no tie with the sorted part before it
    const int moving = index[k];
    moved = true;
    std::size_t m = k;
    while (m > 0 && (x < xs[m - 1] || (x == xs[m - 1] && moving < index[m - 1]))) {
      index[m] = index[m - 1];
      xs[m] = xs[m - 1];
      --m;
    }
    index[m] = moving;
    xs[m] = x;
    // Two equal x's end up adjacent, and are adjacent when the later of them is placed (nothing
    // can lie between them in any part of the order): its neighbours then tell.
    ties = ties || (m > 0 && xs[m - 1] == x) || (m < k && xs[m + 1] == x);
  }
  order.has_ties = ties;
  order.moved = moved;
}

static_assert(Road::kStraight, "LaneIndex: one x order serves every lane's row");

void LaneIndex::Build(const std::vector<Vehicle>& vehicles, const XOrder& x_order,
                      int lanes_count) {
  const int n = static_cast<int>(vehicles.size());
  capacity_ = n;
  counts_.assign(static_cast<std::size_t>(lanes_count), 0);
  has_ties_.assign(static_cast<std::size_t>(lanes_count), 0);
  members_.resize(static_cast<std::size_t>(lanes_count) * static_cast<std::size_t>(n));
  own_position_.resize(static_cast<std::size_t>(n));
  // Raw pointers: the stores below then cannot alias the vectors' own fields.
  int* counts = counts_.data();
  int* members = members_.data();
  int* own_position = own_position_.data();
  // Appends vehicle i to `lane`'s row, returns its position there. Rows fill in x order.
  auto add = [&](int i, int lane) {
    const int count = counts[lane];
    members[static_cast<std::ptrdiff_t>(lane) * n + count] = i;
    counts[lane] = count + 1;
    return count;
  };
  constexpr double kMargin = 1.0;  // [m] on_lane margin of neighbour_vehicles
  const std::size_t size = x_order.index.size();
  for (std::size_t k = 0; k < size; ++k) {
    const int i = x_order.index[k];
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    const double x = x_order.x[k];
    int own = -1;
    const double r = Road::Lateral(v.y, v.lane);
    if (r > -1.0 && r < 1.0) {
      // Within 1 m of its lane's centre (most vehicles: on it, or settling within rounding of it
      // after a lane change): every other centre is over 3 m away, and its own lane holds it
      // wherever x is on the lane longitudinally.
      if (Road::OnLaneLongitudinally(x)) own = add(i, v.lane);
    } else {
      // Centres are 4 m apart, so only the lanes just below and above y can be within 3 m (a
      // clipped candidate lies over 4 m away and fails the test).
      const LanePair lanes = Road::BracketingLanes(v.y, lanes_count);
      if (Road::OnLane(x, v.y, lanes.first, kMargin)) {
        const int position = add(i, lanes.first);
        if (v.lane == lanes.first) own = position;
      }
      if (lanes.second != lanes.first && Road::OnLane(x, v.y, lanes.second, kMargin)) {
        const int position = add(i, lanes.second);
        if (v.lane == lanes.second) own = position;
      }
    }
    own_position[i] = own;
  }
  // Equal x's within a row need Find's careful search; there are none without equal x's at all.
  if (!x_order.has_ties) return;
  for (int lane = 0; lane < lanes_count; ++lane) {
    const int* row = members + static_cast<std::ptrdiff_t>(lane) * n;
    for (int e = 1; e < counts[lane]; ++e) {
      if (X(vehicles, row[e]) == X(vehicles, row[e - 1])) has_ties_[lane] = 1;
    }
  }
}

#ifdef FULLCYCLE_DEBUG_CHECKS  // only FULLCYCLE_DCHECK calls it
bool LaneIndex::HoldsRowsOf(const LaneIndex& rebuilt) const {
  if (capacity_ != rebuilt.capacity_ || counts_ != rebuilt.counts_ ||
      own_position_ != rebuilt.own_position_ || has_ties_.size() != rebuilt.has_ties_.size()) {
    return false;
  }
  for (std::size_t lane = 0; lane < counts_.size(); ++lane) {
    if (rebuilt.has_ties_[lane] && !has_ties_[lane]) return false;
    const std::size_t row = lane * static_cast<std::size_t>(capacity_);
    for (std::size_t e = row; e < row + static_cast<std::size_t>(counts_[lane]); ++e) {
      if (members_[e] != rebuilt.members_[e]) return false;
    }
  }
  return true;
}
#endif

int LaneIndex::LowerBound(const std::vector<Vehicle>& vehicles, double s, int lane) const {
  const int* members = members_.data() + static_cast<std::ptrdiff_t>(lane) * capacity_;
  int low = 0;
  int high = counts_[static_cast<std::size_t>(lane)];
  while (low < high) {
    const int mid = (low + high) / 2;
    if (X(vehicles, members[mid]) < s) {
      low = mid + 1;
    } else {
      high = mid;
    }
  }
  return low;
}

Neighbours LaneIndex::Find(const std::vector<Vehicle>& vehicles, int self, int lane) const {
  const double s = vehicles[static_cast<std::size_t>(self)].x;
  const int* members = members_.data() + static_cast<std::ptrdiff_t>(lane) * capacity_;
  const int count = counts_[static_cast<std::size_t>(lane)];
  auto xs = [&](int position) { return X(vehicles, members[position]); };
  // First member with x >= s (members are sorted by (x, road index)).
  const int low = LowerBound(vehicles, s, lane);
  Neighbours result;
  if (!has_ties_[static_cast<std::size_t>(lane)]) {
    // Distinct x's: the entries around `low`, stepping over the vehicle's own entry.
    const int front = low < count && members[low] == self ? low + 1 : low;
    if (front < count) result.front = members[front];
    if (low > 0) result.rear = members[low - 1];
    return result;
  }
  // Front: the smallest x >= s; among equal x the latest in road order (the last of the run).
  int k = low;
  if (k < count && members[k] == self) ++k;
  if (k < count) {
    const double front_x = xs(k);
    int best = k;
    for (int m = k + 1; m < count && xs(m) == front_x; ++m) {
      if (members[m] != self) best = m;
    }
    result.front = members[best];
  }
  // Rear: the largest x < s; among equal x the earliest in road order (the first of the run).
  if (low > 0) {
    const double rear_x = xs(low - 1);
    int first = low - 1;
    while (first > 0 && xs(first - 1) == rear_x) --first;
    result.rear = members[first];
  }
  return result;
}

}  // namespace fullcycle::env
