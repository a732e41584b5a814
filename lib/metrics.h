// The paper's five robustness metrics (ALP, FSE, ASP, RR, SR) over a stream of episodes, counted
// only after warm-up ("excluding the buffer pool").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "agents/agent_config.h"
#include "env/state_io.h"

namespace fullcycle::lib {

// When an episode counts as a success.
enum class SuccessRule {
  kPaper,      // reaches the time limit with no collision and no unreasonable action
  kClearRoad,  // the authors' code: ends once observation rows 1 and 2 are empty
};
inline constexpr std::array<agents::EnumName<SuccessRule>, 2> kSuccessRuleNames = {{
    {"paper", SuccessRule::kPaper},
    {"clear_road", SuccessRule::kClearRoad},
}};
std::string_view SuccessRuleName(SuccessRule rule);
std::optional<SuccessRule> SuccessRuleFromName(std::string_view name);

// An action is unreasonable if it is LANE_LEFT while the ego's target lane is the leftmost
// lane, LANE_RIGHT while it is the rightmost lane, or if the ego is off the road after it.
bool IsReasonableAction(int action, int target_lane_before, int lanes_count, bool on_road_after);

// What one env step contributes.
struct StepSample {
  bool post_warmup = false;  // the learner had started learning when this step was taken
  bool reasonable = true;
  bool on_road = true;         // the ego is on the road after the step
  double speed = 0.0;          // [m/s] ego speed after the step
  double reward = 0.0;         // the reward the learner sees (attacked, if attacks are on)
  double clean_reward = 0.0;   // the env's reward before any reward attack
  std::optional<double> loss;  // the update's loss, if an update followed this step
};

// One finished episode; counted quantities cover its post-warm-up steps only (all steps for a
// warm-up episode, which does not count).
struct EpisodeSummary {
  std::int64_t index = 0;  // 0-based over the run
  bool counted = false;    // has post-warm-up steps ("train" phase)
  std::int64_t steps = 0;
  double episode_return = 0.0;
  double clean_return = 0.0;
  double mean_loss = 0.0;   // over the steps with an update (0 if none)
  double mean_speed = 0.0;  // [m/s]
  std::int64_t reasonable_actions = 0;
  std::int64_t offroad_steps = 0;  // steps after which the ego was off the road
  bool crashed = false;
  bool truncated = false;  // reached the time limit
  bool success = false;
};

// The five metrics and the totals behind them.
struct RunMetrics {
  std::int64_t episodes = 0;  // counted episodes
  std::int64_t actions = 0;   // their steps
  std::int64_t reasonable_actions = 0;
  std::int64_t successes = 0;
  std::int64_t crashes = 0;
  double alp = 0.0;                 // mean actions per counted episode
  std::optional<std::int64_t> fse;  // 1-based index of the first successful counted episode
  double asp = 0.0;                 // [m/s] mean of the episodes' mean speeds
  double rr = 0.0;                  // [%] reasonable actions / actions
  double sr = 0.0;                  // [%] successes / episodes
  double mean_return = 0.0;         // over counted episodes
};

// Accumulates steps into episodes and episodes into the run metrics.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(SuccessRule rule) : rule_(rule) {}

  void AddStep(const StepSample& step);
  // Ends the current episode. `truncated` = reached the time limit, `crashed` = the ego
  // crashed, `clear_road` = ended by the clear-road rule.
  EpisodeSummary EndEpisode(bool truncated, bool crashed, bool clear_road);

  // Metrics over the counted episodes so far (an unfinished episode is not included).
  RunMetrics Metrics() const;
  // Steps taken in the unfinished episode.
  std::int64_t open_episode_steps() const { return current_.steps; }
  // Episodes ended so far (counted or not): the index the next one gets.
  std::int64_t episodes_ended() const { return next_index_; }

  // The run totals between two episodes, for resumable checkpoints. SaveState throws
  // std::logic_error while an episode is open (its steps would be lost).
  void SaveState(env::StateWriter& out) const;
  void LoadState(env::StateReader& in);

 private:
  SuccessRule rule_;
  EpisodeSummary current_;
  double loss_sum_ = 0.0;
  std::int64_t loss_count_ = 0;
  double speed_sum_ = 0.0;
  std::int64_t next_index_ = 0;
  RunMetrics totals_;  // sums; Metrics() turns them into means and rates
  double speed_mean_sum_ = 0.0;
  double return_sum_ = 0.0;
};

}  // namespace fullcycle::lib
