// Recording an agent's episodes as trajectory files (fullcycle-eval --record, fullcycle-train
// --record-every): the simulator's reset and step records plus, per step, the decision behind
// the action (Q-values, the clean observation's action, the perturbation). See docs/viewer.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "agents/learner.h"
#include "env/types.h"
#include "lib/experiment_config.h"
#include "lib/trajectory_file.h"
#include "lib/trajectory_record.h"

namespace fullcycle::lib {

// The file of episode `index` (0-based, as episodes.csv counts) in a recording directory:
// DIR/episode_000042.jsonl.
std::filesystem::path RecordingPath(const std::filesystem::path& dir, std::int64_t index);

// Removes the episode files (episode_<digits>.jsonl) of an earlier recording from `dir`, so that
// a new recording there is not mixed with them; other files stay. Throws TrajectoryFileError.
void ClearRecordings(const std::filesystem::path& dir);

// The decision of `learner` that chose `action` on `acted` (the observation after any
// observation attack) where the env gave `clean`: the Q-values and greedy action on `acted`, the
// greedy action on `clean` (or `action` itself if it was not the greedy one: a random choice),
// and acted - clean as rows x features of `spec`. Computed without autograd and without touching
// any random stream, so recording changes nothing a run computes.
AgentDecision DescribeDecision(agents::Learner& learner, std::span<const float> clean,
                               std::span<const float> acted, int action, const env::EnvSpec& spec);

// Where a recording comes from, for its header.
struct RecordingSource {
  std::string generator;   // the program: "fullcycle-eval" or "fullcycle-train"
  std::string checkpoint;  // the agent evaluated (fullcycle-eval); empty for training
};

// Writes every `every`-th episode (those whose index is a multiple of it) of a run to its own
// file in `dir`, each committed when the episode ends (atomically: an episode cut short by an
// interruption leaves no file). The header is MakeBaseHeader with a "recording" block (config
// name and file, seed, attacks, checkpoint, episode); it has no replay block.
class EpisodeRecorder {
 public:
  // Creates `dir`. Throws TrajectoryFileError if it cannot.
  EpisodeRecorder(std::filesystem::path dir, const ExperimentConfig& config,
                  const RecordingSource& source, std::int64_t every = 1);
  ~EpisodeRecorder();
  EpisodeRecorder(const EpisodeRecorder&) = delete;
  EpisodeRecorder& operator=(const EpisodeRecorder&) = delete;

  // Starts episode `index` of `env` (just reset, giving `reset`) if it is due.
  void BeginEpisode(std::int64_t index, env::Env& env, const env::ResetResult& reset);
  // Whether the episode in progress is being recorded (then compute the decision for Step).
  bool recording() const { return writer_ != nullptr; }
  // Records the step `env` just took (no-op when not recording).
  void Step(env::Env& env, const env::StepResult& result, int action, AgentDecision decision);
  // Commits the episode's file (no-op when not recording). Throws TrajectoryFileError.
  void EndEpisode();

 private:
  std::filesystem::path dir_;
  Json header_;
  std::int64_t every_;
  std::int64_t episode_ = 0;
  int t_ = 0;
  std::unique_ptr<TrajectoryWriter> writer_;
};

}  // namespace fullcycle::lib
