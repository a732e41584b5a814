// `fullcycle-bench sim`: single-thread policy steps per second, random actions with resets, on
// the paper's road and on highway-v0 defaults (issue 2 section 5).
#include "apps/bench/sim_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/bench/median.h"
#include "env/highway_env.h"

namespace fullcycle::apps {
namespace {

struct SimCase {
  std::string name;
  env::HighwayConfig config;
};

std::vector<SimCase> Cases() {
  env::HighwayConfig paper = env::PresetConfig("highway-v0");
  paper.lanes_count = 5;
  paper.vehicles_count = 19;
  paper.simulation_frequency = 10;
  paper.reward_speed_range = {20.0, 32.0};
  return {{"paper road (highway-v0, 5 lanes, 19 vehicles, 10 Hz)", paper},
          {"highway-v0 defaults (4 lanes, 50 vehicles, 15 Hz)", env::PresetConfig("highway-v0")},
          {"highway-fast-v0 defaults (3 lanes, 20 vehicles, 5 Hz)",
           env::PresetConfig("highway-fast-v0")}};
}

struct Trial {
  double steps_per_second;
  int episodes;
};

// Runs `steps` random-action policy steps, resetting at termination or truncation.
Trial Run(const env::HighwayConfig& config, long steps, std::uint64_t seed) {
  env::HighwayEnv sim(config);
  env::NumpyRng actions(seed + 1000);
  sim.Reset(seed);
  int episodes = 1;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    const env::StepResult r = sim.Step(static_cast<int>(actions.Integers(env::kNumActions)));
    if (r.terminated || r.truncated) {
      sim.Reset(std::nullopt);
      ++episodes;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {static_cast<double>(steps) / seconds, episodes};
}

}  // namespace

void AddSimBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sim",
      "Policy steps per second of the native highway model (one thread, random actions, "
      "resets included); prints the median over trials");
  static long steps = 20000;
  static int trials = 5;
  cmd->add_option("--steps", steps, "Policy steps per trial")->check(CLI::PositiveNumber);
  cmd->add_option("--trials", trials, "Trials per case (median reported)")
      ->check(CLI::PositiveNumber);
  cmd->callback([] {
    std::printf("%-58s %14s %10s\n", "case", "steps/s", "episodes");
    for (const SimCase& c : Cases()) {
      std::vector<double> rates;
      int episodes = 0;
      for (int t = 0; t < trials; ++t) {
        const Trial trial = Run(c.config, steps, static_cast<std::uint64_t>(t));
        rates.push_back(trial.steps_per_second);
        episodes += trial.episodes;
      }
      std::printf("%-58s %14.0f %10d\n", c.name.c_str(), Median(rates), episodes);
    }
  });
}

}  // namespace fullcycle::apps
