// The DQN / Double DQN / Dueling DQN learner: epsilon-greedy acting, replay, and the fused update
// (one flat parameter buffer, one forward over [s; s'], hand-written backward, fused Adam).
#pragma once

#include <torch/nn/module.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "agents/agent_config.h"
#include "agents/exploration.h"
#include "agents/flat_parameters.h"
#include "agents/q_kernels.h"
#include "agents/q_network.h"
#include "agents/replay_buffer.h"
#include "agents/tensor_batch.h"
#include "agents/update_metrics.h"
#include "env/numpy_rng.h"

namespace fullcycle::agents {

class Learner {
 public:
  // Validates `config` (throws std::invalid_argument naming "agent.<key>") and builds both
  // networks, initialised from env::DeriveSeed(seed, kInitStream); the target starts as a copy.
  // Replay and exploration draw from their own streams of `seed`.
  Learner(const AgentConfig& config, std::int64_t obs_size, std::int64_t num_actions,
          std::uint64_t seed);

  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Epsilon-greedy on obs (obs_size floats, row-major) when explore, else greedy. The greedy
  // action is the first argmax of Q_online(obs), computed without autograd.
  int Act(const float* obs, bool explore);
  int GreedyAction(const float* obs);

  // Stores one env step's transition and counts the step.
  void Observe(const Transition& transition);

  // True once the buffer holds `warmup` transitions, until `updates` updates are done.
  bool ReadyToLearn() const;

  // One gradient step on a batch sampled from the buffer (the runner calls it while
  // ReadyToLearn(); it needs at least batch_size transitions).
  UpdateMetrics Update();
  // One gradient step on the given batch (same schedule and counters as Update).
  UpdateMetrics UpdateOn(const TensorBatch& batch);

  // Epsilon at the current env step.
  double Epsilon() const { return epsilon_.Value(env_steps_); }

  // Q_online(obs_batch) [B, num_actions] through the module, with autograd: differentiable with
  // respect to obs_batch (use torch::autograd::grad to leave parameter gradients untouched).
  torch::Tensor QValues(const torch::Tensor& obs_batch);

  // The same for one observation by the fused kernels, without autograd: Q_online(obs)
  // (num_actions floats, valid until the next call on this learner), then, for that observation,
  // dLoss/dobs (obs_size floats) given dLoss/dQ. Neither touches the parameters or their
  // gradients; ObservationGradient needs the QValuesOf call just before it.
  const float* QValuesOf(const float* obs);
  void ObservationGradient(const float* grad_q, float* grad_obs);

  std::int64_t updates_done() const { return updates_done_; }
  std::int64_t env_steps() const { return env_steps_; }
  const AgentConfig& config() const { return config_; }
  std::int64_t obs_size() const { return obs_size_; }
  std::int64_t num_actions() const { return num_actions_; }

  QNetworkImpl& online() { return *online_; }
  const QNetworkImpl& online() const { return *online_; }
  QNetworkImpl& target() { return *target_; }
  const QNetworkImpl& target() const { return *target_; }
  ReplayBuffer& replay() { return replay_; }
  const ReplayBuffer& replay() const { return replay_; }
  env::NumpyRng& exploration_rng() { return explore_rng_; }
  const env::NumpyRng& exploration_rng() const { return explore_rng_; }

  // Flat 1-D buffers (the checkpointed state): parameters, Adam's first and second moments.
  const torch::Tensor& online_values() const { return online_flat_->values(); }
  const torch::Tensor& target_values() const { return target_flat_->values(); }
  const torch::Tensor& exp_avg() const { return exp_avg_; }
  const torch::Tensor& exp_avg_sq() const { return exp_avg_sq_; }
  // Sets the counters (the Adam step count equals updates_done).
  void RestoreCounters(std::int64_t updates_done, std::int64_t env_steps);

 private:
  UpdateMetrics Learn();
  void SyncTarget();
  // Backward pass and Adam step; returns the gradient norm before clipping.
  double StepOptimizer();

  AgentConfig config_;
  std::int64_t obs_size_;
  std::int64_t num_actions_;
  bool double_target_;
  std::shared_ptr<QNetworkImpl> online_;
  std::shared_ptr<QNetworkImpl> target_;
  std::unique_ptr<FlatParameters> online_flat_;
  std::unique_ptr<FlatParameters> target_flat_;
  torch::Tensor grads_;       // flat, online layout
  torch::Tensor exp_avg_;     // flat Adam m
  torch::Tensor exp_avg_sq_;  // flat Adam v
  std::unique_ptr<QNetworkKernels> online_kernels_;
  std::unique_ptr<QNetworkKernels> target_kernels_;
  ReplayBuffer replay_;
  EpsilonSchedule epsilon_;
  env::NumpyRng explore_rng_;
  TensorBatch batch_;
  torch::Tensor act_input_;     // [1, obs_size]
  torch::Tensor act_grad_q_;    // [1, num_actions]
  torch::Tensor act_grad_obs_;  // [1, obs_size]
  torch::Tensor targets_;       // [B]
  torch::Tensor grad_q_;        // [B, num_actions]
  std::int64_t updates_done_ = 0;
  std::int64_t env_steps_ = 0;
};

}  // namespace fullcycle::agents
