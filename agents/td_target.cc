// The TD target of DQN and Double DQN and the regression loss on Q(s, a).
#include "agents/td_target.h"

#include <algorithm>
#include <cmath>

namespace fullcycle::agents {

std::int64_t ArgMax(const float* values, std::int64_t n) {
  std::int64_t best = 0;
  for (std::int64_t i = 1; i < n; ++i) {
    if (values[i] > values[best]) best = i;
  }
  return best;
}

void ComputeTdTargets(std::int64_t batch, std::int64_t num_actions, double gamma,
                      bool bootstrap_terminals, const TargetInputs& in, float* targets) {
  const auto gamma_f = static_cast<float>(gamma);
  for (std::int64_t i = 0; i < batch; ++i) {
    const float* q_target = in.q_next_target + i * num_actions;
    const float* q_select =
        in.q_next_online != nullptr ? in.q_next_online + i * num_actions : q_target;
    const float next_value = q_target[ArgMax(q_select, num_actions)];
    const float discount = bootstrap_terminals ? gamma_f : gamma_f * (1.0f - in.dones[i]);
    targets[i] = in.rewards[i] + discount * next_value;
  }
}

TdLossStats TdLossAndGradient(LossKind loss, double huber_delta, std::int64_t batch,
                              std::int64_t num_actions, const float* q, const std::int64_t* actions,
                              const float* targets, float* grad_q) {
  std::fill_n(grad_q, batch * num_actions, 0.0f);
  const auto norm = static_cast<float>(loss == LossKind::kMse ? 2.0 / static_cast<double>(batch)
                                                              : 1.0 / static_cast<double>(batch));
  const auto delta = static_cast<float>(huber_delta);
  TdLossStats stats;
  for (std::int64_t i = 0; i < batch; ++i) {
    const std::int64_t index = i * num_actions + actions[i];
    const float diff = q[index] - targets[i];
    const double d = diff;
    if (loss == LossKind::kMse) {
      stats.loss += d * d;
      grad_q[index] = norm * diff;
    } else {
      const double abs_d = std::abs(d);
      stats.loss += abs_d < huber_delta ? 0.5 * d * d : huber_delta * (abs_d - 0.5 * huber_delta);
      grad_q[index] = diff < -delta ? -norm * delta : (diff > delta ? norm * delta : norm * diff);
    }
    stats.q_mean += q[index];
    stats.target_mean += targets[i];
    stats.td_abs_mean += std::abs(d);
  }
  const auto n = static_cast<double>(batch);
  stats.loss /= n;
  stats.q_mean /= n;
  stats.target_mean /= n;
  stats.td_abs_mean /= n;
  return stats;
}

}  // namespace fullcycle::agents
