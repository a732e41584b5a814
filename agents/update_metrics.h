// The named statistics one learner update returns; they become CSV columns.
#pragma once

#include <array>
#include <string_view>

namespace fullcycle::agents {

struct UpdateMetrics {
  double loss = 0.0;            // batch-mean regression loss (Q units squared for mse)
  double q_mean = 0.0;          // mean Q_online(s, a) over the batch (Q units)
  double target_mean = 0.0;     // mean TD target y (Q units)
  double td_abs_mean = 0.0;     // mean |y - Q(s, a)| (Q units)
  double grad_norm = 0.0;       // global L2 norm of the gradient before clipping
  double target_updated = 0.0;  // 1 if the target network was synced before this step, else 0

  static constexpr std::array<std::string_view, 6> kNames = {
      "loss", "q_mean", "target_mean", "td_abs_mean", "grad_norm", "target_updated"};

  // The values in kNames order.
  std::array<double, 6> Values() const {
    return {loss, q_mean, target_mean, td_abs_mean, grad_norm, target_updated};
  }
};

}  // namespace fullcycle::agents
