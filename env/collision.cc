// Swept separating-axis collision test and impact response (highway-env 1.12.1 objects.py and
// utils.are_polygons_intersecting).
#include "env/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "env/math_util.h"
#include "env/road.h"

namespace fullcycle::env {
namespace {

static_assert(Road::kStraight, "the x sweep and the road-aligned pair skip: lanes along +x");

// The speeds up to which each skip of the polygon test is exact; faster pairs take the test.
constexpr double kAlignedSkipMaxSpeed = 50.0;      // [m/s]
constexpr double kSeparatedSkipMaxSpeed = 1000.0;  // [m/s]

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
  const Point local[4] = {
      {-kHalfL, -kHalfW}, {-kHalfL, kHalfW}, {kHalfL, kHalfW}, {kHalfL, -kHalfW}};
  const double c = v.heading.cos();
  const double s = v.heading.sin();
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

// The checks of handle_collisions before the polygon test. They read no field the collision
// pass writes, so their outcome does not depend on the order pairs are handled in.
bool BroadPhase(const Vehicle& a, const Vehicle& b, double dt) {
  if (!(a.check_collisions || b.check_collisions)) return false;
  if (!(a.collidable && b.collidable)) return false;
  // Centre distance against half the diagonals plus A's travel.
  return !(Norm2(b.x - a.x, b.y - a.y) > (kVehicleDiagonal + kVehicleDiagonal) / 2 + a.speed * dt);
}

// Whether two vehicles are aligned with the road to within 1e-9 rad and more than a width plus
// 1e-6 m apart laterally: then the polygon test finds no contact (docs/simulator.md, "Why the
// shortcuts are exact": Collision skips).
bool AlignedAndApart(const Vehicle& a, const Vehicle& b, double dt) {
  constexpr double kAligned = 1e-9;  // [rad]
  return a.heading.cos() == 1.0 && std::fabs(a.heading.sin()) <= kAligned &&
         b.heading.cos() == 1.0 && std::fabs(b.heading.sin()) <= kAligned &&
         std::fabs(a.speed) <= kAlignedSkipMaxSpeed && std::fabs(b.speed) <= kAlignedSkipMaxSpeed &&
         dt > 0.0 && dt <= 1.0 && std::isfinite(a.x) && std::isfinite(b.x) && std::isfinite(a.y) &&
         std::isfinite(b.y) && std::fabs(a.y - b.y) > kVehicleWidth + 1e-6;
}

// The gap along the unit axis (nx, ny) between rectangle a (half-extent `a_half` along it) and
// rectangle b, less the relative displacement's projection on it: b's half-extent along the axis
// is L/2 |u_b . n| + W/2 |w_b . n| for its heading u_b = (cos, sin) and w_b = (-sin, cos).
double GapAlong(const Vehicle& a, const Vehicle& b, double a_half, double nx, double ny,
                double dt) {
  constexpr double kHalfL = kVehicleLength / 2;
  constexpr double kHalfW = kVehicleWidth / 2;
  const double b_half = kHalfL * std::fabs(b.heading.cos() * nx + b.heading.sin() * ny) +
                        kHalfW * std::fabs(b.heading.cos() * ny - b.heading.sin() * nx);
  const double centres = std::fabs((b.x - a.x) * nx + (b.y - a.y) * ny);
  const double travel = std::fabs(((a.vx() - b.vx()) * nx + (a.vy() - b.vy()) * ny) * dt);
  return centres - a_half - b_half - travel;
}

// Whether one of the four edge normals the polygon test uses separates the rectangles by more
// than 1e-6 m, before and after the frame's displacement: then it finds no contact either
// (docs/simulator.md, "Why the shortcuts are exact": Collision skips).
bool SeparatedOnAnEdgeNormal(const Vehicle& a, const Vehicle& b, double dt) {
  constexpr double kMargin = 1e-6;        // [m]
  constexpr double kMaxCoordinate = 1e6;  // [m]
  const bool within = std::fabs(a.x) <= kMaxCoordinate && std::fabs(a.y) <= kMaxCoordinate &&
                      std::fabs(b.x) <= kMaxCoordinate && std::fabs(b.y) <= kMaxCoordinate &&
                      std::fabs(a.speed) <= kSeparatedSkipMaxSpeed &&
                      std::fabs(b.speed) <= kSeparatedSkipMaxSpeed && dt > 0.0 && dt <= 1.0 &&
                      std::fabs(a.heading.cos()) <= 1.0 && std::fabs(a.heading.sin()) <= 1.0 &&
                      std::fabs(b.heading.cos()) <= 1.0 && std::fabs(b.heading.sin()) <= 1.0;
  if (!within) return false;  // NaNs included
  constexpr double kHalfL = kVehicleLength / 2;
  constexpr double kHalfW = kVehicleWidth / 2;
  // Across a's heading first: side by side on neighbouring lanes, the usual pair.
  return GapAlong(a, b, kHalfW, -a.heading.sin(), a.heading.cos(), dt) > kMargin ||
         GapAlong(b, a, kHalfW, -b.heading.sin(), b.heading.cos(), dt) > kMargin ||
         GapAlong(a, b, kHalfL, a.heading.cos(), a.heading.sin(), dt) > kMargin ||
         GapAlong(b, a, kHalfL, b.heading.cos(), b.heading.sin(), dt) > kMargin;
}

// The rest of handle_collisions for a pair that passed the broad phase: the polygon test, then
// impacts and crashes.
void Respond(Vehicle& a, Vehicle& b, double dt) {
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

// Respond, skipped where it would change nothing.
void NarrowPhase(Vehicle& a, Vehicle& b, double dt) {
  if (!AlignedAndApart(a, b, dt) && !SeparatedOnAnEdgeNormal(a, b, dt)) Respond(a, b, dt);
}

}  // namespace

void HandleCollision(Vehicle& a, Vehicle& b, double dt) {
  if (BroadPhase(a, b, dt)) Respond(a, b, dt);
}

void HandleCollisions(std::vector<Vehicle>& vehicles, const XOrder& x_order, double dt,
                      CollisionScratch& scratch) {
  const int n = static_cast<int>(vehicles.size());
  const double max_speed = x_order.max_speed;
  // No pair farther apart in x than this can pass the broad phase (with a safety margin for
  // the rounding of the norm).
  const double reach = (kVehicleDiagonal + max_speed * std::fabs(dt)) * (1 + 1e-9) + 1e-9;

  // Sweep along x collecting the pairs that pass the broad phase, then handle them in
  // highway-env's (i, j) road order.
  const int* index = x_order.index.data();
  const double* xs = x_order.x.data();
  std::vector<std::pair<int, int>>& pairs = scratch.pairs;
  pairs.clear();
  for (int k = 0; k + 1 < n; ++k) {
    if (!(xs[k + 1] - xs[k] <= reach)) continue;  // most vehicles: none within reach ahead
    const int i = index[k];
    for (int m = k + 1; m < n && xs[m] - xs[k] <= reach; ++m) {
      const int j = index[m];
      const int first = i < j ? i : j;
      const int second = i < j ? j : i;
      if (BroadPhase(vehicles[static_cast<std::size_t>(first)],
                     vehicles[static_cast<std::size_t>(second)], dt)) {
        pairs.emplace_back(first, second);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) {
    NarrowPhase(vehicles[static_cast<std::size_t>(i)], vehicles[static_cast<std::size_t>(j)], dt);
  }
}

}  // namespace fullcycle::env
