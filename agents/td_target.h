// The TD target of DQN and Double DQN and the regression loss on Q(s, a), on plain arrays
// (B = batch rows, A = actions, row-major).
#pragma once

#include <cstdint>

#include "agents/agent_config.h"

namespace fullcycle::agents {

// What the target needs from one batch.
struct TargetInputs {
  const float* q_next_target = nullptr;  // B x A: Q_target(s', .)
  const float* q_next_online = nullptr;  // B x A: Q_online(s', .) for the double target, else null
  const float* rewards = nullptr;        // B
  const float* dones = nullptr;          // B, 1 = done
};

// y = r + gamma * (1 - done) * Q_target(s', a*), with a* = argmax Q_target(s') (DQN, when
// q_next_online is null) or argmax Q_online(s') (Double DQN); first maximum on ties.
// bootstrap_terminals drops the (1 - done) mask. Float arithmetic in the textbook's order.
void ComputeTdTargets(std::int64_t batch, std::int64_t num_actions, double gamma,
                      bool bootstrap_terminals, const TargetInputs& in, float* targets);

// Batch statistics of one regression step.
struct TdLossStats {
  double loss = 0.0;         // mean over the batch
  double q_mean = 0.0;       // mean Q(s, a)
  double target_mean = 0.0;  // mean y
  double td_abs_mean = 0.0;  // mean |y - Q(s, a)|
};

// Loss of Q(s, a) (gathered from q, B x A) against targets, and dLoss/dQ written into grad_q
// (B x A, zero except at the taken actions). mse: mean (q - y)^2; huber: PyTorch huber_loss.
TdLossStats TdLossAndGradient(LossKind loss, double huber_delta, std::int64_t batch,
                              std::int64_t num_actions, const float* q, const std::int64_t* actions,
                              const float* targets, float* grad_q);

// Index of the first maximum of values[0 .. n).
std::int64_t ArgMax(const float* values, std::int64_t n);

}  // namespace fullcycle::agents
