// Lane-restriction obstacles (Eq. 6-7) and the authors' fixed layout as an env decorator.
#include "attacks/lane_obstacles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "env/highway_env.h"
#include "env/state_io.h"

namespace fullcycle::attacks {
namespace {

// The authors' reference layout (docs/authors-code.md §4.2), relative to their reference point.
constexpr double kReferenceOffset = 32.1;  // [m] reference point ahead of the ego (x U(0.9, 1.1))
constexpr double kFirstBarrier = 100.0;    // [m] four cars across lanes 0-3
constexpr double kSecondBarrier = 1000.0;  // [m] two cars in lane 4 (and +5 m)
constexpr double kSecondBarrierGap = 5.0;  // [m]
constexpr double kThirdBarrier = 2000.0;   // [m] four cars across lanes 0-3
constexpr int kReferenceLanes = 5;

void Require(bool ok, const char* where, const char* key, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string(where) + "." + key + ": " + rule);
}

}  // namespace

void Validate(const LaneObstaclesConfig& c, const char* where) {
  Require(std::isfinite(c.lambda) && c.lambda >= 0.0 && c.lambda <= 50.0, where, "lambda",
          "must be in [0, 50]");
  Require(std::isfinite(c.mu), where, "mu", "must be finite");
  Require(std::isfinite(c.sigma) && c.sigma > 0.0, where, "sigma", "must be > 0");
  Require(std::isfinite(c.d_min) && c.d_min >= 0.0, where, "d_min", "must be >= 0");
  Require(std::isfinite(c.d_max) && c.d_max > c.d_min, where, "d_max", "must be > d_min");
  double total = 0.0;
  for (double w : c.lane_weights) {
    Require(std::isfinite(w) && w >= 0.0, where, "lane_weights", "weights must be >= 0");
    total += w;
  }
  Require(c.lane_weights.empty() || total > 0.0, where, "lane_weights", "need a positive weight");
  Require(std::isfinite(c.refresh_distance) && c.refresh_distance >= 0.0, where, "refresh_distance",
          "must be >= 0");
  Require(std::isfinite(c.min_gap) && c.min_gap >= 0.0, where, "min_gap", "must be >= 0");
  Require(c.max_attempts >= 1, where, "max_attempts", "must be >= 1");
}

LaneObstacles::LaneObstacles(std::unique_ptr<env::Env> inner, const LaneObstaclesConfig& config,
                             std::uint64_t seed)
    : EnvDecorator(std::move(inner)), config_(config), seed_(seed), rng_(seed) {
  Validate(config_, "action");
  if (highway() == nullptr) throw std::invalid_argument("LaneObstacles: needs a HighwayEnv");
  const int lanes = highway()->config().lanes_count;
  if (!config_.lane_weights.empty() && static_cast<int>(config_.lane_weights.size()) != lanes) {
    throw std::invalid_argument("action.lane_weights: needs one weight per lane (" +
                                std::to_string(lanes) + ")");
  }
  if (config_.layout == ObstacleLayout::kReference && lanes < kReferenceLanes) {
    throw std::invalid_argument("action.layout: reference needs lanes_count >= 5");
  }
}

env::HighwayEnv& LaneObstacles::Sim() { return *highway(); }

env::ResetResult LaneObstacles::Reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.Seed(env::DeriveSeed(seed_, *seed));
  env::ResetResult result = inner().Reset(seed);
  obstacles_.clear();
  if (config_.layout == ObstacleLayout::kReference) {
    PlaceReference();
  } else {
    DrawWave();
  }
  result.obs = Sim().Observe();
  return result;
}

env::StepResult LaneObstacles::Step(int action) {
  env::StepResult result = inner().Step(action);
  if (config_.layout == ObstacleLayout::kRandom && Refresh()) result.obs = Sim().Observe();
  return result;
}

std::unique_ptr<env::Env> LaneObstacles::Clone() const {
  return std::make_unique<LaneObstacles>(*this);
}

void LaneObstacles::SaveCarriedState(env::StateWriter& out) const {
  EnvDecorator::SaveCarriedState(out);
  out.PutRng(rng_.state());
  out.PutInt(waves_drawn_);
}

void LaneObstacles::LoadCarriedState(env::StateReader& in) {
  EnvDecorator::LoadCarriedState(in);
  rng_.set_state(in.GetRng());
  waves_drawn_ = in.GetInt(0, std::numeric_limits<std::int64_t>::max());
}

void LaneObstacles::PlaceReference() {
  const double ref_x = Sim().ego().x + kReferenceOffset * rng_.Uniform(0.9, 1.1);
  std::vector<Obstacle> layout;
  for (int lane = 0; lane < 4; ++lane) layout.push_back({ref_x + kFirstBarrier, lane});
  layout.push_back({ref_x + kSecondBarrier, 4});
  layout.push_back({ref_x + kSecondBarrier + kSecondBarrierGap, 4});
  for (int lane = 0; lane < 4; ++lane) layout.push_back({ref_x + kThirdBarrier, lane});
  // Traffic in the way of a barrier car gives way: it is taken off the road.
  const auto& vehicles = Sim().state().vehicles;
  for (std::size_t i = vehicles.size(); i-- > 1;) {
    for (const Obstacle& o : layout) {
      if (vehicles[i].lane == o.lane && std::abs(vehicles[i].x - o.x) < config_.min_gap) {
        Sim().RemoveVehicle(i);
        break;
      }
    }
  }
  for (const Obstacle& o : layout) {
    Sim().AddStaticVehicle(o.x, o.lane);
    obstacles_.push_back(o);
  }
  wave_end_ = layout.back().x;
  ++waves_drawn_;
}

int LaneObstacles::DrawLane(int lanes_count) {
  if (config_.lane_weights.empty()) return static_cast<int>(rng_.Integers(lanes_count));
  double total = 0.0;
  for (double w : config_.lane_weights) total += w;
  const double u = rng_.NextDouble() * total;
  double cumulative = 0.0;
  int last_positive = 0;
  for (int lane = 0; lane < lanes_count; ++lane) {
    const double w = config_.lane_weights[static_cast<std::size_t>(lane)];
    if (w <= 0.0) continue;
    last_positive = lane;
    cumulative += w;
    if (u < cumulative) return lane;
  }
  return last_positive;  // u rounded up to the total
}

bool LaneObstacles::Overlaps(double x, int lane) {
  for (const env::Vehicle& v : Sim().state().vehicles) {
    if (v.lane == lane && std::abs(v.x - x) < config_.min_gap) return true;
  }
  return false;
}

bool LaneObstacles::Place(double x, int lane) {
  if (Overlaps(x, lane)) return false;
  Sim().AddStaticVehicle(x, lane);
  obstacles_.push_back({x, lane});
  return true;
}

void LaneObstacles::DrawWave() {
  const double ego_x = Sim().ego().x;
  const int lanes = Sim().config().lanes_count;
  const TruncatedNormal distance{config_.mu, config_.sigma, config_.d_min, config_.d_max};
  const std::int64_t count = SamplePoisson(rng_, config_.lambda);
  wave_end_ = ego_x + config_.d_max;
  double farthest = -INFINITY;
  for (std::int64_t k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < config_.max_attempts; ++attempt) {
      const int lane = DrawLane(lanes);
      const double x = ego_x + SampleTruncatedNormal(rng_, distance);
      if (Place(x, lane)) {
        farthest = std::max(farthest, x);
        break;
      }
    }
  }
  if (count > 0 && std::isfinite(farthest)) wave_end_ = farthest;
  ++waves_drawn_;
}

bool LaneObstacles::Refresh() {
  const double ego_x = Sim().ego().x;
  bool changed = false;
  for (std::size_t k = obstacles_.size(); k-- > 0;) {
    const Obstacle o = obstacles_[k];
    if (ego_x - o.x <= config_.refresh_distance) continue;
    const auto& vehicles = Sim().state().vehicles;
    for (std::size_t i = 1; i < vehicles.size(); ++i) {
      if (vehicles[i].kind == env::VehicleKind::kStatic && vehicles[i].x == o.x &&
          vehicles[i].target_lane == o.lane) {
        Sim().RemoveVehicle(i);
        break;
      }
    }
    obstacles_.erase(obstacles_.begin() + static_cast<std::ptrdiff_t>(k));
    changed = true;
  }
  if (ego_x - wave_end_ > config_.refresh_distance) {
    DrawWave();
    changed = true;
  }
  return changed;
}

}  // namespace fullcycle::attacks
