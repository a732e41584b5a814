// fullcycle-eval: the greedy (or epsilon-greedy) policy of a saved agent on the config's env and
// attacks, without learning; writes the five metrics over all episodes and the mean return.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "agents/checkpoint.h"
#include "apps/cli_checks.h"
#include "lib/compute_setup.h"
#include "lib/config_lookup.h"
#include "lib/csv.h"
#include "lib/evaluate.h"
#include "lib/experiment_config.h"
#include "lib/runner.h"
#include "lib/trajectory_lines.h"

namespace {

using fullcycle::apps::kExitBadInput;
constexpr int kExitFailure = 1;

// The command line's values.
struct EvalFlags {
  std::string checkpoint;
  std::string config_name;
  std::vector<std::string> overrides;
  fullcycle::lib::EvaluationOptions options;
  std::string out;      // empty: stdout
  std::string print_q;  // observations to print the Q-values of, instead of episodes
};

void DefineFlags(CLI::App& app, EvalFlags& flags) {
  app.add_option("--checkpoint", flags.checkpoint, "Saved agent (model.pt or checkpoints/*.pt)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-c,--config", flags.config_name,
                 "YAML config with the agent's network and the attacks to evaluate under")
      ->required();
  app.add_option("--set", flags.overrides, "Override a config key (repeatable; the value is YAML)");
  app.add_option("--episodes", flags.options.episodes, "Episodes to run")
      ->default_val(100)
      ->check(fullcycle::apps::PositiveInteger());
  app.add_option("--seed", flags.options.seed, "Seeds the env, the random actions and the attacks")
      ->default_val(0);
  app.add_option("--epsilon", flags.options.epsilon, "Probability of a random action")
      ->default_val(0.0)
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--out", flags.out, "CSV file (default: print the CSV to stdout)");
  auto* record =
      app.add_option("--record", flags.options.record_dir,
                     "Also write each episode as a trajectory file with the agent's decisions "
                     "(Q-values, clean vs attacked action, perturbation, obstacles) to "
                     "DIR/episode_NNNNNN.jsonl, for fullcycle-view");
  app.add_option("--print-q", flags.print_q,
                 "Instead of episodes: for each row of this CSV file (one observation of obs_size "
                 "numbers per row, no header) print the online network's Q-values and its greedy "
                 "action (columns q_0..q_4, greedy_action)")
      ->check(CLI::ExistingFile)
      ->excludes(record);
}

// The config with the overrides; nullopt (reported) when it is bad.
std::optional<fullcycle::lib::ExperimentConfig> LoadConfig(const EvalFlags& flags,
                                                           const char* argv0) {
  try {
    const auto found =
        fullcycle::lib::FindConfig(flags.config_name, fullcycle::lib::ExecutablePath(argv0));
    if (!found.notice.empty()) {
      std::fprintf(stderr, "fullcycle-eval: note: %s\n", found.notice.c_str());
    }
    return fullcycle::lib::LoadExperimentConfig(found.path, flags.overrides);
  } catch (const fullcycle::lib::ConfigError& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return std::nullopt;
  }
}

void WriteMetrics(const std::string& path, const fullcycle::lib::RunMetrics& m) {
  fullcycle::lib::CsvWriter csv(path, fullcycle::lib::MetricColumns());
  fullcycle::lib::AddMetricCells(csv, m);
  csv.EndRow();
}

// The one-line summary on stdout when the CSV went to a file.
void ReportOutcome(const fullcycle::lib::ExperimentConfig& config,
                   const fullcycle::lib::RunMetrics& metrics, const std::string& out) {
  if (out.empty()) return;
  std::printf(
      "%s: ALP %.2f  ASP %.2f m/s  RR %.2f%%  SR %.2f%%  mean return %.3f (%lld "
      "episodes) -> %s\n",
      config.name.c_str(), metrics.alp, metrics.asp, metrics.rr, metrics.sr, metrics.mean_return,
      static_cast<long long>(metrics.episodes), out.c_str());
}

// The Q-values of --print-q's observations, or the episodes' metrics.
void Evaluate(const fullcycle::lib::ExperimentConfig& config, const EvalFlags& flags) {
  const std::string csv = flags.out.empty() ? "/dev/stdout" : flags.out;
  if (!flags.print_q.empty()) {
    fullcycle::lib::WriteQValues(config, flags.checkpoint, flags.print_q, csv);
    return;
  }
  fullcycle::lib::EvaluationOptions options = flags.options;
  options.success_rule = config.run.success_rule;
  const auto metrics = fullcycle::lib::EvaluateCheckpoint(config, flags.checkpoint, options);
  WriteMetrics(csv, metrics);
  ReportOutcome(config, metrics, flags.out);
}

// Evaluate, with its errors reported; the exit code.
int Run(const fullcycle::lib::ExperimentConfig& config, const EvalFlags& flags) {
  try {
    Evaluate(config, flags);
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return kExitBadInput;
  } catch (const fullcycle::lib::TrajectoryFileError& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return kExitBadInput;
  } catch (const fullcycle::agents::CheckpointError& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return kExitFailure;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto code = fullcycle::apps::CheckPowKernelVariable("fullcycle-eval")) return *code;
  fullcycle::lib::ConfigureCompute(argc, argv);
  CLI::App app{
      "Evaluate a trained agent (a fullcycle-train model.pt or checkpoint) under the config's\n"
      "attacks (or none): greedy policy, no learning. Writes ALP, FSE, ASP, RR, SR over all\n"
      "episodes plus the mean return to CSV."};
  EvalFlags flags;
  DefineFlags(app, flags);
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-eval"))
    return *code;
  const auto config = LoadConfig(flags, argv[0]);
  if (!config) return kExitBadInput;
  return Run(*config, flags);
}
