// Greedy (or epsilon-greedy) evaluation of a learner: no learning, every episode counts.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "agents/learner.h"
#include "env/types.h"
#include "lib/episode_recorder.h"
#include "lib/experiment_config.h"
#include "lib/metrics.h"

namespace fullcycle::lib {

struct EvaluationOptions {
  std::int64_t episodes = 100;
  std::uint64_t seed = 0;  // seeds the first reset; later resets continue the stream
  double epsilon = 0.0;    // probability of a random action (0 = greedy)
  SuccessRule success_rule = SuccessRule::kPaper;
  // Perturbs the observation the agent acts on (an observation attack), if set.
  std::function<void(agents::Learner&, std::span<float>)> perturb_observation;
  // EvaluateCheckpoint records every episode into this directory (lib/episode_recorder.h) if
  // set, after removing the episode files of an earlier recording there.
  std::string record_dir;
};

// Runs the policy for options.episodes episodes on `env` and returns the five metrics over all
// of them (mean_return included). A recorder, if given, sees every episode (and changes nothing
// the evaluation computes).
RunMetrics EvaluatePolicy(agents::Learner& learner, env::Env& env, const EvaluationOptions& options,
                          EpisodeRecorder* recorder = nullptr);

// Loads `checkpoint` into a learner of config.agent's shape and evaluates it on the config's
// env under the config's attacks (their streams derived from options.seed, the env decorators
// and observation attacks composed as in training; options.perturb_observation runs after
// them). Throws std::runtime_error for a checkpoint that does not fit.
RunMetrics EvaluateCheckpoint(const ExperimentConfig& config, const std::string& checkpoint,
                              const EvaluationOptions& options);

// Loads `checkpoint` as EvaluateCheckpoint does and writes to `out_path`, for each observation in
// the CSV file `observations` (rows of obs_size numbers, no header), the online network's
// Q-values and the greedy action: q_0,...,q_{n-1},greedy_action. Throws std::invalid_argument
// naming the file and row for a bad row.
void WriteQValues(const ExperimentConfig& config, const std::string& checkpoint,
                  const std::string& observations, const std::string& out_path);

}  // namespace fullcycle::lib
