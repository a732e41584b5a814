// The textbook LibTorch update of the same math as Learner: nn modules with autograd,
// torch::optim::Adam, separate forward passes for Q(s), Q_target(s') and Q_online(s'), torch's
// losses and clip_grad_norm_. The benchmark's baseline and the equivalence tests' reference.
#pragma once

#include <torch/nn/module.h>
#include <torch/optim/adam.h>

#include <cstdint>
#include <memory>

#include "agents/agent_config.h"
#include "agents/q_network.h"
#include "agents/tensor_batch.h"
#include "agents/update_metrics.h"

namespace fullcycle::agents {

class TextbookLearner {
 public:
  // Own copies of `online` and `target` (same spec as `config` implies), fresh Adam state.
  TextbookLearner(const AgentConfig& config, const QNetworkImpl& online,
                  const QNetworkImpl& target);

  // One update on `batch`, with the Learner's schedule (target sync checked before counting).
  UpdateMetrics UpdateOn(const TensorBatch& batch);

  QNetworkImpl& online() { return *online_; }
  QNetworkImpl& target() { return *target_; }
  std::int64_t updates_done() const { return updates_done_; }

 private:
  void SyncTarget();

  AgentConfig config_;
  std::shared_ptr<QNetworkImpl> online_;
  std::shared_ptr<QNetworkImpl> target_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::int64_t updates_done_ = 0;
};

}  // namespace fullcycle::agents
