// The data behind fullcycle-report: run directories found on disk, their metrics and learning
// curves, grouped into the cells of the paper's Table 2 (algorithm x attack setting).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fullcycle::lib {

// A run directory or report input that cannot be read: the message names the file.
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The five metrics of one finished run (summary.csv); fse is empty without a success.
struct RunSummary {
  double alp = 0.0;
  std::optional<double> fse;
  double asp = 0.0;
  double rr = 0.0;
  double sr = 0.0;
  std::int64_t episodes = 0;
  std::int64_t successes = 0;
  std::int64_t updates = 0;
  double wall_seconds = 0.0;
};

// One post-warm-up episode of episodes.csv: what Fig. 4 plots, and how it ended.
struct EpisodePoint {
  double reward = 0.0;  // the episode's return as the agent received it (attacked)
  double loss = 0.0;    // mean TD loss over its updates
  double speed = 0.0;   // [m/s] mean ego speed
  std::int64_t steps = 0;
  std::int64_t reasonable_actions = 0;
  bool crashed = false;
  // Columns that files of older versions lack.
  std::optional<std::int64_t> offroad_steps;
  std::optional<bool> truncated;
};

// One row of a run's eval_matrix.csv (fullcycle-eval --matrix): its final model under a
// test-time setting.
struct EvalRow {
  std::string test_setting;
  std::int64_t episodes = 0;
  double alp = 0.0;
  double asp = 0.0;
  std::int64_t successes = 0;
};

struct RunRecord {
  std::filesystem::path dir;
  std::string name;  // config `name`
  std::uint64_t seed = 0;
  std::string algorithm;            // dqn | double_dqn | dueling_dqn
  std::string setting;              // none | reward | observation | action | fullcycle | custom:...
  std::int64_t updates_budget = 0;  // agent.updates of the config
  std::optional<RunSummary> summary;  // empty: unfinished (no summary.csv)
  // For unfinished runs: the last line of the sweep's log of the run (DIR/../logs/<dir>.log),
  // else of train.log.
  std::string last_log_line;
  // For failed runs (a divergence or another error): the line of the run's failed.txt.
  std::string failure;
  std::vector<EpisodePoint> episodes;  // post-warm-up episodes, in order
  std::vector<EvalRow> eval;           // eval_matrix.csv, if the run has one
};

// The attack setting of a config's `attacks:` list of types ("none" for an empty list,
// "fullcycle" for action + observation + reward, "custom:a+b" for other combinations).
std::string AttackSetting(const std::vector<std::string>& attack_types);

// Reads one run directory (config.yaml required; summary.csv, episodes.csv and eval_matrix.csv
// if present).
RunRecord ReadRun(const std::filesystem::path& dir);

// The runs under each input: the input itself if it holds config.yaml, else its subdirectories
// that do (one level, sorted by name). Throws ReportError for an input with no run at all.
std::vector<RunRecord> FindRuns(const std::vector<std::filesystem::path>& inputs);

// A run a scripts/sweep.sh directory queued (DIR/logs/<run>.settings) that left no run
// directory: with a log, it failed before training (a bad config, a crash); without one, it has
// not started yet (the sweep is still running, or was stopped before it).
struct SweepGap {
  std::string run;            // the run's name in the sweep, e.g. dqn_none-2
  bool started = true;        // DIR/logs/<run>.log exists
  std::string last_log_line;  // of DIR/logs/<run>.log
};
std::vector<SweepGap> FindSweepGaps(const std::vector<std::filesystem::path>& inputs);

// The paper's Table 2 labels, in its order.
const std::vector<std::string>& PaperAlgorithms();  // dqn, double_dqn, dueling_dqn
const std::vector<std::string>& PaperSettings();    // none, reward, observation, action, fullcycle
std::string AlgorithmLabel(const std::string& algorithm);  // DQN, DDQN, DuDQN
std::string SettingLabel(const std::string& setting);      // "No Attack", ...

// The five metric names in table order, and a run's value of one (empty: FSE without success).
const std::vector<std::string>& MetricNames();  // alp, fse, asp, rr, sr
std::optional<double> MetricValue(const RunSummary& summary, const std::string& metric);

// The paper's published Table 2 value of (algorithm, setting, metric), if it has one.
std::optional<double> PaperValue(const std::string& algorithm, const std::string& setting,
                                 const std::string& metric);

// Mean and 95% confidence half-width (Student t, n - 1 degrees of freedom) of some values.
struct MeanCi {
  std::size_t n = 0;
  double mean = 0.0;
  std::optional<double> sd;    // sample standard deviation; empty for n < 2
  std::optional<double> ci95;  // empty for n < 2
};
MeanCi MeanAndCi(const std::vector<double>& values);

// The 0.975 quantile (two-sided 95%) of Student's t with `dof` degrees of freedom (dof >= 1).
double StudentT975(std::size_t dof);

// One cell of the table: the finished runs of an (algorithm, setting) pair.
struct CellRuns {
  std::vector<const RunRecord*> finished;
  std::vector<const RunRecord*> unfinished;
};
using CellKey = std::pair<std::string, std::string>;  // (algorithm, setting)
std::map<CellKey, CellRuns> GroupRuns(const std::vector<RunRecord>& runs);

}  // namespace fullcycle::lib
