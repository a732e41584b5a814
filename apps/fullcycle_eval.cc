// fullcycle-eval: the greedy (or epsilon-greedy) policy of a saved agent on the config's env and
// attacks, without learning; writes the five metrics over all episodes and the mean return.

#include <CLI/CLI.hpp>
#include <cstdio>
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

constexpr int kExitFailure = 1;

void WriteMetrics(const std::string& path, const fullcycle::lib::RunMetrics& m) {
  fullcycle::lib::CsvWriter csv(path, fullcycle::lib::MetricColumns());
  fullcycle::lib::AddMetricCells(csv, m);
  csv.EndRow();
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto code = fullcycle::apps::CheckPowKernelVariable("fullcycle-eval")) return *code;
  fullcycle::lib::ConfigureCompute(argc, argv);
  CLI::App app{
      "Evaluate a trained agent (a fullcycle-train model.pt or checkpoint) under the config's\n"
      "attacks (or none): greedy policy, no learning. Writes ALP, FSE, ASP, RR, SR over all\n"
      "episodes plus the mean return to CSV."};
  std::string checkpoint;
  std::string config_name;
  std::vector<std::string> overrides;
  fullcycle::lib::EvaluationOptions options;
  std::string out;
  app.add_option("--checkpoint", checkpoint, "Saved agent (model.pt or checkpoints/*.pt)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-c,--config", config_name,
                 "YAML config with the agent's network and the attacks to evaluate under")
      ->required();
  app.add_option("--set", overrides, "Override a config key (repeatable; the value is YAML)");
  app.add_option("--episodes", options.episodes, "Episodes to run")
      ->default_val(100)
      ->check(fullcycle::apps::PositiveInteger());
  app.add_option("--seed", options.seed, "Seeds the env, the random actions and the attacks")
      ->default_val(0);
  app.add_option("--epsilon", options.epsilon, "Probability of a random action")
      ->default_val(0.0)
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--out", out, "CSV file (default: print the CSV to stdout)");
  auto* record =
      app.add_option("--record", options.record_dir,
                     "Also write each episode as a trajectory file with the agent's decisions "
                     "(Q-values, clean vs attacked action, perturbation, obstacles) to "
                     "DIR/episode_NNNNNN.jsonl, for fullcycle-view");
  std::string print_q;
  app.add_option("--print-q", print_q,
                 "Instead of episodes: for each row of this CSV file (one observation of obs_size "
                 "numbers per row, no header) print the online network's Q-values and its greedy "
                 "action (columns q_0..q_4, greedy_action)")
      ->check(CLI::ExistingFile)
      ->excludes(record);
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-eval"))
    return *code;

  fullcycle::lib::ExperimentConfig config;
  try {
    const auto found =
        fullcycle::lib::FindConfig(config_name, fullcycle::lib::ExecutablePath(argv[0]));
    if (!found.notice.empty()) {
      std::fprintf(stderr, "fullcycle-eval: note: %s\n", found.notice.c_str());
    }
    config = fullcycle::lib::LoadExperimentConfig(found.path, overrides);
  } catch (const fullcycle::lib::ConfigError& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return fullcycle::apps::kExitBadInput;
  }
  options.success_rule = config.run.success_rule;
  try {
    if (!print_q.empty()) {
      fullcycle::lib::WriteQValues(config, checkpoint, print_q, out.empty() ? "/dev/stdout" : out);
      return 0;
    }
    const auto metrics = fullcycle::lib::EvaluateCheckpoint(config, checkpoint, options);
    WriteMetrics(out.empty() ? "/dev/stdout" : out, metrics);
    if (!out.empty()) {
      std::printf(
          "%s: ALP %.2f  ASP %.2f m/s  RR %.2f%%  SR %.2f%%  mean return %.3f (%lld "
          "episodes) -> %s\n",
          config.name.c_str(), metrics.alp, metrics.asp, metrics.rr, metrics.sr,
          metrics.mean_return, static_cast<long long>(metrics.episodes), out.c_str());
    }
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return fullcycle::apps::kExitBadInput;
  } catch (const fullcycle::lib::TrajectoryFileError& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return fullcycle::apps::kExitBadInput;
  } catch (const fullcycle::agents::CheckpointError& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return fullcycle::apps::kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return kExitFailure;
  }
  return 0;
}
