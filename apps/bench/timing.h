// Shared by the learner benchmarks: per-call timing in wall-clock and thread-CPU time, medians,
// and a replay buffer filled with random transitions.
#pragma once

#include <chrono>
#include <ctime>
#include <vector>

#include "agents/learner.h"
#include "apps/bench/median.h"
#include "env/numpy_rng.h"

namespace fullcycle::apps {

inline double ThreadCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

// Wall-clock and thread-CPU milliseconds per call of `body`.
struct Timing {
  double wall_ms;
  double cpu_ms;
};

template <typename F>
Timing MsPerCall(int calls, F&& body) {
  const double cpu_start = ThreadCpuMs();
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) body();
  const std::chrono::duration<double, std::milli> elapsed =
      std::chrono::steady_clock::now() - start;
  return {elapsed.count() / calls, (ThreadCpuMs() - cpu_start) / calls};
}

using Medians = Timing;

inline Medians MediansOf(const std::vector<Timing>& timings) {
  std::vector<double> wall;
  std::vector<double> cpu;
  for (const Timing& t : timings) {
    wall.push_back(t.wall_ms);
    cpu.push_back(t.cpu_ms);
  }
  return {Median(wall), Median(cpu)};
}

// Fills the learner's buffer to warm-up with random transitions in [-1, 1].
inline void FillReplayRandomly(agents::Learner& learner, env::NumpyRng& rng) {
  std::vector<float> obs(static_cast<std::size_t>(learner.obs_size()));
  std::vector<float> next_obs(obs.size());
  for (std::int64_t i = 0; i < learner.config().warmup; ++i) {
    for (auto& x : obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    for (auto& x : next_obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    learner.Observe({obs.data(), rng.Integers(learner.num_actions()),
                     static_cast<float>(rng.NextDouble()), next_obs.data(),
                     rng.NextDouble() < 0.05});
  }
}

}  // namespace fullcycle::apps
