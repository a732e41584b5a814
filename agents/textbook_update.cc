// The textbook LibTorch update: autograd, torch::optim::Adam, separate forward passes.
#include "agents/textbook_update.h"

#include <torch/nn/functional/loss.h>
#include <torch/nn/utils/clip_grad.h>

#include <cmath>
#include <tuple>

namespace fullcycle::agents {

TextbookLearner::TextbookLearner(const AgentConfig& config, const QNetworkImpl& online,
                                 const QNetworkImpl& target)
    : config_(config) {
  const QNetworkSpec spec = MakeQNetworkSpec(config, online.obs_size(), online.num_actions());
  online_ = MakeQNetwork(spec);
  target_ = MakeQNetwork(spec);
  CopyParameters(online, *online_);
  CopyParameters(target, *target_);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      online_->parameters(), torch::optim::AdamOptions(config.lr)
                                 .betas(std::make_tuple(kAdamBeta1, kAdamBeta2))
                                 .eps(kAdamEps));
}

void TextbookLearner::SyncTarget() {
  torch::NoGradGuard no_grad;
  const auto source = online_->parameters();
  auto destination = target_->parameters();
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (config_.target_update == TargetUpdateKind::kHard) {
      destination[i].copy_(source[i]);
    } else {
      destination[i].copy_(config_.tau * source[i] + (1.0 - config_.tau) * destination[i]);
    }
  }
}

UpdateMetrics TextbookLearner::UpdateOn(const TensorBatch& batch) {
  UpdateMetrics metrics;
  if (updates_done_ % config_.target_update_every == 0) {
    SyncTarget();
    metrics.target_updated = 1.0;
  }
  const torch::Tensor q =
      online_->forward(batch.obs()).gather(1, batch.actions.unsqueeze(1)).squeeze(1);
  torch::Tensor y;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor q_next_target = target_->forward(batch.next_obs());
    torch::Tensor next_value;
    if (UsesDoubleTarget(config_.algorithm)) {
      const torch::Tensor next_action = online_->forward(batch.next_obs()).argmax(1, true);
      next_value = q_next_target.gather(1, next_action).squeeze(1);
    } else {
      next_value = std::get<0>(q_next_target.max(1));
    }
    y = config_.bootstrap_terminals
            ? batch.rewards + config_.gamma * next_value
            : batch.rewards + config_.gamma * (1.0 - batch.dones) * next_value;
  }
  namespace F = torch::nn::functional;
  const torch::Tensor loss =
      config_.loss == LossKind::kMse
          ? F::mse_loss(q, y)
          : F::huber_loss(q, y, F::HuberLossFuncOptions().delta(config_.huber_delta));
  optimizer_->zero_grad();
  loss.backward();

  double squared = 0.0;
  for (const auto& param : online_->parameters()) {
    const double norm = param.grad().norm().item<double>();
    squared += norm * norm;
  }
  metrics.grad_norm = std::sqrt(squared);
  if (config_.max_grad_norm > 0.0) {
    torch::nn::utils::clip_grad_norm_(online_->parameters(), config_.max_grad_norm);
  }
  optimizer_->step();
  ++updates_done_;

  torch::NoGradGuard no_grad;
  metrics.loss = loss.item<double>();
  metrics.q_mean = q.mean().item<double>();
  metrics.target_mean = y.mean().item<double>();
  metrics.td_abs_mean = (y - q).abs().mean().item<double>();
  return metrics;
}

}  // namespace fullcycle::agents
