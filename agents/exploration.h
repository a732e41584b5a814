// Epsilon-greedy schedules: constant, linear and exponential decay over env steps.
#pragma once

#include <cstdint>

#include "agents/agent_config.h"

namespace fullcycle::agents {

// Epsilon as a pure function of the number of env steps taken so far.
class EpsilonSchedule {
 public:
  explicit EpsilonSchedule(const ExplorationConfig& config) : config_(config) {}

  // constant: start. linear: start -> end over decay_steps, then end.
  // exponential: end + (start - end) * exp(-step / decay_steps).
  double Value(std::int64_t step) const;

 private:
  ExplorationConfig config_;
};

}  // namespace fullcycle::agents
