// The DQN / Double DQN / Dueling DQN learner with the fused update.
#include "agents/learner.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "agents/flat_ops.h"
#include "agents/td_target.h"
#include "agents/weight_init.h"

namespace fullcycle::agents {
namespace {

constexpr double kClipEps = 1e-6;  // torch clip_grad_norm_: max_norm / (norm + 1e-6)

AgentConfig Validated(const AgentConfig& config) {
  Validate(config, "agent");
  return config;
}

}  // namespace

Learner::Learner(const AgentConfig& config, std::int64_t obs_size, std::int64_t num_actions,
                 std::uint64_t seed)
    : config_(Validated(config)),
      obs_size_(obs_size),
      num_actions_(num_actions),
      double_target_(UsesDoubleTarget(config.algorithm)),
      replay_(config.replay_capacity, obs_size, env::DeriveSeed(seed, kReplayStream)),
      epsilon_(config.epsilon),
      explore_rng_(env::DeriveSeed(seed, kExplorationStream)) {
  if (obs_size < 1 || num_actions < 1) {
    throw std::invalid_argument("Learner: obs_size and num_actions must be >= 1");
  }
  const QNetworkSpec spec = MakeQNetworkSpec(config_, obs_size, num_actions);
  online_ = MakeQNetwork(spec);
  target_ = MakeQNetwork(spec);
  env::NumpyRng init_rng(env::DeriveSeed(seed, kInitStream));
  InitializeWeights(*online_, config_.network, init_rng);
  CopyParameters(*online_, *target_);
  online_flat_ = std::make_unique<FlatParameters>(*online_);
  target_flat_ = std::make_unique<FlatParameters>(*target_);
  grads_ = online_flat_->ZerosLike();
  exp_avg_ = online_flat_->ZerosLike();
  exp_avg_sq_ = online_flat_->ZerosLike();

  const std::int64_t batch = config_.batch_size;
  online_kernels_ = std::make_unique<QNetworkKernels>(*online_, double_target_ ? 2 * batch : batch,
                                                      online_flat_.get(), grads_);
  target_kernels_ = std::make_unique<QNetworkKernels>(*target_, batch);
  batch_ = TensorBatch::Allocate(batch, obs_size);
  act_input_ = torch::zeros({1, obs_size}, torch::kFloat);
  act_grad_q_ = torch::zeros({1, num_actions}, torch::kFloat);
  act_grad_obs_ = torch::zeros({1, obs_size}, torch::kFloat);
  targets_ = torch::zeros({batch}, torch::kFloat);
  grad_q_ = torch::zeros({batch, num_actions}, torch::kFloat);
}

const float* Learner::QValuesOf(const float* obs) {
  torch::NoGradGuard no_grad;
  std::memcpy(act_input_.data_ptr<float>(), obs,
              sizeof(float) * static_cast<std::size_t>(obs_size_));
  return online_kernels_->Forward(act_input_).data_ptr<float>();
}

void Learner::ObservationGradient(const float* grad_q, float* grad_obs) {
  torch::NoGradGuard no_grad;
  std::memcpy(act_grad_q_.data_ptr<float>(), grad_q,
              sizeof(float) * static_cast<std::size_t>(num_actions_));
  online_kernels_->InputGradient(act_grad_q_, act_grad_obs_);
  std::memcpy(grad_obs, act_grad_obs_.data_ptr<float>(),
              sizeof(float) * static_cast<std::size_t>(obs_size_));
}

int Learner::GreedyAction(const float* obs) {
  return static_cast<int>(ArgMax(QValuesOf(obs), num_actions_));
}

int Learner::Act(const float* obs, bool explore) {
  if (explore && explore_rng_.NextDouble() < Epsilon()) {
    return static_cast<int>(explore_rng_.Integers(num_actions_));
  }
  return GreedyAction(obs);
}

void Learner::Observe(const Transition& transition) {
  replay_.Add(transition);
  ++env_steps_;
}

bool Learner::ReadyToLearn() const {
  return replay_.size() >= config_.warmup && updates_done_ < config_.updates;
}

UpdateMetrics Learner::Update() {
  if (replay_.size() < config_.batch_size) {
    throw std::logic_error("Learner::Update: the buffer holds fewer than batch_size transitions");
  }
  replay_.Sample(config_.batch_size, batch_.Out());
  return Learn();
}

UpdateMetrics Learner::UpdateOn(const TensorBatch& batch) {
  if (batch.size() != config_.batch_size || batch.states.size(1) != obs_size_) {
    throw std::invalid_argument("Learner::UpdateOn: batch shape differs from the config");
  }
  torch::NoGradGuard no_grad;
  batch_.states.copy_(batch.states);
  batch_.actions.copy_(batch.actions);
  batch_.rewards.copy_(batch.rewards);
  batch_.dones.copy_(batch.dones);
  return Learn();
}

void Learner::SyncTarget() {
  if (config_.target_update == TargetUpdateKind::kHard) {
    std::memcpy(target_flat_->data(), online_flat_->data(),
                sizeof(float) * static_cast<std::size_t>(online_flat_->numel()));
  } else {
    SoftUpdate(config_.tau, online_flat_->numel(), online_flat_->data(), target_flat_->data());
  }
}

UpdateMetrics Learner::Learn() {
  torch::NoGradGuard no_grad;
  UpdateMetrics metrics;
  // The authors check the period before counting, so the very first update syncs too.
  if (updates_done_ % config_.target_update_every == 0) {
    SyncTarget();
    metrics.target_updated = 1.0;
  }
  const std::int64_t batch = config_.batch_size;
  // Target first: the online weights are then still in cache for the backward pass.
  const torch::Tensor q_next_target = target_kernels_->Forward(batch_.next_obs());
  const torch::Tensor q_all =
      online_kernels_->Forward(double_target_ ? batch_.states : batch_.obs());

  const float* q = q_all.data_ptr<float>();
  TargetInputs inputs;
  inputs.q_next_target = q_next_target.data_ptr<float>();
  inputs.q_next_online = double_target_ ? q + batch * num_actions_ : nullptr;
  inputs.rewards = batch_.rewards.data_ptr<float>();
  inputs.dones = batch_.dones.data_ptr<float>();
  float* targets = targets_.data_ptr<float>();
  ComputeTdTargets(batch, num_actions_, config_.gamma, config_.bootstrap_terminals, inputs,
                   targets);
  const TdLossStats stats = TdLossAndGradient(
      config_.loss, config_.huber_delta, batch, num_actions_, q,
      batch_.actions.data_ptr<std::int64_t>(), targets, grad_q_.data_ptr<float>());
  const double grad_norm = StepOptimizer();
  ++updates_done_;

  metrics.loss = stats.loss;
  metrics.q_mean = stats.q_mean;
  metrics.target_mean = stats.target_mean;
  metrics.td_abs_mean = stats.td_abs_mean;
  metrics.grad_norm = grad_norm;
  return metrics;
}

double Learner::StepOptimizer() {
  const std::int64_t step = updates_done_ + 1;
  if (config_.max_grad_norm <= 0.0) {
    // Fused: Adam runs on each gradient vector as it is computed; grads_ is not used.
    const FusedAdam adam{
        MakeAdamStepScalars(config_.lr, kAdamBeta1, kAdamBeta2, kAdamEps, step, 1.0f),
        online_flat_->data(), exp_avg_.data_ptr<float>(), exp_avg_sq_.data_ptr<float>()};
    return std::sqrt(online_kernels_->Backward(grad_q_, adam));
  }
  // Clipping needs the global norm before any step: the full gradient first.
  online_kernels_->Backward(grad_q_);
  const std::int64_t n = online_flat_->numel();
  float* grads = grads_.data_ptr<float>();
  const double grad_norm = std::sqrt(SquaredNorm(n, grads));
  const auto grad_scale =
      static_cast<float>(std::min(1.0, config_.max_grad_norm / (grad_norm + kClipEps)));
  (void)FusedAdamStep(
      MakeAdamStepScalars(config_.lr, kAdamBeta1, kAdamBeta2, kAdamEps, step, grad_scale), n,
      online_flat_->data(), grads, exp_avg_.data_ptr<float>(), exp_avg_sq_.data_ptr<float>());
  return grad_norm;
}

torch::Tensor Learner::QValues(const torch::Tensor& obs_batch) {
  return online_->forward(obs_batch);
}

void Learner::RestoreCounters(std::int64_t updates_done, std::int64_t env_steps) {
  if (updates_done < 0 || env_steps < 0) {
    throw std::invalid_argument("Learner::RestoreCounters: counters must be >= 0");
  }
  updates_done_ = updates_done;
  env_steps_ = env_steps;
}

}  // namespace fullcycle::agents
