// Lane-bucketed neighbour search equivalent to highway-env's linear scan over road.vehicles.
#include "env/neighbours.h"

#include "env/road.h"

namespace fullcycle::env {

void LaneIndex::Build(const std::vector<Vehicle>& vehicles, int lanes_count) {
  lanes_.resize(static_cast<std::size_t>(lanes_count));
  for (auto& lane : lanes_) lane.clear();
  constexpr double kMargin = 1.0;  // [m] on_lane margin of neighbour_vehicles
  for (int i = 0; i < static_cast<int>(vehicles.size()); ++i) {
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    // Only lanes whose centre is within 3 m can hold the vehicle.
    const int low = static_cast<int>((v.y - (kLaneWidth / 2 + kMargin)) / kLaneWidth) - 1;
    const int high = static_cast<int>((v.y + (kLaneWidth / 2 + kMargin)) / kLaneWidth) + 1;
    for (int lane = low < 0 ? 0 : low; lane <= high && lane < lanes_count; ++lane) {
      if (Road::OnLane(v.x, v.y, lane, kMargin)) lanes_[static_cast<std::size_t>(lane)].push_back(i);
    }
  }
}

Neighbours LaneIndex::Find(const std::vector<Vehicle>& vehicles, int self, int lane) const {
  const double s = vehicles[static_cast<std::size_t>(self)].x;
  Neighbours result;
  double s_front = 0.0;
  double s_rear = 0.0;
  for (int i : lanes_[static_cast<std::size_t>(lane)]) {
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
