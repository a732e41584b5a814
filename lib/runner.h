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
#include "attacks/observation_chain.h"
#include "env/types.h"
#include "lib/csv.h"
#include "lib/experiment_config.h"
#include "lib/metrics.h"
#include "lib/run_dir.h"

namespace fullcycle::lib {

// A run stopped by SIGINT or SIGTERM after writing a checkpoint: the same command resumes it.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A non-finite loss, Q-value or parameter: the run stops; its last good checkpoint is kept.
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ObservationHook = attacks::ObservationHook;

// Where attacks plug in without touching the loop.
struct RunHooks {
  // Wraps the environment (decorators such as obstacles or reward capping), applied in order.
  std::vector<std::function<std::unique_ptr<env::Env>(std::unique_ptr<env::Env>)>> env_wrappers;
  // Perturbs the observation the agent acts on, before action selection (e.g. FGSM).
  ObservationHook perturb_observation;
};

// The config's `attacks:` env decorators (list order) followed by those of `hooks`.
RunHooks WithConfiguredAttacks(const ExperimentConfig& config, const RunHooks& hooks = {});
// `first` then `second` (either may be empty).
ObservationHook CombineHooks(ObservationHook first, ObservationHook second);
// The config's observation attacks (list order) then hooks.perturb_observation; empty if none.
ObservationHook CombinedObservationHook(const ExperimentConfig& config, const RunHooks& hooks,
                                        const env::EnvSpec& spec);

struct RunOptions {
  std::filesystem::path out_dir;  // the run directory
  bool force = false;             // overwrite a finished run
  bool quiet = false;             // no progress line
  // Records every record_every-th episode (index 0, N, 2N, ...) into recordings/ (0: none).
  std::int64_t record_every = 0;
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
// those of `hooks` (which must carry no state across episodes: a resume rebuilds them). An
// unfinished run of the same config in the directory is resumed from its newest checkpoint
// that loads, and ends exactly as if it had never stopped. Throws RunDirError (nothing
// written) for a finished run without options.force or an unfinished run of another config;
// RunInterrupted after a stop request (lib/stop_signal.h) and its checkpoint; DivergenceError
// or std::runtime_error for a failed run, whose reason is also in failed.txt.
RunOutcome RunTraining(const ExperimentConfig& config, const RunOptions& options,
                       const RunHooks& hooks = {});

// The columns of episodes.csv and summary.csv (wall-clock columns last).
const std::vector<std::string>& EpisodeColumns();
const std::vector<std::string>& SummaryColumns();
// The metric columns that summary.csv and fullcycle-eval's CSV start with (alp ... mean_return),
// and their cells for one set of metrics (FSE empty without a success).
const std::vector<std::string>& MetricColumns();
CsvWriter& AddMetricCells(CsvWriter& csv, const RunMetrics& metrics);

}  // namespace fullcycle::lib
