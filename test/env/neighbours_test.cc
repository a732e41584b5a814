// The lane index's neighbour queries against highway-env's linear scan (Road.neighbour_vehicles),
// on random scenes with shared x's, vehicles between lanes and on the on_lane margin.
#include "env/neighbours.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "env/dynamics.h"
#include "env/math_util.h"
#include "env/numpy_rng.h"
#include "env/road.h"
#include "test/env/test_vehicles.h"

namespace fullcycle::env {
namespace {

// neighbour_vehicles as highway-env writes it: every other vehicle on `lane` with margin 1;
// front = smallest s_v >= s (a later one wins ties), rear = largest s_v < s (an earlier one wins).
Neighbours Scan(const std::vector<Vehicle>& vehicles, int self, int lane) {
  const double s = vehicles[static_cast<std::size_t>(self)].x;
  Neighbours result;
  for (int i = 0; i < static_cast<int>(vehicles.size()); ++i) {
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    if (i == self || !Road::OnLane(v.x, v.y, lane, 1.0)) continue;
    if (s <= v.x &&
        (result.front == kNoVehicle || v.x <= vehicles[static_cast<std::size_t>(result.front)].x)) {
      result.front = i;
    }
    if (v.x < s &&
        (result.rear == kNoVehicle || v.x > vehicles[static_cast<std::size_t>(result.rear)].x)) {
      result.rear = i;
    }
  }
  return result;
}

std::vector<Vehicle> RandomScene(NumpyRng& rng, int lanes_count) {
  const int n = 1 + static_cast<int>(rng.Integers(30));
  // Half the scenes with coarse x's, which make ties common; the others (almost surely) without.
  const bool coarse = rng.Integers(2) == 0;
  // Settling after a lane change leaves vehicles within rounding of a centre (1e-13), so the
  // index has a path for |r| < 1.
  const double offsets[] = {0.0, 1e-13, -1e-13, 0.999, -0.999, 1.0, -1.0,
                            2.9, -2.9,  3.0,    -3.0,  3.1,    2.0};
  Road road;
  road.lanes_count = lanes_count;
  std::vector<Vehicle> vehicles(static_cast<std::size_t>(n));
  for (Vehicle& v : vehicles) {
    // Some vehicles off the lane centres, some between lanes.
    v.x = coarse && rng.Integers(2) == 0 ? 0.5 * static_cast<double>(rng.Integers(24))
                                         : rng.Uniform(-10.0, 40.0);
    const int lane = static_cast<int>(rng.Integers(lanes_count));
    const double offset =
        rng.Integers(3) == 0 ? rng.Uniform(-4.0, 4.0) : offsets[rng.Integers(std::size(offsets))];
    v.y = Road::LaneCenter(lane) + offset;
    v.lane = road.ClosestLane(v.x, v.y, 0.0);
  }
  return vehicles;
}

TEST_CASE("lane index queries equal highway-env's neighbour scan", "[env][neighbours]") {
  NumpyRng rng(17);
  LaneIndex index;
  XOrder order;
  int ties_seen = 0;
  int scenes_without_ties = 0;
  for (int scene = 0; scene < 3000; ++scene) {
    const int lanes_count = 1 + static_cast<int>(rng.Integers(5));
    const std::vector<Vehicle> vehicles = RandomScene(rng, lanes_count);
    SortByX(vehicles, order);
    const std::vector<int>& sorted = order.index;
    REQUIRE(sorted.size() == vehicles.size());
    REQUIRE(order.x.size() == vehicles.size());
    bool scene_has_ties = false;
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      REQUIRE(order.x[k] == vehicles[static_cast<std::size_t>(sorted[k])].x);
      if (k == 0) continue;
      const Vehicle& a = vehicles[static_cast<std::size_t>(sorted[k - 1])];
      const Vehicle& b = vehicles[static_cast<std::size_t>(sorted[k])];
      REQUIRE((a.x < b.x || (a.x == b.x && sorted[k - 1] < sorted[k])));
      if (a.x == b.x) {
        ++ties_seen;
        scene_has_ties = true;
      }
    }
    REQUIRE(order.has_ties == scene_has_ties);
    if (!scene_has_ties) ++scenes_without_ties;
    index.Build(vehicles, order, lanes_count);
    for (int self = 0; self < static_cast<int>(vehicles.size()); ++self) {
      for (int lane = 0; lane < lanes_count; ++lane) {
        const Neighbours expected = Scan(vehicles, self, lane);
        const Neighbours found = index.Find(vehicles, self, lane);
        REQUIRE(found.front == expected.front);
        REQUIRE(found.rear == expected.rear);
      }
      const Neighbours own = index.FindOnOwnLane(vehicles, self);
      const Neighbours expected =
          Scan(vehicles, self, vehicles[static_cast<std::size_t>(self)].lane);
      REQUIRE(own.front == expected.front);
      REQUIRE(own.rear == expected.rear);
    }
  }
  CHECK(ties_seen > 1000);            // the tie-breaking paths were exercised
  CHECK(scenes_without_ties > 1000);  // and the rows without ties
}

// get_closest_lane_index as highway-env writes it: the first argmin over all lanes of
// distance_with_heading.
int ArgminLane(const Road& road, double x, double y, double heading) {
  int best = 0;
  double best_distance = 0.0;
  for (int lane = 0; lane < road.lanes_count; ++lane) {
    const double d = std::fabs(Road::Lateral(y, lane)) + PyMax(x - kLaneLength, 0.0) +
                     PyMax(0.0 - x, 0.0) + std::fabs(WrapToPi(heading - 0.0));
    if (lane == 0 || d < best_distance) {
      best = lane;
      best_distance = d;
    }
  }
  return best;
}

TEST_CASE("the closest lane equals the argmin of distance_with_heading over all lanes",
          "[env][neighbours]") {
  NumpyRng rng(29);
  for (int k = 0; k < 200000; ++k) {
    Road road;
    road.lanes_count = 1 + static_cast<int>(rng.Integers(6));
    // Mostly on the road, sometimes beyond either end, before the start or turned.
    const double x = rng.Integers(8) == 0 ? rng.Uniform(-20.0, 10020.0) : rng.Uniform(0.0, 500.0);
    const double y = rng.Uniform(-6.0, 4.0 * road.lanes_count + 2.0);
    const double heading = rng.Integers(4) == 0 ? rng.Uniform(-4.0, 4.0) : 0.0;
    REQUIRE(road.ClosestLane(x, y, heading) == ArgminLane(road, x, y, heading));
  }
}

TEST_CASE("a kinematic step leaves the vehicle on the closest lane", "[env][neighbours]") {
  // KinematicStep skips the lane search where its result is known (position and heading
  // unchanged, or near a lane centre): after every step the lane must be the full argmin.
  NumpyRng rng(31);
  int near_centre = 0;
  for (int k = 0; k < 200000; ++k) {
    Road road;
    road.lanes_count = 1 + static_cast<int>(rng.Integers(5));
    const double x = rng.Integers(10) == 0 ? rng.Uniform(-10.0, 10010.0) : rng.Uniform(0.0, 500.0);
    const double offsets[] = {0.0, 1e-13, -0.99, 0.99, rng.Uniform(-3.0, 3.0)};
    const double y = Road::LaneCenter(static_cast<int>(rng.Integers(road.lanes_count))) +
                     offsets[rng.Integers(std::size(offsets))];
    const double headings[] = {
        0.0, 1e-12, -0.49, 0.49, rng.Uniform(-0.6, 0.6), rng.Uniform(-4.0, 4.0), std::nan("")};
    Vehicle v = testing::VehicleAt(x, y, headings[rng.Integers(std::size(headings))],
                                   rng.Uniform(0.0, 35.0));
    v.steering = rng.Integers(2) == 0 ? 0.0 : rng.Uniform(-0.5, 0.5);
    // With lane_is_current the lane must be the closest one before the step; without, any lane.
    const bool lane_is_current = rng.Integers(2) == 0;
    v.lane = lane_is_current ? ArgminLane(road, v.x, v.y, v.heading.angle())
                             : static_cast<int>(rng.Integers(road.lanes_count));
    const double dt = rng.Integers(2) == 0 ? 0.1 : 1.0 / 15;
    KinematicStep(v, dt, road, lane_is_current);
    if (std::fabs(Road::Lateral(v.y, v.lane)) < 1.0) ++near_centre;
    REQUIRE(v.lane == ArgminLane(road, v.x, v.y, v.heading.angle()));
  }
  CHECK(near_centre > 50000);
}

TEST_CASE("where every kinematic step keeps its lane rows and no order changes, the index holds",
          "[env][neighbours]") {
  // HighwayEnv keeps its lane index across a frame when every KinematicStep returns true and
  // SortByX moved nothing (and saw no equal x's): the kept rows must answer every query as rows
  // built anew for the stepped vehicles do.
  NumpyRng rng(37);
  LaneIndex kept;
  LaneIndex rebuilt;
  XOrder order;
  int reused = 0;
  int kept_rows_steps = 0;
  for (int scene = 0; scene < 60000; ++scene) {
    const int lanes_count = 1 + static_cast<int>(rng.Integers(5));
    Road road;
    road.lanes_count = lanes_count;
    std::vector<Vehicle> vehicles = RandomScene(rng, lanes_count);
    for (Vehicle& v : vehicles) {
      // Spread out in x (so that a step rarely reorders them), near the lanes' span ends at
      // times; most aligned, some settling, a few turning, an impact now and then.
      v.x = rng.Integers(20) == 0 ? rng.Uniform(-10.0, 10.0) + (rng.Integers(2) ? kLaneLength : 0.0)
                                  : v.x * 40.0;
      const double headings[] = {0.0, 0.0, 0.0, 1e-13, -1e-9, rng.Uniform(-0.3, 0.3)};
      v.heading.Set(headings[rng.Integers(std::size(headings))]);
      v.steering = rng.Integers(3) == 0 ? rng.Uniform(-1e-6, 1e-6) : 0.0;
      if (rng.Integers(10) == 0) v.steering = rng.Uniform(-0.5, 0.5);
      v.speed = rng.Uniform(0.0, 35.0);
      if (rng.Integers(50) == 0) {
        v.has_impact = true;
        v.impact_x = rng.Uniform(-0.5, 0.5);
        v.impact_y = rng.Uniform(-3.0, 3.0);
      }
    }
    order.index.clear();
    SortByX(vehicles, order);
    kept.Build(vehicles, order, lanes_count);
    bool same_rows = true;
    const double dt = rng.Integers(2) == 0 ? 0.1 : 1.0;
    for (Vehicle& v : vehicles) {
      const bool step_keeps = KinematicStep(v, dt, road, true);
      kept_rows_steps += step_keeps;
      same_rows = same_rows && step_keeps;
    }
    SortByX(vehicles, order);
    if (!same_rows || order.moved || order.has_ties) continue;
    ++reused;
    rebuilt.Build(vehicles, order, lanes_count);
    for (int self = 0; self < static_cast<int>(vehicles.size()); ++self) {
      for (int lane = 0; lane < lanes_count; ++lane) {
        const Neighbours want = rebuilt.Find(vehicles, self, lane);
        const Neighbours got = kept.Find(vehicles, self, lane);
        REQUIRE(got.front == want.front);
        REQUIRE(got.rear == want.rear);
      }
      const Neighbours want = rebuilt.FindOnOwnLane(vehicles, self);
      const Neighbours got = kept.FindOnOwnLane(vehicles, self);
      REQUIRE(got.front == want.front);
      REQUIRE(got.rear == want.rear);
    }
  }
  CHECK(reused > 1000);             // scenes where the rows were kept
  CHECK(kept_rows_steps > 300000);  // steps that kept their rows
}

}  // namespace
}  // namespace fullcycle::env
