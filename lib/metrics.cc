// ALP, FSE, ASP, RR and SR as the FullCycle paper defines them (section 4.2).
#include "lib/metrics.h"

#include <limits>
#include <stdexcept>

#include "env/types.h"

namespace fullcycle::lib {

std::string_view SuccessRuleName(SuccessRule rule) {
  return agents::EnumToName(kSuccessRuleNames, rule);
}

std::optional<SuccessRule> SuccessRuleFromName(std::string_view name) {
  return agents::EnumFromName(kSuccessRuleNames, name);
}

bool IsReasonableAction(int action, int target_lane_before, int lanes_count, bool on_road_after) {
  return on_road_after && env::IsReasonableLaneAction(action, target_lane_before, lanes_count);
}

void MetricsAccumulator::AddStep(const StepSample& step) {
  if (step.post_warmup && !current_.counted) {
    // The episode counts from its first post-warm-up step on.
    current_ = EpisodeSummary{};
    current_.counted = true;
    loss_sum_ = 0.0;
    loss_count_ = 0;
    speed_sum_ = 0.0;
  }
  ++current_.steps;
  current_.episode_return += step.reward;
  current_.clean_return += step.clean_reward;
  if (step.reasonable) ++current_.reasonable_actions;
  if (!step.on_road) ++current_.offroad_steps;
  speed_sum_ += step.speed;
  if (step.loss) {
    loss_sum_ += *step.loss;
    ++loss_count_;
  }
}

EpisodeSummary MetricsAccumulator::EndEpisode(bool truncated, bool crashed, bool clear_road) {
  EpisodeSummary episode = current_;
  episode.index = next_index_++;
  episode.crashed = crashed;
  episode.truncated = truncated;
  episode.mean_speed = episode.steps > 0 ? speed_sum_ / static_cast<double>(episode.steps) : 0.0;
  episode.mean_loss = loss_count_ > 0 ? loss_sum_ / static_cast<double>(loss_count_) : 0.0;
  const bool all_reasonable = episode.reasonable_actions == episode.steps;
  episode.success = rule_ == SuccessRule::kPaper ? truncated && !crashed && all_reasonable
                                                 : clear_road && !crashed;
  if (episode.counted) {
    ++totals_.episodes;
    totals_.actions += episode.steps;
    totals_.reasonable_actions += episode.reasonable_actions;
    if (episode.crashed) ++totals_.crashes;
    if (episode.success) {
      ++totals_.successes;
      if (!totals_.fse) totals_.fse = totals_.episodes;
    }
    speed_mean_sum_ += episode.mean_speed;
    return_sum_ += episode.episode_return;
  }
  current_ = EpisodeSummary{};
  loss_sum_ = 0.0;
  loss_count_ = 0;
  speed_sum_ = 0.0;
  return episode;
}

void MetricsAccumulator::SaveState(env::StateWriter& out) const {
  if (current_.steps != 0) throw std::logic_error("MetricsAccumulator: state saved mid-episode");
  out.PutInt(next_index_);
  out.PutInt(totals_.episodes);
  out.PutInt(totals_.actions);
  out.PutInt(totals_.reasonable_actions);
  out.PutInt(totals_.successes);
  out.PutInt(totals_.crashes);
  out.PutInt(totals_.fse.value_or(0));
  out.PutDouble(speed_mean_sum_);
  out.PutDouble(return_sum_);
}

void MetricsAccumulator::LoadState(env::StateReader& in) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  *this = MetricsAccumulator(rule_);
  next_index_ = in.GetInt(0, kMax);
  totals_.episodes = in.GetInt(0, next_index_);
  totals_.actions = in.GetInt(0, kMax);
  totals_.reasonable_actions = in.GetInt(0, totals_.actions);
  totals_.successes = in.GetInt(0, totals_.episodes);
  totals_.crashes = in.GetInt(0, totals_.episodes);
  const std::int64_t fse = in.GetInt(0, totals_.episodes);
  if (fse > 0) totals_.fse = fse;
  speed_mean_sum_ = in.GetDouble();
  return_sum_ = in.GetDouble();
}

RunMetrics MetricsAccumulator::Metrics() const {
  RunMetrics m = totals_;
  if (m.episodes > 0) {
    const auto episodes = static_cast<double>(m.episodes);
    m.alp = static_cast<double>(m.actions) / episodes;
    m.asp = speed_mean_sum_ / episodes;
    m.sr = 100.0 * static_cast<double>(m.successes) / episodes;
    m.mean_return = return_sum_ / episodes;
  }
  if (m.actions > 0) {
    m.rr = 100.0 * static_cast<double>(m.reasonable_actions) / static_cast<double>(m.actions);
  }
  return m;
}

}  // namespace fullcycle::lib
