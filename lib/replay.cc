// Replay of a seeded action sequence: resets, steps and episode ends as highway-env's recorder.
#include "lib/replay.h"

#include <memory>
#include <optional>
#include <variant>

#include "env/highway_env.h"
#include "env/types.h"
#include "lib/attack_config_yaml.h"

namespace fullcycle::lib {
namespace {

// Highest step count StepsToTruncation searches (a 1e6 s episode at 1 Hz is far beyond it).
constexpr int kMaxEpisodeSteps = 100'000'000;

// A `replay` field, type-checked by the config reader ("<file>: replay.<key>: ...").
template <typename T>
T ReadReplayField(const Json& replay, const YamlPath& path, const std::string& key) {
  const auto it = replay.find(key);
  if (it == replay.end()) path.Child(key).Fail("missing");
  return YamlCodec<T>::Read(JsonToYaml(*it), path.Child(key));
}

}  // namespace

int StepsToTruncation(const env::HighwayConfig& config) {
  const double step_time = 1.0 / config.policy_frequency;
  double time = 0.0;
  int steps = 0;
  while (!(time >= config.duration) && steps < kMaxEpisodeSteps) {
    time += step_time;
    ++steps;
  }
  return steps;
}

std::string ActionList() {
  std::string text;
  for (int i = 0; i < env::kNumActions; ++i) {
    text += (i ? ", " : "") + std::to_string(i) + " " + kActionNames[static_cast<std::size_t>(i)];
  }
  return text;
}

void ValidateReplaySpec(const ReplaySpec& spec) {
  for (std::size_t i = 0; i < spec.attacks.size(); ++i) {
    if (std::holds_alternative<attacks::ObservationAttackConfig>(spec.attacks[i].options)) {
      throw ReplayError("attacks[" + std::to_string(i) +
                        "]: an observation attack needs an agent; a replay of fixed actions "
                        "takes only env attacks (reward, action)");
    }
  }
  if (spec.episodes < 1) {
    throw ReplayError("episodes must be >= 1, got " + std::to_string(spec.episodes));
  }
  if (spec.steps < 1) throw ReplayError("steps must be >= 1, got " + std::to_string(spec.steps));
  for (std::size_t i = 0; i < spec.actions.size(); ++i) {
    const int action = spec.actions[i];
    if (action < 0 || action >= env::kNumActions) {
      throw ReplayError("action " + std::to_string(i + 1) + " is " + std::to_string(action) +
                        "; actions are " + ActionList());
    }
  }
  const auto needed = static_cast<std::int64_t>(spec.episodes) * spec.steps;
  if (spec.continue_after_done && static_cast<std::int64_t>(spec.actions.size()) < needed) {
    throw ReplayError("too few actions: " + std::to_string(spec.episodes) + " episode(s) of " +
                      std::to_string(spec.steps) + " steps, continued after done, need " +
                      std::to_string(needed) + ", got " + std::to_string(spec.actions.size()));
  }
}

void Replay(const ReplaySpec& spec, const RecordSink& sink) {
  ValidateReplaySpec(spec);
  std::unique_ptr<env::Env> wrapped = std::make_unique<env::HighwayEnv>(spec.env.config);
  for (const auto& wrap : attacks::BuildEnvWrappers(spec.attacks, spec.seed)) {
    wrapped = wrap(std::move(wrapped));
  }
  env::Env& env = *wrapped;
  const env::HighwayEnv& sim = *env.highway();  // the vehicles the records show
  std::size_t next_action = 0;
  for (int episode = 0; episode < spec.episodes; ++episode) {
    const bool seeded = episode == 0;
    const env::ResetResult reset =
        env.Reset(seeded ? std::optional<std::uint64_t>(spec.seed) : std::nullopt);
    sink(MakeResetRecord(sim, reset, episode, seeded));
    for (int t = 1; t <= spec.steps; ++t) {
      if (next_action == spec.actions.size()) {
        throw ReplayError("too few actions: " + std::to_string(spec.actions.size()) +
                          " given, but episode " + std::to_string(episode) + " goes on to step " +
                          std::to_string(t) + " (at least " + std::to_string(next_action + 1) +
                          " needed)");
      }
      const int action = spec.actions[next_action++];
      const env::StepResult step = env.Step(action);
      sink(MakeStepRecord(sim, step, episode, t, action));
      if ((step.terminated || step.truncated) && !spec.continue_after_done) break;
    }
  }
}

std::vector<TrajectoryRecord> Replay(const ReplaySpec& spec) {
  std::vector<TrajectoryRecord> records;
  Replay(spec, [&records](const TrajectoryRecord& record) { records.push_back(record); });
  return records;
}

Json ReplaySpecToJson(const ReplaySpec& spec) {
  Json replay = {{"preset", spec.env.preset}, {"env", EnvConfigToJson(spec.env.config)},
                 {"seed", spec.seed},         {"episodes", spec.episodes},
                 {"steps", spec.steps},       {"continue_after_done", spec.continue_after_done},
                 {"actions", spec.actions}};
  if (!spec.attacks.empty()) replay["attacks"] = AttacksToJson(spec.attacks);
  return replay;
}

ReplaySpec ReplaySpecFromJson(const Json& replay, const std::string& file) {
  const YamlPath path(file, "replay");
  if (!replay.is_object()) path.Fail("expected an object");
  ReplaySpec spec;
  const auto preset = ReadReplayField<std::string>(replay, path, "preset");
  const auto env_it = replay.find("env");
  if (env_it == replay.end()) path.Child("env").Fail("missing");
  spec.env = ReadEnvSection(JsonToYaml(*env_it), file, preset);
  spec.seed = ReadReplayField<std::uint64_t>(replay, path, "seed");
  spec.episodes = ReadReplayField<int>(replay, path, "episodes");
  spec.steps = ReadReplayField<int>(replay, path, "steps");
  spec.continue_after_done = ReadReplayField<bool>(replay, path, "continue_after_done");
  spec.actions = ReadReplayField<std::vector<int>>(replay, path, "actions");
  if (const auto attacks_it = replay.find("attacks"); attacks_it != replay.end()) {
    spec.attacks = ReadAttacksSection(JsonToYaml(*attacks_it), file);
    CheckAttacksFitEnv(spec.attacks, spec.env.config, file);
  }
  try {
    ValidateReplaySpec(spec);
  } catch (const ReplayError& error) {
    path.Fail(error.what());
  }
  return spec;
}

}  // namespace fullcycle::lib
