// `fullcycle-bench loop`: two runs of a config, of U and U + N updates; their wall-time
// difference over N is the time of one iteration with set-up and warm-up cancelled.
#include "apps/bench/loop_bench.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/bench/host.h"
#include "apps/bench/timing.h"
#include "apps/cli_checks.h"
#include "env/highway_env.h"
#include "lib/config_lookup.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"

namespace fullcycle::apps {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kBaseUpdates = 200;  // the shorter run: past warm-up, set-up amortised
constexpr int kUpdateCalls = 200;           // updates timed alone
constexpr double kPaperUpdates = 200000.0;  // the paper's budget, for the projection

struct LoopOptions {
  std::vector<std::string> configs = {"dqn_none.yaml", "dqn_fullcycle.yaml"};
  std::int64_t updates = 3000;
};

// Wall-clock and thread-CPU milliseconds of a quiet run of `updates` updates into `dir` (no
// checkpoints).
Timing RunMs(lib::ExperimentConfig config, std::int64_t updates, const fs::path& dir) {
  config.agent.updates = updates;
  config.run.checkpoint_every = 0;
  config.run.checkpoint_minutes = 0.0;
  lib::RunOptions options;
  options.out_dir = dir;
  options.force = true;
  options.quiet = true;
  return MsPerCall(1, [&] { lib::RunTraining(config, options); });
}

// Milliseconds of the config's update alone, on a buffer of random transitions.
Timing UpdateMs(const lib::ExperimentConfig& config) {
  const env::EnvSpec spec = env::HighwayEnv(config.env.config).Spec();
  agents::Learner learner(config.agent, spec.ObsSize(), spec.num_actions, config.seed);
  env::NumpyRng rng(config.seed);
  FillReplayRandomly(learner, rng);
  learner.Update();
  return MsPerCall(kUpdateCalls, [&] { learner.Update(); });
}

void RunAll(const LoopOptions& options) {
  const fs::path scratch =
      fs::temp_directory_path() / ("fullcycle-bench-loop-" + std::to_string(getpid()));
  std::printf("CPU: %s\n", CpuDescription().c_str());
  std::printf(
      "loop bench: runs of %lld and %lld updates per config, one thread; ms, thread CPU time "
      "(wall clock in brackets)\n",
      static_cast<long long>(kBaseUpdates), static_cast<long long>(kBaseUpdates + options.updates));
  std::printf("%-24s %22s %22s %8s %22s\n", "config", "iteration ms", "update ms", "ratio",
              "200,000 updates (min)");
  const auto extra = static_cast<double>(options.updates);
  for (const std::string& name : options.configs) {
    const lib::FoundConfig found = lib::FindConfig(name, lib::ExecutablePath(nullptr));
    if (!found.notice.empty()) std::fprintf(stderr, "%s\n", found.notice.c_str());
    const lib::ExperimentConfig config = lib::LoadExperimentConfig(found.path);
    const Timing short_run = RunMs(config, kBaseUpdates, scratch / "short");
    const Timing long_run = RunMs(config, kBaseUpdates + options.updates, scratch / "long");
    const Timing iteration{(long_run.wall_ms - short_run.wall_ms) / extra,
                           (long_run.cpu_ms - short_run.cpu_ms) / extra};
    const Timing update = UpdateMs(config);
    std::printf("%-24s %9.3f [%10.3f] %9.3f [%10.3f] %7.2fx %22.1f\n", name.c_str(),
                iteration.cpu_ms, iteration.wall_ms, update.cpu_ms, update.wall_ms,
                iteration.cpu_ms / update.cpu_ms, iteration.cpu_ms * kPaperUpdates / 60e3);
    std::fflush(stdout);
  }
  fs::remove_all(scratch);
}

}  // namespace

void AddLoopBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "loop",
      "Milliseconds per whole training iteration (env step, attacks, action, store, sample, "
      "update) of shipped configs, from two runs of different length, against the update "
      "alone; and the projected time of the paper's 200,000 updates");
  static LoopOptions options;
  cmd->add_option("--config", options.configs, "Configs to time (shipped names or paths)")
      ->capture_default_str();
  cmd->add_option("--updates", options.updates,
                  "Extra updates of the longer run (the timed difference)")
      ->check(PositiveInteger())
      ->capture_default_str();
  cmd->callback([] { RunAll(options); });
}

}  // namespace fullcycle::apps
