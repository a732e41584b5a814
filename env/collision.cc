// Swept separating-axis collision test and impact response (highway-env 1.12.1 objects.py and
// utils.are_polygons_intersecting).
#include "env/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "env/math_util.h"

namespace fullcycle::env {
namespace {

struct Point {
  double x;
  double y;
};

// The 4 corners of a vehicle's rectangle (the repeated first corner of highway-env's polygon
// does not change projections or edges).
struct Rectangle {
  Point corners[4];
};

Rectangle Corners(const Vehicle& v) {
  constexpr double kHalfL = kVehicleLength / 2;
  constexpr double kHalfW = kVehicleWidth / 2;
  const Point local[4] = {{-kHalfL, -kHalfW}, {-kHalfL, kHalfW}, {kHalfL, kHalfW}, {kHalfL, -kHalfW}};
  const double c = v.cos_h;
  const double s = v.sin_h;
  Rectangle r{};
  for (int i = 0; i < 4; ++i) {
    // (rotation @ points).T + position, with rotation [[c, -s], [s, c]].
    r.corners[i].x = (c * local[i].x + (-s) * local[i].y) + v.x;
    r.corners[i].y = (s * local[i].x + c * local[i].y) + v.y;
  }
  return r;
}

void Project(const Rectangle& r, double nx, double ny, double& lo, double& hi) {
  lo = hi = r.corners[0].x * nx + r.corners[0].y * ny;
  for (int i = 1; i < 4; ++i) {
    const double p = r.corners[i].x * nx + r.corners[i].y * ny;
    if (p < lo) lo = p;
    if (p > hi) hi = p;
  }
}

double IntervalDistance(double min_a, double max_a, double min_b, double max_b) {
  return min_a < min_b ? min_b - max_a : min_a - max_b;
}

Point Centre(const Rectangle& r) {
  return {(((r.corners[0].x + r.corners[1].x) + r.corners[2].x) + r.corners[3].x) / 4,
          (((r.corners[0].y + r.corners[1].y) + r.corners[2].y) + r.corners[3].y) / 4};
}

struct SatResult {
  bool intersecting = true;
  bool will_intersect = true;
  Point translation = {0.0, 0.0};
};

// utils.are_polygons_intersecting(a, b, disp_a, disp_b).
SatResult PolygonsIntersecting(const Rectangle& a, const Rectangle& b, Point disp) {
  SatResult result;
  double min_distance = std::numeric_limits<double>::infinity();
  Point axis = {0.0, 0.0};
  const Rectangle* polygons[2] = {&a, &b};
  for (const Rectangle* polygon : polygons) {
    for (int e = 0; e < 4; ++e) {
      const Point& p1 = polygon->corners[e];
      const Point& p2 = polygon->corners[(e + 1) % 4];
      double nx = -p2.y + p1.y;
      double ny = p2.x - p1.x;
      const double norm = Norm2(nx, ny);
      nx /= norm;
      ny /= norm;
      double min_a, max_a, min_b, max_b;
      Project(a, nx, ny, min_a, max_a);
      Project(b, nx, ny, min_b, max_b);
      if (IntervalDistance(min_a, max_a, min_b, max_b) > 0) result.intersecting = false;
      const double velocity_projection = nx * disp.x + ny * disp.y;
      if (velocity_projection < 0) {
        min_a += velocity_projection;
      } else {
        max_a += velocity_projection;
      }
      const double distance = IntervalDistance(min_a, max_a, min_b, max_b);
      if (distance > 0) result.will_intersect = false;
      if (!result.intersecting && !result.will_intersect) return result;
      if (std::fabs(distance) < min_distance) {
        min_distance = std::fabs(distance);
        const Point ca = Centre(a);
        const Point cb = Centre(b);
        const double dx = ca.x - cb.x;
        const double dy = ca.y - cb.y;
        const bool towards_a = dx * nx + dy * ny > 0;
        axis = towards_a ? Point{nx, ny} : Point{-nx, -ny};
      }
    }
  }
  if (result.will_intersect) result.translation = {min_distance * axis.x, min_distance * axis.y};
  return result;
}

}  // namespace

void HandleCollision(Vehicle& a, Vehicle& b, double dt) {
  if (!(a.check_collisions || b.check_collisions)) return;
  if (!(a.collidable && b.collidable)) return;
  // Broad phase: centre distance against half the diagonals plus A's travel.
  if (Norm2(b.x - a.x, b.y - a.y) > (kVehicleDiagonal + kVehicleDiagonal) / 2 + a.speed * dt) {
    return;
  }
  const Point disp_a = {a.vx() * dt, a.vy() * dt};
  const Point disp_b = {b.vx() * dt, b.vy() * dt};
  const SatResult sat =
      PolygonsIntersecting(Corners(a), Corners(b), {disp_a.x - disp_b.x, disp_a.y - disp_b.y});
  if (sat.will_intersect) {
    a.has_impact = b.has_impact = true;
    a.impact_x = sat.translation.x / 2;
    a.impact_y = sat.translation.y / 2;
    b.impact_x = -sat.translation.x / 2;
    b.impact_y = -sat.translation.y / 2;
  }
  if (sat.intersecting) a.crashed = b.crashed = true;
}

void HandleCollisions(std::vector<Vehicle>& vehicles, double dt, CollisionScratch& scratch) {
  const int n = static_cast<int>(vehicles.size());
  double max_speed = 0.0;
  for (const Vehicle& v : vehicles) max_speed = std::fmax(max_speed, std::fabs(v.speed));
  // No pair farther apart in x than this can pass the broad phase (with a safety margin for
  // the rounding of the norm).
  const double reach = (kVehicleDiagonal + max_speed * std::fabs(dt)) * (1 + 1e-9) + 1e-9;

  // Sweep along x (insertion sort: the order barely changes between frames), collect the
  // close pairs, then handle them in highway-env's (i, j) road order.
  std::vector<int>& order = scratch.order;
  if (static_cast<int>(order.size()) != n) {
    order.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  }
  auto x_of = [&](int i) { return vehicles[static_cast<std::size_t>(i)].x; };
  for (int k = 1; k < n; ++k) {
    const int moving = order[static_cast<std::size_t>(k)];
    int m = k;
    while (m > 0 && x_of(order[static_cast<std::size_t>(m - 1)]) > x_of(moving)) {
      order[static_cast<std::size_t>(m)] = order[static_cast<std::size_t>(m - 1)];
      --m;
    }
    order[static_cast<std::size_t>(m)] = moving;
  }
  std::vector<std::pair<int, int>>& pairs = scratch.pairs;
  pairs.clear();
  for (int k = 0; k < n; ++k) {
    const int i = order[static_cast<std::size_t>(k)];
    for (int m = k + 1; m < n && x_of(order[static_cast<std::size_t>(m)]) - x_of(i) <= reach; ++m) {
      const int j = order[static_cast<std::size_t>(m)];
      pairs.emplace_back(i < j ? i : j, i < j ? j : i);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) {
    HandleCollision(vehicles[static_cast<std::size_t>(i)], vehicles[static_cast<std::size_t>(j)],
                    dt);
  }
}

}  // namespace fullcycle::env
