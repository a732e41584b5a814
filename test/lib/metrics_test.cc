// The paper's metrics on synthetic episode streams: each definition, the warm-up boundary, FSE.
#include "lib/metrics.h"

#include <catch2/catch.hpp>

#include "env/types.h"

namespace fullcycle::lib {
namespace {

StepSample Step(bool post_warmup, bool reasonable = true, double speed = 25.0,
                double reward = 1.0) {
  StepSample s;
  s.post_warmup = post_warmup;
  s.reasonable = reasonable;
  s.speed = speed;
  s.reward = reward;
  s.clean_reward = reward;
  return s;
}

TEST_CASE("reasonable actions: lane changes into the road edge and off-road steps", "[metrics]") {
  CHECK_FALSE(IsReasonableAction(env::kLaneLeft, 0, 5, true));
  CHECK(IsReasonableAction(env::kLaneLeft, 1, 5, true));
  CHECK_FALSE(IsReasonableAction(env::kLaneRight, 4, 5, true));
  CHECK(IsReasonableAction(env::kLaneRight, 3, 5, true));
  CHECK(IsReasonableAction(env::kFaster, 0, 5, true));
  CHECK_FALSE(IsReasonableAction(env::kIdle, 2, 5, false));
  CHECK_FALSE(IsReasonableAction(env::kLaneLeft, 0, 1, true));  // one lane: both edges
  CHECK_FALSE(IsReasonableAction(env::kLaneRight, 0, 1, true));
}

TEST_CASE(
    "warm-up episodes do not count; a straddling one counts from its first post-warm-up "
    "step",
    "[metrics]") {
  MetricsAccumulator m(SuccessRule::kPaper);
  for (int i = 0; i < 5; ++i) m.AddStep(Step(false, false, 10.0));
  m.EndEpisode(false, true, false);  // warm-up only: ignored
  for (int i = 0; i < 3; ++i) m.AddStep(Step(false, false, 10.0));
  for (int i = 0; i < 4; ++i) m.AddStep(Step(true, true, 20.0));
  const EpisodeSummary straddling = m.EndEpisode(true, false, false);
  CHECK(straddling.counted);
  CHECK(straddling.steps == 4);
  CHECK(straddling.mean_speed == 20.0);
  CHECK(straddling.success);  // its warm-up part's unreasonable actions do not count
  const RunMetrics r = m.Metrics();
  CHECK(r.episodes == 1);
  CHECK(r.actions == 4);
  CHECK(r.alp == 4.0);
  CHECK(r.fse == 1);
}

TEST_CASE("ALP, ASP, RR, SR and FSE over several episodes", "[metrics]") {
  MetricsAccumulator m(SuccessRule::kPaper);
  // 1: crash after 2 steps at 10 m/s.
  m.AddStep(Step(true, true, 10.0));
  m.AddStep(Step(true, true, 10.0));
  m.EndEpisode(false, true, false);
  // 2: time limit, 4 steps at 20 m/s, one unreasonable action: no success.
  for (int i = 0; i < 4; ++i) m.AddStep(Step(true, i != 2, 20.0));
  CHECK_FALSE(m.EndEpisode(true, false, false).success);
  // 3: time limit, 3 steps at 30 m/s, all reasonable: success.
  for (int i = 0; i < 3; ++i) m.AddStep(Step(true, true, 30.0));
  CHECK(m.EndEpisode(true, false, false).success);
  // An unfinished episode is left out.
  m.AddStep(Step(true, false, 99.0));
  const RunMetrics r = m.Metrics();
  CHECK(r.episodes == 3);
  CHECK(r.alp == Approx(9.0 / 3.0));
  CHECK(r.asp == Approx((10.0 + 20.0 + 30.0) / 3.0));  // mean of episode means, not of steps
  CHECK(r.rr == Approx(100.0 * 8.0 / 9.0));
  CHECK(r.sr == Approx(100.0 / 3.0));
  CHECK(r.fse == 3);
  CHECK(r.crashes == 1);
  CHECK(m.open_episode_steps() == 1);
}

TEST_CASE("an episode's off-road steps and how it ended, post-warm-up steps only", "[metrics]") {
  MetricsAccumulator m(SuccessRule::kPaper);
  StepSample off = Step(false);
  off.on_road = false;
  m.AddStep(off);  // warm-up: dropped when the episode starts to count
  for (int i = 0; i < 4; ++i) {
    StepSample s = Step(true, i != 1);
    s.on_road = i != 1 && i != 2;
    m.AddStep(s);
  }
  const EpisodeSummary limit = m.EndEpisode(true, false, false);
  CHECK(limit.offroad_steps == 2);
  CHECK(limit.truncated);
  CHECK_FALSE(limit.crashed);
  m.AddStep(Step(true));
  const EpisodeSummary crash = m.EndEpisode(false, true, false);
  CHECK(crash.offroad_steps == 0);  // reset between episodes
  CHECK_FALSE(crash.truncated);
  CHECK(crash.crashed);
}

TEST_CASE("FSE is empty when nothing succeeds", "[metrics]") {
  MetricsAccumulator m(SuccessRule::kPaper);
  m.AddStep(Step(true));
  m.EndEpisode(false, true, false);
  CHECK_FALSE(m.Metrics().fse.has_value());
  CHECK(m.Metrics().sr == 0.0);
  CHECK_FALSE(MetricsAccumulator(SuccessRule::kPaper).Metrics().fse.has_value());
}

TEST_CASE("the clear-road rule: success when ended by a clear road without a crash", "[metrics]") {
  MetricsAccumulator m(SuccessRule::kClearRoad);
  m.AddStep(Step(true, false));
  CHECK(m.EndEpisode(false, false, true).success);  // unreasonable actions do not matter here
  m.AddStep(Step(true));
  CHECK_FALSE(m.EndEpisode(true, false, false).success);  // the time limit alone is not enough
  CHECK(SuccessRuleFromName("clear_road") == SuccessRule::kClearRoad);
  CHECK_FALSE(SuccessRuleFromName("always").has_value());
}

TEST_CASE("episode returns and mean loss", "[metrics]") {
  MetricsAccumulator m(SuccessRule::kPaper);
  StepSample a = Step(true, true, 25.0, 0.5);
  a.clean_reward = 0.7;
  a.loss = 2.0;
  StepSample b = Step(true, true, 25.0, 0.25);
  b.clean_reward = 0.25;
  m.AddStep(a);
  m.AddStep(b);  // no update after this step
  const EpisodeSummary e = m.EndEpisode(true, false, false);
  CHECK(e.episode_return == 0.75);
  CHECK(e.clean_return == Approx(0.95));
  CHECK(e.mean_loss == 2.0);
  CHECK(m.Metrics().mean_return == 0.75);
}

}  // namespace
}  // namespace fullcycle::lib
