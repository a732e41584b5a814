// highway-env 1.12.1 collisions: broad phase on centre distance, then a swept separating-axis
// test of the two rectangles (utils.are_polygons_intersecting), with impacts.
#pragma once

#include <utility>
#include <vector>

#include "env/neighbours.h"
#include "env/vehicle.h"

namespace fullcycle::env {

// RoadObject.handle_collisions(a, b, dt) for a earlier than b in road order, as highway-env writes
// it: the polygon test for every pair the broad phase passes (the reference HandleCollisions is
// tested against).
void HandleCollision(Vehicle& a, Vehicle& b, double dt);

// Reusable buffers of the collision pass (no allocation per frame once warm).
struct CollisionScratch {
  std::vector<std::pair<int, int>> pairs;  // candidate pairs of the current frame
};

// Road.step's collision pass over all pairs i < j in road order, pruned to the pairs that pass
// the broad phase (the result is the same as testing every pair). `x_order` is the vehicles'
// SortByX order for the current positions.
void HandleCollisions(std::vector<Vehicle>& vehicles, const XOrder& x_order, double dt,
                      CollisionScratch& scratch);

}  // namespace fullcycle::env
