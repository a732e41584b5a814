// The small plain interface every environment (and every decorator of one) speaks.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace fullcycle::env {

class HighwayEnv;
class StateReader;
class StateWriter;

// Meta-actions of highway-env's DiscreteMetaAction.
enum Action : int { kLaneLeft = 0, kIdle = 1, kLaneRight = 2, kFaster = 3, kSlower = 4 };

// Whether `action` is reasonable by the authors' lane rule (docs/authors-code.md §5): not
// LANE_LEFT while the ego's target lane is the leftmost (0), not LANE_RIGHT while it is the
// rightmost.
constexpr bool IsReasonableLaneAction(int action, int target_lane_before, int lanes_count) {
  return !(action == kLaneLeft && target_lane_before == 0) &&
         !(action == kLaneRight && target_lane_before == lanes_count - 1);
}

inline constexpr int kNumActions = 5;

// The four raw reward terms of highway-env's `_rewards` (unweighted).
struct RewardTerms {
  double collision = 0.0;   // 1 if the ego crashed
  double right_lane = 0.0;  // target lane id / max(lanes - 1, 1)
  double high_speed = 0.0;  // forward speed mapped by reward_speed_range, clipped to [0, 1]
  double on_road = 0.0;     // 1 if the ego is on the road
};

// highway-env's `info` dict.
struct Info {
  double speed = 0.0;  // [m/s] ego speed
  bool crashed = false;
  int action = -1;  // the action passed to step (-1 after reset)
  RewardTerms rewards;
  // Not in highway-env's info: the ego's target lane and the number of lanes, which the
  // reasonable-action metric needs (and decorators keep).
  int target_lane = 0;
  int lanes_count = 0;
};

// What reset returns.
struct ResetResult {
  std::vector<float> obs;  // row-major, rows x features
  Info info;
};

// What step returns. Terminated and truncated stay separate.
struct StepResult {
  std::vector<float> obs;     // row-major, rows x features
  double reward = 0.0;        // what the agent learns from (after any reward attack)
  double clean_reward = 0.0;  // the environment's own reward (decorators leave it alone)
  bool terminated = false;
  bool truncated = false;
  Info info;
};

// Shape and bounds of the observation and the number of actions.
struct EnvSpec {
  int obs_rows = 5;
  int obs_features = 5;
  float obs_low = -1.0f;  // lower bound of every entry (-inf when unbounded)
  float obs_high = 1.0f;  // upper bound of every entry (+inf when unbounded)
  int num_actions = kNumActions;
  int ObsSize() const { return obs_rows * obs_features; }
};

// The environment interface; decorators implement it too and override only what they change.
class Env {
 public:
  virtual ~Env() = default;
  // Starts an episode; a seed re-seeds the generator, none continues its stream.
  virtual ResetResult Reset(std::optional<std::uint64_t> seed) = 0;
  // Advances one policy step. Throws std::out_of_range for an action outside 0..4.
  virtual StepResult Step(int action) = 0;
  virtual EnvSpec Spec() const = 0;
  // An independent copy with the same configuration and state (random stream included).
  virtual std::unique_ptr<Env> Clone() const = 0;
  // The simulator underneath (decorators forward to what they wrap), or null if there is none.
  // Decorators that put vehicles on the road use its public interface.
  virtual HighwayEnv* highway() { return nullptr; }
  // What an unseeded Reset carries over (random streams, run-wide values): saved between two
  // episodes and loaded into a fresh env of the same config, the next Reset(nullopt) and all that
  // follows are as in the env it was saved from. Decorators add theirs to the wrapped env's.
  virtual void SaveCarriedState(StateWriter& out) const = 0;
  virtual void LoadCarriedState(StateReader& in) = 0;
};

}  // namespace fullcycle::env
