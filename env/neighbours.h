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

class LaneIndex {
 public:
  // Buckets every vehicle into each lane it is on with margin 1 (|r| <= 3 m), sorted by x.
  void Build(const std::vector<Vehicle>& vehicles, int lanes_count);

  // The neighbours of vehicles[self] on `lane`: front = smallest s_v >= s (a later vehicle wins
  // ties), rear = largest s_v < s (an earlier one wins ties).
  Neighbours Find(const std::vector<Vehicle>& vehicles, int self, int lane) const;

 private:
  std::vector<int> order_;        // all vehicles sorted by (x, road index)
  int capacity_ = 0;              // vehicles per lane row of members_
  std::vector<int> counts_;       // vehicles on each lane
  std::vector<int> members_;      // lane-major rows of vehicle indices, sorted by (x, index)
};

}  // namespace fullcycle::env
