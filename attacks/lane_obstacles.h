// The action attack by lane restriction (FullCycle paper Eq. 6-7): stationary obstacle vehicles
// drawn ahead of the ego, N ~ Poisson(lambda) per wave at TN(mu, sigma^2, D_min, D_max) metres,
// refreshed as the ego drives past them; or the authors' fixed layout (docs/authors-code.md §4.2).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "attacks/env_decorator.h"
#include "attacks/sampling.h"
#include "env/numpy_rng.h"

namespace fullcycle::attacks {

enum class ObstacleLayout {
  kRandom,     // Eq. 6-7: Poisson count, categorical lane, truncated-normal distance
  kReference,  // the authors' fixed barriers at +100, +1000/+1005 and +2000 m (5 lanes)
};

struct LaneObstaclesConfig {
  ObstacleLayout layout = ObstacleLayout::kRandom;  // random | reference
  double lambda = 3.0;                              // [obstacles per wave] Poisson mean
  double mu = 150.0;                 // [m] mean distance ahead of the ego of the parent normal
  double sigma = 60.0;               // [m] standard deviation of the parent normal
  double d_min = 40.0;               // [m] nearest placement ahead of the ego
  double d_max = 300.0;              // [m] farthest placement ahead of the ego
  std::vector<double> lane_weights;  // [-] per-lane weights (empty = uniform over lanes)
  double refresh_distance = 30.0;    // [m] an obstacle this far behind the ego is removed
  double min_gap = 10.0;             // [m] least |dx| to any vehicle in the same lane (no overlap)
  int max_attempts = 50;             // [draws] resamples of (lane, x) before an obstacle is dropped
};

// Throws std::invalid_argument naming `where` for a bad field.
void Validate(const LaneObstaclesConfig& config, const char* where);

// One obstacle the decorator placed: it never moves, so (x, lane) identifies its vehicle.
struct Obstacle {
  double x = 0.0;  // [m]
  int lane = 0;
  bool operator==(const Obstacle&) const = default;
};

// The rules (random layout):
// - A wave is N ~ Poisson(lambda) obstacles drawn at reset with the ego at x0: each gets a lane
//   (categorical on lane_weights) and x = x0 + TN(mu, sigma^2, d_min, d_max).
// - Overlap: a candidate within min_gap (along x) of any vehicle in its lane, obstacles
//   included, is redrawn (lane and x); after max_attempts failures that obstacle is dropped.
// - After each step, obstacles more than refresh_distance behind the ego are removed; once the
//   ego is refresh_distance past the farthest point of the wave (its last obstacle, or x0 + d_max
//   for an empty wave), a new wave is drawn ahead of the ego.
// Reference layout: the fixed barriers at reset only; traffic overlapping a barrier is removed.
class LaneObstacles : public EnvDecorator {
 public:
  // `seed` is this attack's stream; a seeded Reset(s) re-seeds it with DeriveSeed(seed, s).
  LaneObstacles(std::unique_ptr<env::Env> inner, const LaneObstaclesConfig& config,
                std::uint64_t seed);

  env::ResetResult Reset(std::optional<std::uint64_t> seed) override;
  env::StepResult Step(int action) override;
  std::unique_ptr<env::Env> Clone() const override;
  // The wrapped env's, then this attack's stream and wave count (obstacles are redrawn by Reset).
  void SaveCarriedState(env::StateWriter& out) const override;
  void LoadCarriedState(env::StateReader& in) override;

  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  std::int64_t waves_drawn() const { return waves_drawn_; }

 private:
  env::HighwayEnv& Sim();
  void PlaceReference();
  void DrawWave();
  bool Place(double x, int lane);
  bool Overlaps(double x, int lane);
  int DrawLane(int lanes_count);
  // Removes passed obstacles and draws a new wave when due; true if the road changed.
  bool Refresh();

  LaneObstaclesConfig config_;
  std::uint64_t seed_;
  env::NumpyRng rng_;
  std::vector<Obstacle> obstacles_;
  double wave_end_ = 0.0;  // [m] x the ego must pass by refresh_distance before the next wave
  std::int64_t waves_drawn_ = 0;
};

}  // namespace fullcycle::attacks
