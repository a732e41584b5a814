// The training loop: act (after the observation hook), step, store, update, account metrics;
// checkpoints between episodes, resume from them.
#include "lib/training_run.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "agents/atomic_file.h"
#include "agents/small_gemm.h"
#include "env/certified_pow.h"
#include "env/highway_env.h"
#include "env/state_io.h"
#include "lib/stop_signal.h"
#include "lib/version.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kDefaultStepFactor = 20;  // max env steps = factor x (warmup + updates)
// The carried-state lists of a resumable checkpoint.
constexpr const char* kEnvState = "env";
constexpr const char* kAttackState = "observation_attacks";
constexpr const char* kMetricsState = "metrics";
constexpr const char* kLoopState = "loop";

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The instruction-set paths the run computes with (the learner's products and the simulator's
// pow kernels): results are reproducible for the same paths.
std::string KernelDescription() {
  return std::string("learner products ") + agents::GemmPathName(agents::ActiveGemmPath()) +
         ", simulator pow " + env::PowPathName(env::AutoPowPath());
}

std::string IsoTimeNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

std::string ResolvedConfigText(const ExperimentConfig& config) {
  std::string text =
      "# Resolved by fullcycle-train " + std::string(kVersion) + " (commit " + GitCommit() +
      "), started " + IsoTimeNow() + ".\n# Source: " + config.file +
      "; every default is filled in. Loadable as a config.\n# Kernels: " + KernelDescription() +
      ".\n";
  return text + JsonToYamlText(ExperimentToJson(config));
}

// True when rows 1 and 2 of the observation are all zero (the authors' success rule).
bool RoadClear(const std::vector<float>& obs, int features) {
  for (int i = features; i < 3 * features && i < static_cast<int>(obs.size()); ++i) {
    if (obs[static_cast<std::size_t>(i)] != 0.0f) return false;
  }
  return true;
}

void WriteEpisodeRow(CsvWriter& csv, const EpisodeSummary& e, double wall_seconds) {
  csv.Add(e.index)
      .Add(std::string(e.counted ? "train" : "warmup"))
      .Add(e.steps)
      .Add(e.episode_return)
      .Add(e.clean_return)
      .Add(e.mean_loss)
      .Add(e.mean_speed)
      .Add(e.reasonable_actions)
      .Add(e.offroad_steps)
      .Add(e.crashed)
      .Add(e.truncated)
      .Add(e.success)
      .Add(wall_seconds);
  csv.EndRow();
}

void WriteSummary(const fs::path& path, const RunOutcome& outcome) {
  const fs::path tmp = path.string() + ".tmp";
  {
    CsvWriter csv(tmp.string(), SummaryColumns());
    AddMetricCells(csv, outcome.metrics).Add(outcome.env_steps).Add(outcome.updates);
    csv.Add(outcome.wall_seconds)
        .Add(outcome.wall_seconds > 0 ? static_cast<double>(outcome.updates) / outcome.wall_seconds
                                      : 0.0);
    csv.EndRow();
  }
  agents::SyncFile(tmp);
  fs::rename(tmp, path);
}

std::string Status(const RunMetrics& m) {
  char text[128];
  std::snprintf(text, sizeof text, "%lld episodes, SR %.1f%%, ASP %.2f m/s",
                static_cast<long long>(m.episodes), m.sr, m.asp);
  return text;
}

std::unique_ptr<env::Env> BuildEnv(const ExperimentConfig& config, const RunHooks& hooks) {
  std::unique_ptr<env::Env> env = std::make_unique<env::HighwayEnv>(config.env.config);
  for (const auto& wrap : WithConfiguredAttacks(config, hooks).env_wrappers) {
    env = wrap(std::move(env));
  }
  return env;
}

std::unique_ptr<EpisodeRecorder> MakeRecorder(const RunDir& dir, const ExperimentConfig& config,
                                              std::int64_t every) {
  if (every <= 0) return nullptr;
  return std::make_unique<EpisodeRecorder>(dir.Recordings(), config,
                                           RecordingSource{"fullcycle-train", ""}, every);
}

std::shared_ptr<spdlog::logger> OpenLog(const RunDir& dir) {
  auto log = spdlog::basic_logger_mt("run:" + dir.root.string(), dir.Log().string(), false);
  log->set_pattern("%Y-%m-%d %H:%M:%S.%e %l %v");
  log->flush_on(spdlog::level::info);
  return log;
}

// Says a line on stderr (as fullcycle-train) and in the log.
void Announce(spdlog::logger& log, spdlog::level::level_enum level, const std::string& line) {
  std::fprintf(stderr, "fullcycle-train: %s\n", line.c_str());
  log.log(level, line);
}

}  // namespace

TrainingRun::TrainingRun(const ExperimentConfig& config, const RunOptions& options,
                         const RunHooks& hooks)
    : config_(config),
      options_(options),
      dir_{options.out_dir},
      checkpoints_(PrepareRunDir(dir_, config, options.force)),
      log_(OpenLog(dir_)),
      env_(BuildEnv(config, hooks)),
      spec_(env_->Spec()),
      chain_(attacks::BuildObservationChain(config.attacks, config.seed, spec_)),
      perturb_(CombineHooks(attacks::AsHook(chain_), hooks.perturb_observation)),
      store_perturbed_(perturb_ && attacks::StoresPerturbedObservations(config.attacks)),
      learner_(config.agent, spec_.ObsSize(), spec_.num_actions, config.seed),
      metrics_(config.run.success_rule),
      progress_(options.quiet),
      max_steps_(config.run.max_env_steps > 0
                     ? config.run.max_env_steps
                     : kDefaultStepFactor * (config.agent.warmup + config.agent.updates)),
      start_(Clock::now()),
      episode_start_(start_),
      last_checkpoint_time_(start_),
      recorder_(MakeRecorder(dir_, config, options.record_every)) {
  log_->info("fullcycle-train {} (commit {}), config {}, seed {}; kernels: {}", kVersion,
             GitCommit(), config.file, config.seed, KernelDescription());
}

TrainingRun::~TrainingRun() { spdlog::drop(log_->name()); }

RunOutcome TrainingRun::Run() {
  try {
    if (!Resume()) StartFresh();
    while (learner_.updates_done() < config_.agent.updates) Step();
    progress_.Finish();
    return Finish();
  } catch (const RunDirError&) {
    throw;
  } catch (const RunInterrupted&) {
    throw;
  } catch (const std::exception& error) {
    progress_.Finish();
    RecordFailure(error.what());
    throw;
  }
}

// failed.txt and the log say why the run stopped (best effort: the disk may be what failed).
void TrainingRun::RecordFailure(const std::string& reason) {
  log_->error(reason);
  std::ofstream out(dir_.Failure(), std::ios::trunc);
  out << reason << '\n';
}

void TrainingRun::StartFresh() {
  agents::WriteFileAtomically(dir_.Config(), ResolvedConfigText(config_));
  episodes_csv_ = std::make_unique<CsvWriter>(dir_.Episodes().string(), EpisodeColumns());
  BeginEpisode(env_->Reset(config_.seed));
}

// The newest checkpoint that loads; false (start from zero) if the run has none yet.
bool TrainingRun::Resume() {
  if (checkpoints_.empty()) {
    if (fs::exists(dir_.Episodes())) {
      Announce(*log_, spdlog::level::info,
               dir_.root.string() + ": unfinished run without a checkpoint: starting over");
    }
    return false;
  }
  for (const CheckpointFile& file : checkpoints_) {
    try {
      TryResume(file);
      Announce(*log_, spdlog::level::info,
               "resuming from update " + std::to_string(learner_.updates_done()) + " (" +
                   std::to_string(metrics_.episodes_ended()) + " episodes, " + file.path.string() +
                   ")");
      return true;
    } catch (const std::exception& error) {
      Announce(*log_, spdlog::level::warn,
               std::string(error.what()) + ": not resuming from it, trying an older one");
    }
  }
  throw RunDirError(dir_.root.string() + ": no checkpoint of this run loads (see above); use " +
                    "--force to start over");
}

void TrainingRun::TryResume(const CheckpointFile& file) {
  Restore(agents::LoadResumeCheckpoint(learner_, file.path.string()));
  if (!TruncateCsvRows(dir_.Episodes(), metrics_.episodes_ended())) {
    throw std::runtime_error(file.path.string() + ": episodes.csv has fewer than its " +
                             std::to_string(metrics_.episodes_ended()) + " rows");
  }
  std::error_code error;
  fs::remove(dir_.Failure(), error);
  episodes_csv_ = std::make_unique<CsvWriter>(dir_.Episodes().string(), EpisodeColumns(),
                                              CsvWriter::Mode::kAppend);
  last_checkpoint_updates_ = learner_.updates_done();
  last_checkpoint_episodes_ = metrics_.episodes_ended();
  last_checkpoint_ = file.path.string();
  progress_.SetStartingPoint(learner_.updates_done());
  BeginEpisode(env_->Reset(std::nullopt));
}

void TrainingRun::BeginEpisode(env::ResetResult reset) {
  if (recorder_) recorder_->BeginEpisode(metrics_.episodes_ended(), *env_, reset);
  obs_ = std::move(reset.obs);
  target_lane_ = reset.info.target_lane;
  next_acting_ready_ = false;
  episode_start_ = Clock::now();
}

void TrainingRun::Step() {
  if (steps_ >= max_steps_) {
    throw std::runtime_error("stopped after " + std::to_string(steps_) +
                             " env steps without finishing the update budget (run.max_env_steps)");
  }
  const int action = ChooseAction();
  AgentDecision decision = DescribeIfRecording(action);
  env::StepResult result = env_->Step(action);
  ++steps_;
  if (recorder_) recorder_->Step(*env_, result, action, std::move(decision));
  Store(result, action);
  const StepSample sample = Learn(result, action);
  metrics_.AddStep(sample);
  target_lane_ = result.info.target_lane;
  const bool clear_road = config_.run.success_rule == SuccessRule::kClearRoad &&
                          sample.post_warmup && RoadClear(result.obs, spec_.obs_features);
  if (result.terminated || result.truncated || clear_road) {
    EndEpisode(result, clear_road);
  } else {
    obs_ = std::move(result.obs);
    next_acting_ready_ = store_perturbed_;
  }
  progress_.Update(learner_.updates_done(), config_.agent.updates,
                   [this] { return Status(metrics_.Metrics()); });
}

int TrainingRun::ChooseAction() {
  if (next_acting_ready_) {
    acting_obs_.swap(next_acting_obs_);
    next_acting_ready_ = false;
  } else {
    acting_obs_ = obs_;
    if (perturb_) perturb_(learner_, acting_obs_);
  }
  return learner_.Act(acting_obs_.data(), true);
}

// The decision for the recording, before the step's update changes the network.
AgentDecision TrainingRun::DescribeIfRecording(int action) {
  if (!recorder_ || !recorder_->recording()) return {};
  return DescribeDecision(learner_, obs_, acting_obs_, action, spec_);
}

void TrainingRun::Store(const env::StepResult& result, int action) {
  const float* stored_obs = obs_.data();
  const float* stored_next_obs = result.obs.data();
  if (store_perturbed_) {
    next_acting_obs_ = result.obs;
    perturb_(learner_, next_acting_obs_);
    stored_obs = acting_obs_.data();
    stored_next_obs = next_acting_obs_.data();
  }
  learner_.Observe(
      {stored_obs, action, static_cast<float>(result.reward), stored_next_obs, result.terminated});
}

StepSample TrainingRun::Learn(const env::StepResult& result, int action) {
  StepSample sample;
  sample.on_road = result.info.rewards.on_road == 1.0;
  sample.reasonable =
      IsReasonableAction(action, target_lane_, result.info.lanes_count, sample.on_road);
  sample.speed = result.info.speed;
  sample.reward = result.reward;
  sample.clean_reward = result.clean_reward;
  if (learner_.ReadyToLearn()) {
    sample.post_warmup = true;
    const agents::UpdateMetrics update = learner_.Update();
    CheckUpdate(update);
    sample.loss = update.loss;
  }
  return sample;
}

void TrainingRun::EndEpisode(const env::StepResult& result, bool clear_road) {
  const EpisodeSummary episode =
      metrics_.EndEpisode(result.truncated, result.info.crashed, clear_road);
  WriteEpisodeRow(*episodes_csv_, episode, Seconds(episode_start_));
  if (recorder_) recorder_->EndEpisode();
  // Between two episodes: the only place a checkpoint is complete.
  const int signal = StopRequested();
  if (CheckpointDue() || signal != 0) WriteCheckpoint();
  if (signal != 0) {
    const std::string line = std::string(signal == SIGINT ? "SIGINT" : "SIGTERM") +
                             ": stopped at update " + std::to_string(learner_.updates_done()) +
                             ", checkpoint " + last_checkpoint_ +
                             "; run the same command again to resume";
    log_->warn(line);
    throw RunInterrupted(line);
  }
  BeginEpisode(env_->Reset(std::nullopt));
}

bool TrainingRun::CheckpointDue() const {
  const std::int64_t every = config_.run.checkpoint_every;
  const bool by_count =
      every > 0 && learner_.updates_done() / every > last_checkpoint_updates_ / every;
  const double minutes = config_.run.checkpoint_minutes;
  const bool by_time = minutes > 0 && Seconds(last_checkpoint_time_) >= 60.0 * minutes;
  return by_count || by_time;
}

void TrainingRun::WriteCheckpoint() {
  if (metrics_.episodes_ended() == last_checkpoint_episodes_) return;  // this one is written
  CheckParameters();
  agents::SyncFile(dir_.Episodes());  // its rows first: a resume truncates to the count
  const fs::path path = CheckpointPath(dir_, learner_.updates_done(), metrics_.episodes_ended());
  agents::SaveResumeCheckpoint(learner_, Carried(), path.string());
  PruneCheckpoints(dir_, config_.run.keep_checkpoints);
  last_checkpoint_updates_ = learner_.updates_done();
  last_checkpoint_episodes_ = metrics_.episodes_ended();
  last_checkpoint_time_ = Clock::now();
  last_checkpoint_ = path.string();
  log_->info("checkpoint {} ({} updates, {} env steps)", path.string(), learner_.updates_done(),
             steps_);
}

void TrainingRun::CheckUpdate(const agents::UpdateMetrics& update) const {
  if (!std::isfinite(update.loss)) Diverged("the loss is " + std::to_string(update.loss));
  if (!std::isfinite(update.q_mean)) Diverged("a Q-value is not finite");
}

void TrainingRun::CheckParameters() const {
  if (!torch::isfinite(learner_.online_values()).all().item<bool>()) {
    Diverged("a parameter of the online network is not finite");
  }
}

void TrainingRun::Diverged(const std::string& what) const {
  throw DivergenceError("diverged at update " + std::to_string(learner_.updates_done()) + ": " +
                        what + "; last good checkpoint: " +
                        (last_checkpoint_.empty() ? std::string("none") : last_checkpoint_));
}

agents::CarriedState TrainingRun::Carried() const {
  agents::CarriedState carried;
  env::StateWriter env_state;
  env_->SaveCarriedState(env_state);
  carried[kEnvState] = env_state.words();
  env::StateWriter attack_state;
  if (chain_) chain_->SaveCarriedState(attack_state);
  carried[kAttackState] = attack_state.words();
  env::StateWriter metrics_state;
  metrics_.SaveState(metrics_state);
  carried[kMetricsState] = metrics_state.words();
  env::StateWriter loop;
  loop.PutInt(steps_);
  loop.PutDouble(WallSeconds());
  carried[kLoopState] = loop.words();
  return carried;
}

void TrainingRun::Restore(const agents::CarriedState& carried) {
  const auto list = [&carried](const char* name) -> const std::vector<std::uint64_t>& {
    const auto it = carried.find(name);
    if (it == carried.end()) throw env::StateFormatError(std::string("no carried state ") + name);
    return it->second;
  };
  env::StateReader env_state(list(kEnvState), kEnvState);
  env_->LoadCarriedState(env_state);
  env_state.Finish();
  env::StateReader attack_state(list(kAttackState), kAttackState);
  if (chain_) chain_->LoadCarriedState(attack_state);
  attack_state.Finish();
  env::StateReader metrics_state(list(kMetricsState), kMetricsState);
  metrics_.LoadState(metrics_state);
  metrics_state.Finish();
  env::StateReader loop(list(kLoopState), kLoopState);
  steps_ = loop.GetInt(0, max_steps_);
  wall_before_ = loop.GetDouble();
  loop.Finish();
}

RunOutcome TrainingRun::Finish() {
  CheckParameters();
  RunOutcome outcome;
  outcome.metrics = metrics_.Metrics();
  outcome.updates = learner_.updates_done();
  outcome.env_steps = steps_;
  outcome.wall_seconds = WallSeconds();
  agents::SaveCheckpoint(learner_, dir_.Model().string());
  WriteSummary(dir_.Summary(), outcome);
  // A finished run needs no resumable checkpoint (keep_checkpoints 0 keeps them all).
  if (config_.run.keep_checkpoints > 0) {
    for (const CheckpointFile& file : ListCheckpoints(dir_)) fs::remove(file.path);
  }
  log_->info("finished: {} updates, {} env steps, {} episodes, {:.1f} s; ALP {} RR {} SR {} ASP {}",
             outcome.updates, outcome.env_steps, outcome.metrics.episodes, outcome.wall_seconds,
             outcome.metrics.alp, outcome.metrics.rr, outcome.metrics.sr, outcome.metrics.asp);
  return outcome;
}

double TrainingRun::WallSeconds() const { return wall_before_ + Seconds(start_); }

}  // namespace fullcycle::lib
