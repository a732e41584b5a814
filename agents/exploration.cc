// Epsilon-greedy schedules: constant, linear and exponential decay over env steps.
#include "agents/exploration.h"

#include <algorithm>
#include <cmath>

namespace fullcycle::agents {

double EpsilonSchedule::Value(std::int64_t step) const {
  const double t = static_cast<double>(std::max<std::int64_t>(step, 0));
  const double horizon = static_cast<double>(config_.decay_steps);
  switch (config_.schedule) {
    case EpsilonScheduleKind::kConstant:
      return config_.start;
    case EpsilonScheduleKind::kLinear: {
      const double fraction = std::min(t / horizon, 1.0);
      return config_.start + (config_.end - config_.start) * fraction;
    }
    case EpsilonScheduleKind::kExponential:
      return config_.end + (config_.start - config_.end) * std::exp(-t / horizon);
  }
  return config_.start;
}

}  // namespace fullcycle::agents
