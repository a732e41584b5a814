// Replaying a seeded action sequence on the native highway env (what fullcycle-sim runs and the
// golden files' `replay` blocks describe).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "attacks/attack_set.h"
#include "env/config.h"
#include "env/types.h"
#include "lib/env_config_yaml.h"
#include "lib/json_text.h"
#include "lib/trajectory_record.h"

namespace fullcycle::lib {

// A replay that cannot run as asked (bad counts, an action outside 0..4, too few actions).
class ReplayError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What to replay: a golden file's `replay` block.
struct ReplaySpec {
  EnvSection env;                    // preset and effective config
  std::uint64_t seed = 0;            // the first reset's seed; later resets continue the stream
  int episodes = 1;                  // resets
  int steps = 40;                    // env steps per episode at most
  bool continue_after_done = false;  // run every episode to `steps` even after done
  std::vector<int> actions;          // consumed in order across episodes
  // Env decorators (reward capping, lane obstacles) over the simulator, in list order, seeded
  // from `seed`; observation attacks need an agent and are rejected. Empty for highway-env's
  // own recordings.
  std::vector<attacks::AttackConfig> attacks;
};

// highway-env's DiscreteMetaAction names, by action id.
inline constexpr std::array<const char*, env::kNumActions> kActionNames = {
    "LANE_LEFT", "IDLE", "LANE_RIGHT", "FASTER", "SLOWER"};

// The env step at which highway-env truncates: the first n with n * (1 / policy_frequency)
// accumulated in floating point >= duration (40 for highway-v0, 30 for highway-fast-v0).
int StepsToTruncation(const env::HighwayConfig& config);

// "0 LANE_LEFT, 1 IDLE, 2 LANE_RIGHT, 3 FASTER, 4 SLOWER".
std::string ActionList();

// Checks counts and actions; with continue_after_done also that exactly enough actions are
// given (episodes * steps). Throws ReplayError.
void ValidateReplaySpec(const ReplaySpec& spec);

using RecordSink = std::function<void(const TrajectoryRecord&)>;

// Runs the replay, passing each reset and step record to `sink` as it happens. Episode k resets
// (seeded with spec.seed only for k = 0), then steps until terminated or truncated (unless
// continue_after_done) or `steps` steps. Throws ReplayError (before any record for a bad spec;
// mid-run, naming how many actions were needed, if the actions run out).
void Replay(const ReplaySpec& spec, const RecordSink& sink);
// All the records of a replay.
std::vector<TrajectoryRecord> Replay(const ReplaySpec& spec);

// The `replay` block: {preset, env, seed, episodes, steps, continue_after_done, actions}.
Json ReplaySpecToJson(const ReplaySpec& spec);
// Parses a `replay` block; `env` is read like a config's `env:` section (highway-env keys over
// the preset's defaults). Throws ConfigError naming `file` and the key.
ReplaySpec ReplaySpecFromJson(const Json& replay, const std::string& file);

}  // namespace fullcycle::lib
