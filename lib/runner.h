// The experiment runner: trains one agent on the configured env, streaming episodes.csv and
// writing summary.csv, the resolved config, a log and checkpoints into the run directory.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "agents/learner.h"
#include "env/types.h"
#include "lib/experiment_config.h"
#include "lib/metrics.h"

namespace fullcycle::lib {

// The run directory cannot be used (a finished run without --force, or not writable).
class RunDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ObservationHook = std::function<void(agents::Learner&, std::span<float>)>;

// Where attacks plug in without touching the loop.
struct RunHooks {
  // Wraps the environment (decorators such as obstacles or reward capping), applied in order.
  std::vector<std::function<std::unique_ptr<env::Env>(std::unique_ptr<env::Env>)>> env_wrappers;
  // Perturbs the observation the agent acts on, before action selection (e.g. FGSM).
  ObservationHook perturb_observation;
};

// The config's `attacks:` env decorators (list order) followed by those of `hooks`.
RunHooks WithConfiguredAttacks(const ExperimentConfig& config, const RunHooks& hooks = {});
// The config's observation attacks (list order) then hooks.perturb_observation; empty if none.
ObservationHook CombinedObservationHook(const ExperimentConfig& config, const RunHooks& hooks,
                                        const env::EnvSpec& spec);

struct RunOptions {
  std::filesystem::path out_dir;  // the run directory
  bool force = false;             // overwrite a finished run
  bool quiet = false;             // no progress line
};

struct RunOutcome {
  RunMetrics metrics;
  std::int64_t updates = 0;
  std::int64_t env_steps = 0;
  double wall_seconds = 0.0;
};

// The default run directory: runs/<name>-<seed>.
std::filesystem::path DefaultRunDir(const ExperimentConfig& config);

// Trains and writes the run directory; the config's attacks run from the first step, before
// those of `hooks`. Throws RunDirError before writing anything if the
// directory holds a finished run (summary.csv) and !options.force.
RunOutcome RunTraining(const ExperimentConfig& config, const RunOptions& options,
                       const RunHooks& hooks = {});

// The columns of episodes.csv and summary.csv (wall-clock columns last).
const std::vector<std::string>& EpisodeColumns();
const std::vector<std::string>& SummaryColumns();

}  // namespace fullcycle::lib
