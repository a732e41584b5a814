// One record of a trajectory file (the schema of highway/golden/*.jsonl): a `reset` or a `step`
// with the observation, reward, flags, info, clock, RNG state and every vehicle's state, and in
// the recordings of an agent (docs/viewer.md) the decision behind each step.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "env/highway_env.h"
#include "env/numpy_rng.h"
#include "env/types.h"
#include "lib/json_text.h"

namespace fullcycle::lib {

// A vehicle's recorded state (highway-env attribute names).
struct VehicleRecord {
  bool is_ego = false;   // the ego writes speed_index, traffic writes delta and timer
  double x = 0.0;        // [m]
  double y = 0.0;        // [m]
  double heading = 0.0;  // [rad]
  double speed = 0.0;    // [m/s]
  int lane = 0;          // closest lane id
  bool crashed = false;
  bool on_road = true;
  double steering = 0.0;      // [rad]
  double acceleration = 0.0;  // [m/s^2]
  int target_lane = 0;
  double target_speed = 0.0;  // [m/s]
  int speed_index = 0;        // ego only
  double delta = 0.0;         // traffic only: IDM exponent
  double timer = 0.0;         // traffic only: [s] lane-change timer
  // Traffic only: a stationary obstacle (the action attack's), written as "obstacle": true and
  // only then, so recordings without obstacles keep highway-env's schema.
  bool obstacle = false;
};

// What an agent's recording adds to a step record ("agent": {...}): the decision that chose the
// step's action, on the observation of the record before it.
struct AgentDecision {
  std::vector<double> q_values;  // Q_online(s, a) of the observation acted on, for each action
  int greedy_action = 0;         // the agent's greedy action on that observation
  // The action it would have taken on the clean observation: its greedy action there, or the
  // step's action when that was a random (epsilon) choice. Equal to `action` under no
  // observation attack.
  int clean_action = 0;
  // The observation acted on minus the clean one (rows x features; zeros under no attack).
  std::vector<std::vector<double>> perturbation;
};

enum class RecordType { kReset, kStep };

// A `reset` (one per episode, t = 0) or `step` record. Fields a type does not write are unused.
struct TrajectoryRecord {
  RecordType type = RecordType::kStep;
  int episode = 0;
  int t = 0;                             // env steps since the episode's reset
  bool seeded = false;                   // reset only: the reset was given the seed
  int action = 0;                        // step only
  std::vector<std::vector<double>> obs;  // rows x features, float32 values widened
  double reward = 0.0;                   // step only
  bool terminated = false;               // step only
  bool truncated = false;                // step only
  double info_speed = 0.0;               // [m/s] info["speed"]
  bool info_crashed = false;             // info["crashed"]
  int info_action = 0;                   // step only: info["action"]
  env::RewardTerms rewards;              // info["rewards"]
  env::NumpyRngState rng_state;          // reset only: rng_state_after_reset
  double time = 0.0;                     // [s]
  std::int64_t sim_steps = 0;            // simulation frames since reset
  VehicleRecord ego;
  std::vector<VehicleRecord> others;  // road order
  // Step only, agent recordings only: the environment's own reward (before a reward attack),
  // and the agent's decision.
  std::optional<double> clean_reward;
  std::optional<AgentDecision> agent;
};

// The reset record of `env` right after `env.Reset(...)` returned `result`.
TrajectoryRecord MakeResetRecord(const env::HighwayEnv& env, const env::ResetResult& result,
                                 int episode, bool seeded);
// The step record of `env` right after the t-th `env.Step(action)` returned `result`.
TrajectoryRecord MakeStepRecord(const env::HighwayEnv& env, const env::StepResult& result,
                                int episode, int t, int action);

// The record as a JSON object with the golden files' keys, in their order (a recording's
// clean_reward after reward, its agent block last).
Json RecordToJson(const TrajectoryRecord& record);
// Parses a record object; throws std::runtime_error naming `where` and the missing or
// mistyped key. The recordings' keys (obstacle, clean_reward, agent) are optional.
TrajectoryRecord RecordFromJson(const Json& object, const std::string& where);

}  // namespace fullcycle::lib
