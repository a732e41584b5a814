// One training run in its directory: the loop's state, its checkpoints and its resume.
#pragma once

#include <spdlog/logger.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agents/checkpoint.h"
#include "agents/learner.h"
#include "attacks/observation_chain.h"
#include "lib/csv.h"
#include "lib/episode_recorder.h"
#include "lib/metrics.h"
#include "lib/progress.h"
#include "lib/run_dir.h"
#include "lib/runner.h"

namespace fullcycle::lib {

// Checkpoints are taken between two episodes, after the episode's row is written and before
// the next reset. There the env and its decorators hold only what a reset carries over (their
// random streams, r_max of a run-scoped reward attack), the metrics hold only run totals, and
// the loop holds only its step count: the episode in progress needs no saving.
class TrainingRun {
 public:
  TrainingRun(const ExperimentConfig& config, const RunOptions& options, const RunHooks& hooks);
  ~TrainingRun();
  TrainingRun(const TrainingRun&) = delete;
  TrainingRun& operator=(const TrainingRun&) = delete;

  RunOutcome Run();

 private:
  using Clock = std::chrono::steady_clock;

  void StartFresh();
  bool Resume();
  void TryResume(const CheckpointFile& file);
  void BeginEpisode(env::ResetResult reset);
  void Step();
  int ChooseAction();
  AgentDecision DescribeIfRecording(int action);
  void Store(const env::StepResult& result, int action);
  StepSample Learn(const env::StepResult& result, int action);
  void EndEpisode(const env::StepResult& result, bool clear_road);
  bool CheckpointDue() const;
  void WriteCheckpoint();
  void CheckUpdate(const agents::UpdateMetrics& update) const;
  void CheckParameters() const;
  [[noreturn]] void Diverged(const std::string& what) const;
  agents::CarriedState Carried() const;
  void Restore(const agents::CarriedState& carried);
  RunOutcome Finish();
  void RecordFailure(const std::string& reason);
  double WallSeconds() const;

  const ExperimentConfig& config_;
  RunOptions options_;
  RunDir dir_;
  std::vector<CheckpointFile> checkpoints_;  // found by PrepareRunDir, newest first
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<env::Env> env_;
  env::EnvSpec spec_;
  std::shared_ptr<attacks::ObservationAttackChain> chain_;
  ObservationHook perturb_;
  bool store_perturbed_;
  agents::Learner learner_;
  MetricsAccumulator metrics_;
  std::unique_ptr<CsvWriter> episodes_csv_;
  ProgressLine progress_;
  std::int64_t max_steps_;
  Clock::time_point start_;
  Clock::time_point episode_start_;
  Clock::time_point last_checkpoint_time_;
  double wall_before_ = 0.0;  // [s] spent by earlier starts, up to the checkpoint resumed from
  std::int64_t steps_ = 0;
  std::int64_t last_checkpoint_updates_ = 0;
  std::int64_t last_checkpoint_episodes_ = -1;
  std::string last_checkpoint_;  // the newest good checkpoint, for messages
  std::vector<float> obs_;
  std::vector<float> acting_obs_;
  // With store_perturbed, s' is perturbed right after the step, stored, and acted on next.
  std::vector<float> next_acting_obs_;
  bool next_acting_ready_ = false;
  int target_lane_ = 0;
  std::unique_ptr<EpisodeRecorder> recorder_;  // with options.record_every > 0
};

}  // namespace fullcycle::lib
