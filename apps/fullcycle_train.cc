// fullcycle-train: trains one agent from a YAML config and writes the five metrics to CSV.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli_checks.h"
#include "lib/compute_setup.h"
#include "lib/config_keys.h"
#include "lib/config_lookup.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"
#include "lib/stop_signal.h"

namespace {

using fullcycle::apps::kExitBadInput;
constexpr int kExitFailure = 1;
// Stopped by SIGINT or SIGTERM after a checkpoint: run the same command again to resume
// (EX_TEMPFAIL of sysexits.h, "try again later").
constexpr int kExitInterrupted = 75;

constexpr const char* kDescription =
    "Train a DQN / Double DQN / Dueling DQN agent on the native highway-v0 and write the\n"
    "FullCycle metrics (ALP, FSE, ASP, RR, SR). Outputs in the run directory: config.yaml\n"
    "(resolved), episodes.csv, summary.csv, train.log, model.pt and checkpoints/.\n"
    "Running the same command again on an unfinished run resumes it from its newest\n"
    "checkpoint, with the same results as if it had never stopped. SIGINT or SIGTERM: the\n"
    "episode in progress is finished, a checkpoint written, exit 75; a second one stops at\n"
    "once. Exit status: 0 finished, 1 failed (e.g. diverged; see failed.txt), 2 bad input\n"
    "(flag, config, or a run directory that holds another run), 75 interrupted.";

// The command line's values.
struct TrainFlags {
  std::string config_name;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;  // given: overrides the config's seed
  std::string out;
  bool force = false;
  bool quiet = false;
  bool list_keys = false;
  bool list_configs = false;
  std::int64_t record_every = 0;
};

void DefineFlags(CLI::App& app, TrainFlags& flags) {
  app.add_option("-c,--config", flags.config_name,
                 "YAML config to train (required unless listing): a path, or a name among the "
                 "shipped configs, e.g. dqn_fullcycle.yaml (the paper's FullCycle DQN); looked up "
                 "in $FULLCYCLE_CONFIG_PATH, then ../share/fullcycle/configs beside the binary");
  app.add_flag("--list-configs", flags.list_configs,
               "Print the shipped configs --config takes by name, each with its description, and "
               "exit");
  app.add_flag("--list-keys", flags.list_keys,
               "Print every config key with its type, default, allowed values and meaning "
               "(Markdown tables, as in docs/configuration.md), and exit");
  app.add_option("--set", flags.overrides,
                 "Override a config key, e.g. --set agent.lr=5e-4 --set env.vehicles_count=30 "
                 "(repeatable; the value is YAML)");
  flags.seed_option =
      app.add_option("--seed", flags.seed, "Run seed (overrides the config's seed)");
  app.add_option("--out", flags.out, "Run directory (default: runs/<config name>-<seed>)");
  app.add_flag("--force", flags.force,
               "Start over in the run directory, deleting the finished or unfinished run there");
  app.add_flag("-q,--quiet", flags.quiet, "No progress line on stderr");
  app.add_option("--record-every", flags.record_every,
                 "Record every N-th episode (0, N, 2N, ...) as a trajectory file with the agent's "
                 "decisions in <run dir>/recordings/ for fullcycle-view (0: none)")
      ->default_val(0)
      ->check(CLI::Range(std::int64_t{0}, std::numeric_limits<std::int64_t>::max()));
}

// --list-configs: each shipped config's name and first comment line, in two columns.
int PrintShippedConfigs(const std::filesystem::path& exe) {
  try {
    const auto configs = fullcycle::lib::ListConfigs(fullcycle::lib::ShippedConfigDir(exe));
    std::size_t width = 0;
    for (const auto& config : configs) width = std::max(width, config.name.size());
    for (const auto& config : configs) {
      std::printf("%-*s  %s\n", static_cast<int>(width), config.name.c_str(),
                  config.description.c_str());
    }
  } catch (const fullcycle::lib::ConfigError& error) {
    std::fprintf(stderr, "fullcycle-train: %s\n", error.what());
    return kExitBadInput;
  }
  return 0;
}

// The listings (--list-keys, --list-configs) and a missing --config: the exit code, or nullopt
// to go on training.
std::optional<int> ListOrRequireConfig(const TrainFlags& flags, const std::filesystem::path& exe) {
  if (flags.list_keys) {
    std::fputs(fullcycle::lib::ConfigKeysMarkdown().c_str(), stdout);
    return 0;
  }
  if (flags.list_configs) return PrintShippedConfigs(exe);
  if (flags.config_name.empty()) {
    std::fprintf(stderr, "fullcycle-train: --config is required (see --help)\n");
    return kExitBadInput;
  }
  return std::nullopt;
}

// The config with the overrides and the seed; nullopt (reported) when it is bad.
std::optional<fullcycle::lib::ExperimentConfig> LoadConfig(const TrainFlags& flags,
                                                           const std::filesystem::path& exe) {
  try {
    const auto found = fullcycle::lib::FindConfig(flags.config_name, exe);
    if (!found.notice.empty()) {
      std::fprintf(stderr, "fullcycle-train: note: %s\n", found.notice.c_str());
    }
    auto config = fullcycle::lib::LoadExperimentConfig(found.path, flags.overrides);
    if (*flags.seed_option) config.seed = flags.seed;
    return config;
  } catch (const fullcycle::lib::ConfigError& error) {
    std::fprintf(stderr, "fullcycle-train: %s\n", error.what());
    return std::nullopt;
  }
}

fullcycle::lib::RunOptions MakeRunOptions(const TrainFlags& flags,
                                          const fullcycle::lib::ExperimentConfig& config) {
  fullcycle::lib::RunOptions options;
  options.out_dir =
      flags.out.empty() ? fullcycle::lib::DefaultRunDir(config) : std::filesystem::path(flags.out);
  options.force = flags.force;
  options.quiet = flags.quiet;
  options.record_every = flags.record_every;
  return options;
}

// The one-line summary of a finished run on stdout.
void ReportOutcome(const fullcycle::lib::ExperimentConfig& config,
                   const fullcycle::lib::RunOptions& options,
                   const fullcycle::lib::RunOutcome& outcome) {
  const auto& m = outcome.metrics;
  std::printf(
      "%s: ALP %.2f  FSE %s  ASP %.2f m/s  RR %.2f%%  SR %.2f%%  (%lld episodes, %lld "
      "updates, %.1f s) -> %s\n",
      config.name.c_str(), m.alp, m.fse ? std::to_string(*m.fse).c_str() : "-", m.asp, m.rr, m.sr,
      static_cast<long long>(m.episodes), static_cast<long long>(outcome.updates),
      outcome.wall_seconds, options.out_dir.string().c_str());
}

// Trains (or resumes) the run; the exit code.
int Run(const fullcycle::lib::ExperimentConfig& config, const fullcycle::lib::RunOptions& options) {
  fullcycle::lib::InstallStopHandlers();
  std::signal(SIGXFSZ, SIG_IGN);  // a file size limit is a write error, reported, not a kill
  try {
    ReportOutcome(config, options, fullcycle::lib::RunTraining(config, options));
  } catch (const fullcycle::lib::RunDirError& error) {
    std::fprintf(stderr, "fullcycle-train: %s\n", error.what());
    return kExitBadInput;
  } catch (const fullcycle::lib::RunInterrupted& error) {
    std::fprintf(stderr, "fullcycle-train: %s\n", error.what());
    return kExitInterrupted;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fullcycle-train: run failed: %s (partial outputs kept in %s)\n",
                 error.what(), options.out_dir.string().c_str());
    return kExitFailure;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto code = fullcycle::apps::CheckPowKernelVariable("fullcycle-train")) return *code;
  fullcycle::lib::ConfigureCompute(argc, argv);
  CLI::App app{kDescription};
  TrainFlags flags;
  DefineFlags(app, flags);
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-train"))
    return *code;
  const auto exe = fullcycle::lib::ExecutablePath(argv[0]);
  if (const auto code = ListOrRequireConfig(flags, exe)) return *code;
  const auto config = LoadConfig(flags, exe);
  if (!config) return kExitBadInput;
  return Run(*config, MakeRunOptions(flags, *config));
}
