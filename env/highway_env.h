// The native highway-env 1.12.1 `highway-v0` / `highway-fast-v0`: reset, step, observation,
// reward, termination and info, bit for bit (highway/SPEC.md).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "env/collision.h"
#include "env/config.h"
#include "env/dcheck.h"
#include "env/dynamics.h"
#include "env/idm.h"
#include "env/neighbours.h"
#include "env/numpy_rng.h"
#include "env/types.h"
#include "env/vehicle.h"

namespace fullcycle::env {

// Everything that changes during an episode. Copy it to save, assign it back to restore.
struct EnvState {
  std::vector<Vehicle> vehicles;  // road order: the ego first, then traffic in spawn order
  double time = 0.0;              // [s] advanced by 1 / policy_frequency per step
  std::int64_t sim_steps = 0;     // simulation frames since reset
  NumpyRng rng;                   // the env's np_random
  bool episode_started = false;   // a reset happened
};

class HighwayEnv : public Env {
 public:
  // Throws ConfigError if the config is invalid.
  explicit HighwayEnv(HighwayConfig config);

  ResetResult Reset(std::optional<std::uint64_t> seed) override;
  StepResult Step(int action) override;
  EnvSpec Spec() const override;
  std::unique_ptr<Env> Clone() const override { return std::make_unique<HighwayEnv>(*this); }
  HighwayEnv* highway() override { return this; }
  // The generator and whether an episode was started; the vehicles are drawn anew by Reset.
  void SaveCarriedState(StateWriter& out) const override;
  void LoadCarriedState(StateReader& in) override;

  const HighwayConfig& config() const { return config_; }
  const EnvState& state() const { return state_; }
  // Restores a state saved from this env (same config).
  void set_state(const EnvState& state) {
    state_ = state;
    caches_.Invalidate();
  }

  const Vehicle& ego() const { return state_.vehicles.front(); }
  // Whether a vehicle is on the road (on its closest lane, no margin).
  bool OnRoad(const Vehicle& vehicle) const;

  // Observation, reward terms and info of the current state (what reset/step report).
  std::vector<float> Observe() const;
  RewardTerms ComputeRewardTerms() const;
  double ComputeReward(const RewardTerms& terms) const;
  // The authors' reward (reward_function: reference) of a step that took `info.action` from a
  // state whose ego target lane was `target_lane_before`.
  double ComputeReferenceReward(const Info& info, int target_lane_before) const;

  // For decorators that put stationary vehicles on the road: appended to the road's list.
  void AddStaticVehicle(double x, int lane);
  // Removes the vehicle at `index` (not the ego), keeping the order of the others.
  void RemoveVehicle(std::size_t index);

 private:
  friend struct testing::DcheckAccess;

  void SpawnVehicles();
  // x of a vehicle created by create_random with this speed and spacing factor (draws jitter).
  double SpawnX(double speed, double spacing);
  void SimulateFrame(bool first_frame, int action);
  // The debug builds' checks of what SimulateFrame reuses against a recomputation: every
  // heading's cosine and sine, and each cache it holds valid.
  bool HeadingsMatch() const;
  bool LanesMatch() const;
  bool XOrderMatches() const;
  bool LaneIndexMatches() const;
  Info MakeInfo(int action) const;

  // What a frame computes and later frames reuse while it holds. SimulateFrame (and Reset, for
  // the lanes) sets the flags; Invalidate() is the one place that drops them: a reset, set_state
  // and every change of the vehicle list call it.
  struct FrameCaches {
    // Every moving vehicle's lane is the closest lane of its position.
    bool lanes_current = false;
    XOrder x_order;  // the vehicles sorted by (x, index), see SortByX
    // x_order is sorted for the current vehicles and positions (nothing moves after the
    // collision pass that sorts it).
    bool x_order_current = false;
    LaneIndex lane_index;  // the neighbour search's lane rows
    // lane_index holds the rows of the current vehicles, positions and lanes.
    bool lane_index_current = false;

    void Invalidate() { lanes_current = x_order_current = lane_index_current = false; }
  };

  HighwayConfig config_;
  Road road_;
  EgoParams ego_params_;
  EnvState state_;
  FrameCaches caches_;
  TrafficScratch traffic_;       // per-frame scratch of the traffic decisions
  CollisionScratch collisions_;  // per-frame scratch of the collision pass
};

}  // namespace fullcycle::env
