// fullcycle-eval: the greedy (or epsilon-greedy) policy of a saved agent on the config's env and
// attacks, without learning; writes the five metrics over all episodes and the mean return. With
// --matrix: the test-time robustness matrix of finished run directories (lib/eval_matrix.h).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "agents/checkpoint.h"
#include "apps/cli_checks.h"
#include "lib/compute_setup.h"
#include "lib/config_lookup.h"
#include "lib/csv.h"
#include "lib/eval_matrix.h"
#include "lib/evaluate.h"
#include "lib/experiment_config.h"
#include "lib/report_data.h"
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
  std::string out;                  // empty: stdout
  std::string print_q;              // observations to print the Q-values of, instead of episodes
  std::vector<std::string> matrix;  // run directories (or sweeps) for the test-time matrix
  bool force = false;               // --matrix: evaluate runs that have eval_matrix.csv again
};

void DefineFlags(CLI::App& app, EvalFlags& flags) {
  app.add_option("--checkpoint", flags.checkpoint,
                 "Saved agent (model.pt or checkpoints/*.pt); required without --matrix")
      ->check(CLI::ExistingFile);
  app.add_option("-c,--config", flags.config_name,
                 "YAML config with the agent's network and the attacks to evaluate under; "
                 "required without --matrix");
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
  auto* matrix =
      app.add_option("--matrix", flags.matrix,
                     "Instead: the test-time robustness matrix. For every finished run directory "
                     "given (or held by a directory given, e.g. a sweep), evaluate its model.pt "
                     "with its config.yaml for --episodes episodes under each test-time setting "
                     "(none, fgsm_ce, fgsm_negq, uniform, action, obs_action) and write "
                     "RUN_DIR/eval_matrix.csv; fullcycle-report turns them into eval_table.md")
          ->check(CLI::ExistingDirectory)
          ->excludes(record);
  app.add_flag("--force", flags.force,
               "--matrix: evaluate runs that already have eval_matrix.csv again")
      ->needs(matrix);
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

// --matrix: every finished run under the inputs without eval_matrix.csv (all with --force).
void EvaluateMatrices(const EvalFlags& flags) {
  const std::vector<std::filesystem::path> inputs(flags.matrix.begin(), flags.matrix.end());
  std::vector<std::filesystem::path> todo;
  for (const auto& run : fullcycle::lib::FindRuns(inputs)) {
    if (!run.summary) continue;
    if (!flags.force && std::filesystem::exists(run.dir / fullcycle::lib::kEvalMatrixFile)) {
      continue;
    }
    todo.push_back(run.dir);
  }
  std::printf("fullcycle-eval: test-time matrix of %zu runs (%lld episodes per setting)\n",
              todo.size(), static_cast<long long>(flags.options.episodes));
  fullcycle::lib::EvalMatrixOptions options;
  options.episodes = flags.options.episodes;
  options.seed = flags.options.seed;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    fullcycle::lib::EvaluateRunMatrix(todo[i], options);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    std::printf("[%zu/%zu] %s (%.1f s)\n", i + 1, todo.size(),
                (todo[i] / fullcycle::lib::kEvalMatrixFile).string().c_str(), took.count());
    std::fflush(stdout);
  }
}

// Whether `error` is about the user's input (a file, a config, a checkpoint): exit 2, not 1.
bool IsBadInput(const std::exception& error) {
  return dynamic_cast<const fullcycle::lib::ReportError*>(&error) ||
         dynamic_cast<const std::invalid_argument*>(&error) ||  // ConfigError too
         dynamic_cast<const fullcycle::lib::TrajectoryFileError*>(&error) ||
         dynamic_cast<const fullcycle::agents::CheckpointError*>(&error);
}

// Evaluate (or EvaluateMatrices when `config` is empty), with its errors reported in one line;
// the exit code.
int Run(const std::optional<fullcycle::lib::ExperimentConfig>& config, const EvalFlags& flags) {
  try {
    if (config) {
      Evaluate(*config, flags);
    } else {
      EvaluateMatrices(flags);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fullcycle-eval: %s\n", error.what());
    return IsBadInput(error) ? kExitBadInput : kExitFailure;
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
      "episodes plus the mean return to CSV. With --matrix: the test-time robustness matrix\n"
      "of finished run directories (each agent under every test-time attack)."};
  EvalFlags flags;
  DefineFlags(app, flags);
  if (const auto code = fullcycle::apps::ParseFlags(app, argc, argv, "fullcycle-eval"))
    return *code;
  if (!flags.matrix.empty()) return Run(std::nullopt, flags);
  if (flags.checkpoint.empty() || flags.config_name.empty()) {
    std::fprintf(stderr,
                 "fullcycle-eval: --checkpoint and --config are required (or --matrix)\n"
                 "Run with --help for more information.\n");
    return kExitBadInput;
  }
  const auto config = LoadConfig(flags, argv[0]);
  if (!config) return kExitBadInput;
  return Run(config, flags);
}
