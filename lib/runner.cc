// The runner's public face: attack hooks, the CSV columns, and RunTraining around TrainingRun.
#include "lib/runner.h"

#include "attacks/observation_chain.h"
#include "lib/training_run.h"

namespace fullcycle::lib {

RunHooks WithConfiguredAttacks(const ExperimentConfig& config, const RunHooks& hooks) {
  RunHooks out;
  out.env_wrappers = attacks::BuildEnvWrappers(config.attacks, config.seed);
  for (const auto& wrap : hooks.env_wrappers) out.env_wrappers.push_back(wrap);
  out.perturb_observation = hooks.perturb_observation;
  return out;
}

ObservationHook CombineHooks(ObservationHook first, ObservationHook second) {
  if (!first) return second;
  if (!second) return first;
  return [first, second](agents::Learner& learner, std::span<float> obs) {
    first(learner, obs);
    second(learner, obs);
  };
}

ObservationHook CombinedObservationHook(const ExperimentConfig& config, const RunHooks& hooks,
                                        const env::EnvSpec& spec) {
  return CombineHooks(attacks::BuildObservationHook(config.attacks, config.seed, spec),
                      hooks.perturb_observation);
}

const std::vector<std::string>& EpisodeColumns() {
  static const std::vector<std::string> columns = {
      "episode",       "phase",     "steps",      "return",
      "clean_return",  "mean_loss", "mean_speed", "reasonable_actions",
      "offroad_steps", "crashed",   "truncated",  "success",
      "wall_seconds"};
  return columns;
}

const std::vector<std::string>& MetricColumns() {
  static const std::vector<std::string> columns = {
      "alp", "fse", "asp", "rr", "sr", "episodes", "crashes", "successes", "mean_return"};
  return columns;
}

CsvWriter& AddMetricCells(CsvWriter& csv, const RunMetrics& m) {
  return csv.Add(m.alp)
      .Add(m.fse)
      .Add(m.asp)
      .Add(m.rr)
      .Add(m.sr)
      .Add(m.episodes)
      .Add(m.crashes)
      .Add(m.successes)
      .Add(m.mean_return);
}

const std::vector<std::string>& SummaryColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> all = MetricColumns();
    for (const char* column : {"env_steps", "updates", "wall_seconds", "updates_per_second"}) {
      all.emplace_back(column);
    }
    return all;
  }();
  return columns;
}

std::filesystem::path DefaultRunDir(const ExperimentConfig& config) {
  return std::filesystem::path("runs") / (config.name + "-" + std::to_string(config.seed));
}

RunOutcome RunTraining(const ExperimentConfig& config, const RunOptions& options,
                       const RunHooks& hooks) {
  TrainingRun run(config, options, hooks);  // RunDirError before anything is written
  return run.Run();
}

}  // namespace fullcycle::lib
