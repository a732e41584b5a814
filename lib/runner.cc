// The training loop: act (after the observation hook), step, store, update, account metrics.
#include "lib/runner.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "agents/checkpoint.h"
#include "attacks/attack_set.h"
#include "env/highway_env.h"
#include "lib/csv.h"
#include "lib/progress.h"
#include "lib/version.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kSummaryFile = "summary.csv";
constexpr std::int64_t kDefaultStepFactor = 20;  // max env steps = factor x (warmup + updates)

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string IsoTimeNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

void WriteTextAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": write failed");
  }
  fs::rename(tmp, path);
}

void PrepareRunDir(const RunOptions& options) {
  if (fs::exists(options.out_dir / kSummaryFile) && !options.force) {
    throw RunDirError(options.out_dir.string() +
                      ": holds a finished run (summary.csv); use --force to overwrite or --out "
                      "to choose another directory");
  }
  std::error_code error;
  fs::create_directories(options.out_dir / "checkpoints", error);
  if (error) throw RunDirError(options.out_dir.string() + ": cannot create: " + error.message());
  fs::remove(options.out_dir / kSummaryFile, error);
}

std::string ResolvedConfigText(const ExperimentConfig& config) {
  std::string text = "# Resolved by fullcycle-train " + std::string(kVersion) + " (commit " +
                     GitCommit() + "), started " + IsoTimeNow() + ".\n# Source: " + config.file +
                     "; every default is filled in. Loadable as a config.\n";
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
      .Add(e.crashed)
      .Add(e.success)
      .Add(wall_seconds);
  csv.EndRow();
}

void WriteSummary(const fs::path& path, const RunOutcome& outcome) {
  const fs::path tmp = path.string() + ".tmp";
  {
    CsvWriter csv(tmp.string(), SummaryColumns());
    const RunMetrics& m = outcome.metrics;
    csv.Add(m.alp);
    if (m.fse) {
      csv.Add(*m.fse);
    } else {
      csv.AddEmpty();
    }
    csv.Add(m.asp).Add(m.rr).Add(m.sr).Add(m.episodes).Add(m.crashes).Add(m.successes);
    csv.Add(m.mean_return).Add(outcome.env_steps).Add(outcome.updates);
    csv.Add(outcome.wall_seconds)
        .Add(outcome.wall_seconds > 0 ? static_cast<double>(outcome.updates) / outcome.wall_seconds
                                      : 0.0);
    csv.EndRow();
  }
  fs::rename(tmp, path);
}

std::string Status(const RunMetrics& m) {
  char text[128];
  std::snprintf(text, sizeof text, "%lld episodes, SR %.1f%%, ASP %.2f m/s",
                static_cast<long long>(m.episodes), m.sr, m.asp);
  return text;
}

}  // namespace

RunHooks WithConfiguredAttacks(const ExperimentConfig& config, const RunHooks& hooks) {
  RunHooks out;
  out.env_wrappers = attacks::BuildEnvWrappers(config.attacks, config.seed);
  for (const auto& wrap : hooks.env_wrappers) out.env_wrappers.push_back(wrap);
  out.perturb_observation = hooks.perturb_observation;
  return out;
}

ObservationHook CombinedObservationHook(const ExperimentConfig& config, const RunHooks& hooks,
                                        const env::EnvSpec& spec) {
  ObservationHook attack = attacks::BuildObservationHook(config.attacks, config.seed, spec);
  if (!attack) return hooks.perturb_observation;
  if (!hooks.perturb_observation) return attack;
  return
      [attack, extra = hooks.perturb_observation](agents::Learner& learner, std::span<float> obs) {
        attack(learner, obs);
        extra(learner, obs);
      };
}

const std::vector<std::string>& EpisodeColumns() {
  static const std::vector<std::string> columns = {
      "episode",      "phase",     "steps",       "return",
      "clean_return", "mean_loss", "mean_speed",  "reasonable_actions",
      "crashed",      "success",   "wall_seconds"};
  return columns;
}

const std::vector<std::string>& SummaryColumns() {
  static const std::vector<std::string> columns = {"alp",
                                                   "fse",
                                                   "asp",
                                                   "rr",
                                                   "sr",
                                                   "episodes",
                                                   "crashes",
                                                   "successes",
                                                   "mean_return",
                                                   "env_steps",
                                                   "updates",
                                                   "wall_seconds",
                                                   "updates_per_second"};
  return columns;
}

fs::path DefaultRunDir(const ExperimentConfig& config) {
  return fs::path("runs") / (config.name + "-" + std::to_string(config.seed));
}

RunOutcome RunTraining(const ExperimentConfig& config, const RunOptions& options,
                       const RunHooks& hooks) {
  PrepareRunDir(options);
  WriteTextAtomically(options.out_dir / "config.yaml", ResolvedConfigText(config));
  auto log = spdlog::basic_logger_mt("run:" + options.out_dir.string(),
                                     (options.out_dir / "train.log").string(), true);
  log->set_pattern("%Y-%m-%d %H:%M:%S.%e %l %v");
  log->flush_on(spdlog::level::info);
  log->info("fullcycle-train {} (commit {}), config {}, seed {}", kVersion, GitCommit(),
            config.file, config.seed);

  const RunHooks all_hooks = WithConfiguredAttacks(config, hooks);
  std::unique_ptr<env::Env> env = std::make_unique<env::HighwayEnv>(config.env.config);
  for (const auto& wrap : all_hooks.env_wrappers) env = wrap(std::move(env));
  const env::EnvSpec spec = env->Spec();
  const auto perturb = CombinedObservationHook(config, all_hooks, spec);
  agents::Learner learner(config.agent, spec.ObsSize(), spec.num_actions, config.seed);
  MetricsAccumulator metrics(config.run.success_rule);
  CsvWriter episodes_csv((options.out_dir / "episodes.csv").string(), EpisodeColumns());
  ProgressLine progress(options.quiet);

  const std::int64_t updates_total = config.agent.updates;
  const std::int64_t max_steps =
      config.run.max_env_steps > 0
          ? config.run.max_env_steps
          : kDefaultStepFactor * (config.agent.warmup + config.agent.updates);
  const auto start = Clock::now();
  auto episode_start = start;

  env::ResetResult reset = env->Reset(config.seed);
  std::vector<float> obs = std::move(reset.obs);
  std::vector<float> acting_obs(obs.size());
  // With store_perturbed, s' is perturbed right after the step, stored, and acted on next.
  const bool store_perturbed = perturb && attacks::StoresPerturbedObservations(config.attacks);
  std::vector<float> next_acting_obs;
  bool next_acting_ready = false;
  int target_lane = reset.info.target_lane;
  std::int64_t steps = 0;
  while (learner.updates_done() < updates_total) {
    if (steps >= max_steps) {
      throw std::runtime_error(
          "stopped after " + std::to_string(steps) +
          " env steps without finishing the update budget (run.max_env_steps)");
    }
    if (next_acting_ready) {
      acting_obs.swap(next_acting_obs);
      next_acting_ready = false;
    } else {
      acting_obs = obs;
      if (perturb) perturb(learner, acting_obs);
    }
    const int action = learner.Act(acting_obs.data(), true);
    env::StepResult result = env->Step(action);
    ++steps;
    const float* stored_obs = obs.data();
    const float* stored_next_obs = result.obs.data();
    if (store_perturbed) {
      next_acting_obs = result.obs;
      perturb(learner, next_acting_obs);
      stored_obs = acting_obs.data();
      stored_next_obs = next_acting_obs.data();
    }
    learner.Observe({stored_obs, action, static_cast<float>(result.reward), stored_next_obs,
                     result.terminated});

    StepSample sample;
    sample.reasonable = IsReasonableAction(action, target_lane, result.info.lanes_count,
                                           result.info.rewards.on_road == 1.0);
    sample.speed = result.info.speed;
    sample.reward = result.reward;
    sample.clean_reward = result.clean_reward;
    if (learner.ReadyToLearn()) {
      sample.post_warmup = true;
      const agents::UpdateMetrics update = learner.Update();
      sample.loss = update.loss;
      if (config.run.checkpoint_every > 0 &&
          learner.updates_done() % config.run.checkpoint_every == 0) {
        agents::SaveCheckpoint(learner,
                               (options.out_dir / "checkpoints" /
                                ("update_" + std::to_string(learner.updates_done()) + ".pt"))
                                   .string());
      }
    }
    metrics.AddStep(sample);
    target_lane = result.info.target_lane;

    const bool clear_road = config.run.success_rule == SuccessRule::kClearRoad &&
                            sample.post_warmup && RoadClear(result.obs, spec.obs_features);
    if (result.terminated || result.truncated || clear_road) {
      const EpisodeSummary episode =
          metrics.EndEpisode(result.truncated, result.info.crashed, clear_road);
      WriteEpisodeRow(episodes_csv, episode, Seconds(episode_start));
      episode_start = Clock::now();
      reset = env->Reset(std::nullopt);
      obs = std::move(reset.obs);
      target_lane = reset.info.target_lane;
    } else {
      obs = std::move(result.obs);
      next_acting_ready = store_perturbed;
    }
    progress.Update(learner.updates_done(), updates_total,
                    [&metrics] { return Status(metrics.Metrics()); });
  }
  progress.Finish();

  RunOutcome outcome;
  outcome.metrics = metrics.Metrics();
  outcome.updates = learner.updates_done();
  outcome.env_steps = steps;
  outcome.wall_seconds = Seconds(start);
  agents::SaveCheckpoint(learner, (options.out_dir / "model.pt").string());
  WriteSummary(options.out_dir / kSummaryFile, outcome);
  log->info("finished: {} updates, {} env steps, {} episodes, {:.1f} s; ALP {} RR {} SR {} ASP {}",
            outcome.updates, outcome.env_steps, outcome.metrics.episodes, outcome.wall_seconds,
            outcome.metrics.alp, outcome.metrics.rr, outcome.metrics.sr, outcome.metrics.asp);
  spdlog::drop(log->name());
  return outcome;
}

}  // namespace fullcycle::lib
