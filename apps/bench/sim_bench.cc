// `fullcycle-bench sim`: single-thread policy steps per second, random actions with resets, on
// the paper's road and on highway-v0 defaults.
#include "apps/bench/sim_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/bench/host.h"
#include "apps/bench/median.h"
#include "apps/bench/sim_cases.h"
#include "apps/cli_checks.h"
#include "env/certified_pow.h"

namespace fullcycle::apps {
namespace {

struct Trial {
  double steps_per_second;
  int episodes;
};

// Times `steps` random-action policy steps after a seeded reset.
Trial Run(const env::HighwayConfig& config, long steps, std::uint64_t seed) {
  env::HighwayEnv sim(config);
  env::NumpyRng actions(seed + 1000);
  sim.Reset(seed);
  const auto start = std::chrono::steady_clock::now();
  const int resets = RunRandomActions(sim, steps, actions);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {static_cast<double>(steps) / seconds, 1 + resets};
}

}  // namespace

void AddSimBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sim",
      "Policy steps per second of the native highway model (one thread, random actions, "
      "resets included); prints the CPU, the median and the best over trials (on a shared "
      "machine load only slows a trial down, so the best is the steadiest figure of the "
      "code) and whether the median meets the speed target (100,000 on the paper road, "
      "20,000 on highway-v0 defaults)");
  static long steps = 20000;
  static int trials = 5;
  cmd->add_option("--steps", steps, "Policy steps per trial")->check(PositiveInteger());
  cmd->add_option("--trials", trials, "Trials per case (median reported)")
      ->check(PositiveInteger());
  cmd->callback([] {
    std::printf("CPU: %s\n", CpuDescription().c_str());
    std::printf("IDM pow kernel: %s (FULLCYCLE_POW_KERNEL=avx512|avx2|none selects one)\n",
                env::PowPathName(env::AutoPowPath()));
    std::printf("%-58s %14s %12s %10s  %s\n", "case", "median/s", "best/s", "episodes",
                "target (median)");
    for (const SimCase& c : SimCases()) {
      std::vector<double> rates;
      int episodes = 0;
      for (int t = 0; t < trials; ++t) {
        const Trial trial = Run(c.config, steps, static_cast<std::uint64_t>(t));
        rates.push_back(trial.steps_per_second);
        episodes += trial.episodes;
      }
      const double median = Median(rates);
      const std::string target = c.target > 0.0 ? std::to_string(static_cast<long>(c.target)) +
                                                      (median >= c.target ? " met" : " not met")
                                                : "-";
      std::printf("%-58s %14.0f %12.0f %10d  %s\n", c.name.c_str(), median,
                  *std::max_element(rates.begin(), rates.end()), episodes, target.c_str());
    }
  });
}

}  // namespace fullcycle::apps
