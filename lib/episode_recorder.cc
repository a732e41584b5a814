// Agent recordings: one trajectory file per recorded episode, with the decision of each step.
#include "lib/episode_recorder.h"

#include <cstdio>
#include <regex>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "env/highway_env.h"
#include "lib/attack_config_yaml.h"

namespace fullcycle::lib {
namespace {

// The simulator under `env`'s decorators: what the records show.
const env::HighwayEnv& Simulator(env::Env& env) {
  const env::HighwayEnv* sim = env.highway();
  if (sim == nullptr) throw std::logic_error("EpisodeRecorder: the env has no simulator");
  return *sim;
}

Json RecordingHeader(const ExperimentConfig& config, const RecordingSource& source) {
  Json header = MakeBaseHeader(config.env, config.seed, source.generator);
  Json recording = {{"config", config.name},
                    {"config_file", config.file},
                    {"attacks", AttacksToJson(config.attacks)}};
  if (!source.checkpoint.empty()) recording["checkpoint"] = source.checkpoint;
  header["recording"] = std::move(recording);
  return header;
}

}  // namespace

std::filesystem::path RecordingPath(const std::filesystem::path& dir, std::int64_t index) {
  char name[40];
  std::snprintf(name, sizeof name, "episode_%06lld.jsonl", static_cast<long long>(index));
  return dir / name;
}

void ClearRecordings(const std::filesystem::path& dir) {
  std::error_code error;
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, std::regex("episode_[0-9]+\\.jsonl"))) stale.push_back(entry.path());
  }
  for (const auto& path : stale) {
    if (!std::filesystem::remove(path, error) && error) {
      throw TrajectoryFileError(path.string() + ": cannot remove it (" + error.message() + ")");
    }
  }
}

AgentDecision DescribeDecision(agents::Learner& learner, std::span<const float> clean,
                               std::span<const float> acted, int action, const env::EnvSpec& spec) {
  AgentDecision decision;
  const float* q = learner.QValuesOf(acted.data());  // what the agent's greedy choice sees
  decision.q_values.assign(q, q + learner.num_actions());
  decision.greedy_action = learner.GreedyAction(acted.data());
  decision.clean_action =
      action == decision.greedy_action ? learner.GreedyAction(clean.data()) : action;
  const auto columns = static_cast<std::size_t>(spec.obs_features);
  decision.perturbation.assign(static_cast<std::size_t>(spec.obs_rows),
                               std::vector<double>(columns, 0.0));
  for (std::size_t i = 0; i < acted.size() && i < clean.size() && columns > 0; ++i) {
    decision.perturbation[i / columns][i % columns] =
        static_cast<double>(acted[i]) - static_cast<double>(clean[i]);
  }
  return decision;
}

EpisodeRecorder::EpisodeRecorder(std::filesystem::path dir, const ExperimentConfig& config,
                                 const RecordingSource& source, std::int64_t every)
    : dir_(std::move(dir)), header_(RecordingHeader(config, source)), every_(every) {
  if (every_ < 1) throw std::invalid_argument("EpisodeRecorder: every must be >= 1");
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (error) {
    throw TrajectoryFileError(dir_.string() + ": cannot create the recording directory (" +
                              error.message() + ")");
  }
}

EpisodeRecorder::~EpisodeRecorder() = default;

void EpisodeRecorder::BeginEpisode(std::int64_t index, env::Env& env,
                                   const env::ResetResult& reset) {
  writer_.reset();  // an episode left unfinished is not kept
  if (index % every_ != 0) return;
  episode_ = index;
  t_ = 0;
  header_["recording"]["episode"] = index;
  writer_ = std::make_unique<TrajectoryWriter>(RecordingPath(dir_, index).string());
  writer_->WriteHeader(header_);
  // The record's episode is the run's index; `seeded` says whether the reset was given a seed,
  // which only the run's first reset is.
  writer_->Write(MakeResetRecord(Simulator(env), reset, static_cast<int>(index), index == 0));
}

void EpisodeRecorder::Step(env::Env& env, const env::StepResult& result, int action,
                           AgentDecision decision) {
  if (!writer_) return;
  TrajectoryRecord record =
      MakeStepRecord(Simulator(env), result, static_cast<int>(episode_), ++t_, action);
  record.clean_reward = result.clean_reward;
  record.agent = std::move(decision);
  writer_->Write(record);
}

void EpisodeRecorder::EndEpisode() {
  if (!writer_) return;
  writer_->Commit();
  writer_.reset();
}

}  // namespace fullcycle::lib
