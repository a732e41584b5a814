// highway-env Road.neighbour_vehicles: the closest vehicles ahead and behind on a lane, from a
// per-frame index of which vehicles each lane holds (positions do not change while vehicles act).
#pragma once

#include <vector>

#include "env/vehicle.h"

namespace fullcycle::env {

inline constexpr int kNoVehicle = -1;

struct Neighbours {
  int front = kNoVehicle;  // index of the preceding vehicle (s_v >= s), or kNoVehicle
  int rear = kNoVehicle;   // index of the following vehicle (s_v < s), or kNoVehicle
};

// The vehicles in x order: their indices sorted by (x, road index), and their x's in that order.
struct XOrder {
  std::vector<int> index;
  std::vector<double> x;   // x[k] = vehicles[index[k]].x
  bool has_ties = false;   // two vehicles share an x
  bool moved = false;      // the last SortByX changed the order (or started it anew)
  double max_speed = 0.0;  // the largest |speed| (the collision sweep's reach; a NaN is skipped)
};

// Sorts `order` for the vehicles' current positions, starting from its previous order (reset to
// 0..n-1 when the vehicle count changed). Insertion sort: the order barely changes between
// calls, and an already sorted order costs one comparison per vehicle. Also tells whether two
// vehicles share an x, their largest |speed|, and whether the order changed.
void SortByX(const std::vector<Vehicle>& vehicles, XOrder& order);

class LaneIndex {
 public:
  // Buckets every vehicle into each lane it is on with margin 1 (|r| <= 3 m), sorted by x;
  // `x_order` is the vehicles' SortByX order.
  void Build(const std::vector<Vehicle>& vehicles, const XOrder& x_order, int lanes_count);

  // The neighbours of vehicles[self] on `lane`: front = smallest s_v >= s (a later vehicle wins
  // ties), rear = largest s_v < s (an earlier one wins ties).
  Neighbours Find(const std::vector<Vehicle>& vehicles, int self, int lane) const;

  // Whether this index answers every query as `rebuilt`, built anew for the same vehicles, does:
  // the same rows and own positions, and a tie flag wherever `rebuilt` has one (a flag left from
  // an earlier tie only sends Find the careful way). The debug builds' check of a kept index.
  bool HoldsRowsOf(const LaneIndex& rebuilt) const;

  // Find(vehicles, self, vehicles[self].lane), read off the row where Build saw the vehicle on
  // its own lane (like every query, valid while positions and lanes are those Build saw; acting
  // changes neither).
  Neighbours FindOnOwnLane(const std::vector<Vehicle>& vehicles, int self) const {
    const std::size_t i = static_cast<std::size_t>(self);
    const int lane = vehicles[i].lane;
    const int position = own_position_[i];
    if (position < 0 || has_ties_[static_cast<std::size_t>(lane)])
      return Find(vehicles, self, lane);
    // Distinct x's: the neighbours are the entries beside the vehicle's own (Find's fast case).
    const int* members = members_.data() + static_cast<std::ptrdiff_t>(lane) * capacity_;
    const int count = counts_[static_cast<std::size_t>(lane)];
    Neighbours result;
    if (position + 1 < count) result.front = members[position + 1];
    if (position > 0) result.rear = members[position - 1];
    return result;
  }

 private:
  // vehicles[i].x (the rows hold indices; x is read where it is needed).
  static double X(const std::vector<Vehicle>& vehicles, int i) {
    return vehicles[static_cast<std::size_t>(i)].x;
  }
  // The first position in `lane`'s row whose x is >= s.
  int LowerBound(const std::vector<Vehicle>& vehicles, double s, int lane) const;

  int capacity_ = 0;               // vehicles per lane row of members_
  std::vector<int> counts_;        // vehicles on each lane
  std::vector<int> members_;       // lane-major rows of vehicle indices, sorted by (x, index)
  std::vector<char> has_ties_;     // per lane: two members share an x
  std::vector<int> own_position_;  // per vehicle: its position in its own lane's row, or -1
};

}  // namespace fullcycle::env
