// The report's bounded rate intervals, censored FSE and failure breakdown, on numbers worked out
// by hand.
#include "lib/report_stats.h"

#include <catch2/catch.hpp>
#include <cmath>

namespace fullcycle::lib {
namespace {

TEST_CASE("one seed: the plain Wilson score interval", "[report]") {
  // 5 of 20: p = 0.25, z = 1.96, z^2/n = 0.19207; centre (0.25 + 0.09604) / 1.19207 = 0.29029,
  // half 1.96 / 1.19207 * sqrt(0.1875 / 20 + 3.8415 / 1600) = 0.17842.
  const RateInterval r = PooledRate({{5, 20}});
  CHECK(r.rate == Approx(25.0));
  CHECK(r.design_effect == 1.0);
  CHECK(r.low == Approx(11.186).margin(1e-3));
  CHECK(r.high == Approx(46.870).margin(1e-3));
}

TEST_CASE("seeds that disagree widen the interval by the design effect", "[report]") {
  // 10/100 and 30/100: p = 0.2; cluster variance 2/1 * (10^2 + 10^2) / 200^2 = 0.01, binomial
  // 0.2 * 0.8 / 200 = 0.0008: design effect 12.5, 16 effective trials, z = t(1) = 12.706.
  const RateInterval r = PooledRate({{10, 100}, {30, 100}});
  CHECK(r.rate == Approx(20.0));
  CHECK(r.design_effect == Approx(12.5));
  CHECK(r.low == Approx(0.383).margin(1e-3));
  CHECK(r.high == Approx(94.207).margin(1e-3));
  // The same counts in agreeing seeds: no design effect, a narrower interval.
  const RateInterval same = PooledRate({{20, 100}, {20, 100}});
  CHECK(same.design_effect == 1.0);
  CHECK(same.high < r.high);
  CHECK(same.low > r.low);
}

TEST_CASE("a rate of zero keeps a lower bound of 0 and an upper bound above it", "[report]") {
  // 0 of 300 over 3 seeds, z = t(2) = 4.303: high = z^2 / (n + z^2) = 18.516 / 318.516.
  const RateInterval r = PooledRate({{0, 100}, {0, 100}, {0, 100}});
  CHECK(r.rate == 0.0);
  CHECK(r.low == 0.0);
  CHECK(r.high == Approx(5.813).margin(1e-3));
  const RateInterval all = PooledRate({{100, 100}, {50, 50}});
  CHECK(all.high == 100.0);
  // p = 1, n = 150, z = 12.706: low = 1 / (1 + z^2 / n) = 1 / 2.0763.
  CHECK(all.low == Approx(48.162).margin(1e-3));
}

TEST_CASE("bad counts are refused", "[report]") {
  CHECK_THROWS_AS(PooledRate({{1, 0}}), std::invalid_argument);
  CHECK_THROWS_AS(PooledRate({{5, 4}}), std::invalid_argument);
  CHECK(PooledRate({}).seeds == 0);
}

TEST_CASE("SR and RR counts from a run's summary", "[report]") {
  RunSummary s;
  s.episodes = 40;
  s.successes = 6;
  s.alp = 12.5;  // 500 actions
  s.rr = 93.4;   // 467 reasonable
  CHECK(SuccessCount(s).events == 6.0);
  CHECK(SuccessCount(s).trials == 40.0);
  CHECK(ReasonableCount(s).trials == 500.0);
  CHECK(ReasonableCount(s).events == 467.0);
}

TEST_CASE("FSE: the median with no success ranked last", "[report]") {
  const CensoredFse some = FseOverSeeds({3.0, std::nullopt, 7.0});  // 3, 7, none
  CHECK(some.seeds == 3);
  CHECK(some.with_success == 2);
  CHECK(some.median == 7.0);
  const CensoredFse most_none = FseOverSeeds({std::nullopt, std::nullopt, 5.0});
  CHECK(most_none.with_success == 1);
  CHECK_FALSE(most_none.median);
  CHECK(FseOverSeeds({2.0, 4.0}).median == 3.0);
  CHECK_FALSE(FseOverSeeds({2.0, std::nullopt}).median);
  CHECK(FseOverSeeds({9.0, 1.0, 4.0, std::nullopt, 2.0}).median == 4.0);
  CHECK(FseOverSeeds({}).seeds == 0);
}

EpisodePoint Episode(std::int64_t steps, std::int64_t reasonable, std::int64_t offroad,
                     bool crashed, bool truncated) {
  EpisodePoint e;
  e.steps = steps;
  e.reasonable_actions = reasonable;
  e.offroad_steps = offroad;
  e.crashed = crashed;
  e.truncated = truncated;
  return e;
}

TEST_CASE("failure breakdown pooled over a cell's runs", "[report]") {
  RunRecord a;
  a.episodes = {Episode(120, 120, 0, false, true),  // clean time limit
                Episode(120, 119, 0, false, true),  // time limit, one unreasonable action
                Episode(30, 28, 2, true, false)};   // off road, then a crash
  RunRecord b;
  b.episodes = {Episode(50, 50, 0, false, false)};  // ended by the clear-road rule
  const FailureBreakdown f = BreakDown({&a, &b});
  CHECK(f.episodes == 4);
  CHECK(f.complete);
  CHECK(f.crashed == 25.0);
  CHECK(f.offroad == 25.0);
  CHECK(f.unreasonable == 50.0);
  CHECK(f.clean_limit == 25.0);
  CHECK(f.other_end == 25.0);
  RunRecord old;
  old.episodes = {EpisodePoint{}};  // no offroad_steps / truncated columns
  CHECK_FALSE(BreakDown({&a, &old}).complete);
  CHECK(BreakDown({}).episodes == 0);
}

TEST_CASE("Welch difference of two cells' means", "[report]") {
  // a = 1, 2, 3 (mean 2, s^2 1), b = 5, 7 (mean 6, s^2 2): squared errors 1/3 and 1; dof
  // (4/3)^2 / ((1/3)^2 / 2 + 1^2 / 1) = 1.778 / 1.056 = 1.684, rounded down to 1: half-width
  // 12.706 sqrt(4/3).
  const Difference d = WelchDifference({1, 2, 3}, {5, 7});
  CHECK(d.diff == Approx(-4.0));
  CHECK(d.dof == Approx(1.684).margin(1e-3));
  REQUIRE(d.ci95);
  CHECK(*d.ci95 == Approx(12.706 * std::sqrt(4.0 / 3.0)));
  // Equal spreads and sizes: dof = 2 (n - 1) = 4.
  const Difference e = WelchDifference({1, 2, 3}, {11, 12, 13});
  CHECK(e.dof == Approx(4.0));
  CHECK(*e.ci95 == Approx(2.776 * std::sqrt(2.0 / 3.0)));
  CHECK(*WelchDifference({1, 1}, {2, 2}).ci95 == 0.0);
  CHECK_FALSE(WelchDifference({1}, {2, 3}).ci95);
}

}  // namespace
}  // namespace fullcycle::lib
