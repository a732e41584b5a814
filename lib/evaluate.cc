// Policy evaluation with the paper's metrics.
#include "lib/evaluate.h"

#include <torch/torch.h>

#include <charconv>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "agents/checkpoint.h"
#include "env/highway_env.h"
#include "env/numpy_rng.h"
#include "lib/csv.h"
#include "lib/runner.h"

namespace fullcycle::lib {
namespace {

constexpr std::uint64_t kEvalActionStream = 0x6576616cULL;  // "eval": random actions' stream

float ParseNumber(const std::string& text, const std::string& where) {
  float value = 0.0f;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw std::invalid_argument(where + ": \"" + text + "\" is not a number");
  }
  return value;
}

// The metrics' view of an evaluation step (every step counts: there is no warm-up).
StepSample EvaluationSample(int action, int target_lane, const env::StepResult& result) {
  StepSample sample;
  sample.post_warmup = true;
  sample.on_road = result.info.rewards.on_road == 1.0;
  sample.reasonable =
      IsReasonableAction(action, target_lane, result.info.lanes_count, sample.on_road);
  sample.speed = result.info.speed;
  sample.reward = result.reward;
  sample.clean_reward = result.clean_reward;
  return sample;
}

}  // namespace

RunMetrics EvaluatePolicy(agents::Learner& learner, env::Env& env, const EvaluationOptions& options,
                          EpisodeRecorder* recorder) {
  MetricsAccumulator metrics(options.success_rule);
  env::NumpyRng random_actions(options.seed ^ kEvalActionStream);
  const env::EnvSpec spec = env.Spec();
  env::ResetResult reset = env.Reset(options.seed);
  if (recorder) recorder->BeginEpisode(0, env, reset);
  std::vector<float> obs = std::move(reset.obs);
  std::vector<float> acting_obs(obs.size());
  int target_lane = reset.info.target_lane;
  for (std::int64_t episode = 0; episode < options.episodes;) {
    acting_obs = obs;
    if (options.perturb_observation) options.perturb_observation(learner, acting_obs);
    int action = learner.GreedyAction(acting_obs.data());
    if (options.epsilon > 0 && random_actions.NextDouble() < options.epsilon) {
      action = static_cast<int>(random_actions.Integers(spec.num_actions));
    }
    AgentDecision decision;
    if (recorder && recorder->recording()) {
      decision = DescribeDecision(learner, obs, acting_obs, action, spec);
    }
    env::StepResult result = env.Step(action);
    if (recorder) recorder->Step(env, result, action, std::move(decision));
    metrics.AddStep(EvaluationSample(action, target_lane, result));
    target_lane = result.info.target_lane;
    if (result.terminated || result.truncated) {
      metrics.EndEpisode(result.truncated, result.info.crashed, false);
      if (recorder) recorder->EndEpisode();
      ++episode;
      reset = env.Reset(std::nullopt);
      if (recorder && episode < options.episodes) recorder->BeginEpisode(episode, env, reset);
      obs = std::move(reset.obs);
      target_lane = reset.info.target_lane;
    } else {
      obs = std::move(result.obs);
    }
  }
  return metrics.Metrics();
}

RunMetrics EvaluateCheckpoint(const ExperimentConfig& config, const std::string& checkpoint,
                              const EvaluationOptions& options) {
  ExperimentConfig attacked = config;
  attacked.seed = options.seed;
  RunHooks extra;
  extra.perturb_observation = options.perturb_observation;
  const RunHooks hooks = WithConfiguredAttacks(attacked, extra);
  std::unique_ptr<env::Env> env = std::make_unique<env::HighwayEnv>(config.env.config);
  for (const auto& wrap : hooks.env_wrappers) env = wrap(std::move(env));
  const env::EnvSpec spec = env->Spec();
  agents::Learner learner(config.agent, spec.ObsSize(), spec.num_actions, options.seed);
  agents::LoadCheckpoint(learner, checkpoint);
  EvaluationOptions with_attacks = options;
  with_attacks.perturb_observation = CombinedObservationHook(attacked, hooks, spec);
  std::unique_ptr<EpisodeRecorder> recorder;
  if (!options.record_dir.empty()) {
    ClearRecordings(options.record_dir);
    recorder = std::make_unique<EpisodeRecorder>(options.record_dir, attacked,
                                                 RecordingSource{"fullcycle-eval", checkpoint});
  }
  return EvaluatePolicy(learner, *env, with_attacks, recorder.get());
}

void WriteQValues(const ExperimentConfig& config, const std::string& checkpoint,
                  const std::string& observations, const std::string& out_path) {
  const env::EnvSpec spec = env::HighwayEnv(config.env.config).Spec();
  agents::Learner learner(config.agent, spec.ObsSize(), spec.num_actions, 0);
  agents::LoadCheckpoint(learner, checkpoint);
  std::ifstream in(observations);
  if (!in) throw std::invalid_argument(observations + ": cannot read");
  std::vector<std::string> columns;
  for (int a = 0; a < spec.num_actions; ++a) columns.push_back("q_" + std::to_string(a));
  columns.push_back("greedy_action");
  CsvWriter csv(out_path, columns);
  std::vector<std::string> cells;
  for (std::int64_t row = 1; ReadCsvRecord(in, cells); ++row) {
    const std::string where = observations + ": row " + std::to_string(row);
    if (static_cast<int>(cells.size()) != spec.ObsSize()) {
      throw std::invalid_argument(where + ": " + std::to_string(cells.size()) +
                                  " values, expected " + std::to_string(spec.ObsSize()));
    }
    torch::Tensor obs = torch::empty({1, spec.ObsSize()}, torch::kFloat);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      obs[0][static_cast<std::int64_t>(i)] = ParseNumber(cells[i], where);
    }
    const torch::Tensor q = learner.QValues(obs).detach();
    for (int a = 0; a < spec.num_actions; ++a) csv.Add(static_cast<double>(q[0][a].item<float>()));
    csv.Add(static_cast<std::int64_t>(learner.GreedyAction(obs.data_ptr<float>())));
    csv.EndRow();
  }
}

}  // namespace fullcycle::lib
