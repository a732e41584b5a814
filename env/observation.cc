// Kinematics observation (highway-env 1.12.1 KinematicObservation.observe with pandas' float64
// arithmetic, then a float32 cast).
#include "env/observation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "env/math_util.h"
#include "env/road.h"

namespace fullcycle::env {
namespace {

static_assert(Road::kStraight, "close_vehicles_to: the distance along the lanes is |dx|");

constexpr int kMaxRows = 64;  // bound on observed rows kept on the stack

// `Vehicle.to_dict` value of a feature; positions and velocities relative to `origin` if set.
double FeatureValue(const Vehicle& v, Feature feature, const Vehicle* origin) {
  switch (feature) {
    case Feature::kPresence:
      return 1.0;
    case Feature::kX:
      return origin ? v.x - origin->x : v.x;
    case Feature::kY:
      return origin ? v.y - origin->y : v.y;
    case Feature::kVx:
      return origin ? v.vx() - origin->vx() : v.vx();
    case Feature::kVy:
      return origin ? v.vy() - origin->vy() : v.vy();
    case Feature::kHeading:
      return v.heading.angle();
    case Feature::kCosH:
      return v.heading.cos();
    case Feature::kSinH:
      return v.heading.sin();
  }
  return 0.0;
}

// The automatic features_range of normalize_obs; false for features without one.
bool FeatureRange(Feature feature, int lanes_count, double& lo, double& hi) {
  switch (feature) {
    case Feature::kX:
      lo = -5.0 * kMaxVehicleSpeed;
      hi = 5.0 * kMaxVehicleSpeed;
      return true;
    case Feature::kY:
      lo = -kLaneWidth * lanes_count;
      hi = kLaneWidth * lanes_count;
      return true;
    case Feature::kVx:
    case Feature::kVy:
      lo = -2.0 * kMaxVehicleSpeed;
      hi = 2.0 * kMaxVehicleSpeed;
      return true;
    default:
      return false;
  }
}

}  // namespace

void ObserveKinematics(const std::vector<Vehicle>& vehicles, const ObservationConfig& config,
                       int lanes_count, float* out) {
  const Vehicle& ego = vehicles.front();
  const int rows = config.vehicles_count;
  const int n_features = static_cast<int>(config.features.size());

  // close_vehicles_to: within the perception radius, not too far behind, stable-sorted by |dx|.
  struct Candidate {
    double key;
    int index;
  };
  std::array<Candidate, kMaxRows> nearest{};
  int count = 0;
  const int wanted = std::min(rows - 1, kMaxRows);
  for (int i = 1; i < static_cast<int>(vehicles.size()); ++i) {
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    const double dx = v.x - ego.x;
    if (!(Norm2(v.x - ego.x, v.y - ego.y) < kPerceptionDistance)) continue;
    if (!config.see_behind && !(-kSeeBehindDistance < dx)) continue;
    // Insert into the kept prefix, after equal keys (stable), dropping what falls off the end.
    const double key = std::fabs(dx);
    int pos = count;
    while (pos > 0 && nearest[static_cast<std::size_t>(pos - 1)].key > key) --pos;
    if (pos >= wanted) continue;
    const int last = count < wanted ? count : wanted - 1;
    for (int k = last; k > pos; --k) {
      nearest[static_cast<std::size_t>(k)] = nearest[static_cast<std::size_t>(k - 1)];
    }
    nearest[static_cast<std::size_t>(pos)] = {key, i};
    if (count < wanted) ++count;
  }

  const Vehicle* origin = config.absolute ? nullptr : &ego;
  for (int row = 0; row < rows; ++row) {
    float* out_row = out + static_cast<std::ptrdiff_t>(row) * n_features;
    if (row > count) {
      std::fill(out_row, out_row + n_features, 0.0f);
      continue;
    }
    const Vehicle& v =
        row == 0
            ? ego
            : vehicles[static_cast<std::size_t>(nearest[static_cast<std::size_t>(row - 1)].index)];
    for (int f = 0; f < n_features; ++f) {
      const Feature feature = config.features[static_cast<std::size_t>(f)];
      double value = FeatureValue(v, feature, row == 0 ? nullptr : origin);
      double lo = 0.0;
      double hi = 0.0;
      if (config.normalize && FeatureRange(feature, lanes_count, lo, hi)) {
        value = Lmap(value, lo, hi, -1.0, 1.0);
        if (config.clip) value = Clip(value, -1.0, 1.0);
      }
      out_row[f] = static_cast<float>(value);
    }
  }
}

void KinematicsBounds(const ObservationConfig& config, float& low, float& high) {
  // Normalised, clipped columns lie in [-1, 1], as do presence, cos_h and sin_h; heading and
  // unnormalised positions and speeds are unbounded.
  const bool bounded = std::none_of(config.features.begin(), config.features.end(), [&](Feature f) {
    const bool scaled =
        f == Feature::kX || f == Feature::kY || f == Feature::kVx || f == Feature::kVy;
    return f == Feature::kHeading || (scaled && !(config.normalize && config.clip));
  });
  low = bounded ? -1.0f : -std::numeric_limits<float>::infinity();
  high = bounded ? 1.0f : std::numeric_limits<float>::infinity();
}

}  // namespace fullcycle::env
