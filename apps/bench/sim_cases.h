// The simulator benchmark's cases and its random-action driver, shared by
// `fullcycle-bench sim` and fullcycle-libm-floor.
#pragma once

#include <string>
#include <vector>

#include "env/highway_env.h"

namespace fullcycle::apps {

struct SimCase {
  std::string name;
  env::HighwayConfig config;
  double target = 0.0;  // the speed target in policy steps per second (0: none)
};

inline std::vector<SimCase> SimCases() {
  env::HighwayConfig paper = env::PresetConfig("highway-v0");
  paper.lanes_count = 5;
  paper.vehicles_count = 19;
  paper.simulation_frequency = 10;
  paper.reward_speed_range = {20.0, 32.0};
  return {{"paper road (highway-v0, 5 lanes, 19 vehicles, 10 Hz)", paper, 100000.0},
          {"highway-v0 defaults (4 lanes, 50 vehicles, 15 Hz)", env::PresetConfig("highway-v0"),
           20000.0},
          {"highway-fast-v0 defaults (3 lanes, 20 vehicles, 5 Hz)",
           env::PresetConfig("highway-fast-v0")}};
}

// Runs `steps` policy steps of a reset simulator with uniform random actions drawn from
// `actions`, resetting (unseeded) at termination or truncation; returns the resets made.
inline int RunRandomActions(env::HighwayEnv& sim, long steps, env::NumpyRng& actions) {
  int resets = 0;
  for (long i = 0; i < steps; ++i) {
    const env::StepResult r = sim.Step(static_cast<int>(actions.Integers(env::kNumActions)));
    if (r.terminated || r.truncated) {
      sim.Reset(std::nullopt);
      ++resets;
    }
  }
  return resets;
}

}  // namespace fullcycle::apps
