// Statistics that respect what each metric is: bounded intervals for the rates (SR, RR), the
// first-success episode (FSE) of seeds that may never succeed, and how a cell's episodes ended.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "lib/report_data.h"

namespace fullcycle::lib {

// One seed's events among its trials: SR counts successes among counted episodes, RR reasonable
// actions among actions.
struct SeedCount {
  double events = 0.0;
  double trials = 0.0;
};

// A rate in percent, pooled over seeds (all events / all trials), with a 95% interval that stays
// inside [0, 100]: Wilson's score interval on an effective number of trials, the pooled trials
// divided by the design effect of the spread between seeds (Kish's, the cluster-robust variance
// of the pooled rate over its binomial variance, at least 1). z is Student's t quantile with
// seeds - 1 degrees of freedom (1.96 for one seed), as the t intervals of the other metrics.
struct RateInterval {
  std::size_t seeds = 0;
  double rate = 0.0;  // [%]
  double low = 0.0;   // [%]
  double high = 0.0;  // [%]
  double design_effect = 1.0;
};
// Throws std::invalid_argument for a seed with no trials or more events than trials.
RateInterval PooledRate(const std::vector<SeedCount>& seeds);

// The SR and RR counts of a finished run (from summary.csv's counts).
SeedCount SuccessCount(const RunSummary& summary);
SeedCount ReasonableCount(const RunSummary& summary);

// FSE over seeds of which some may have no success: their number, and the median with "no
// success" ranked above any episode number (empty when the median falls on such a seed).
struct CensoredFse {
  std::size_t seeds = 0;
  std::size_t with_success = 0;
  std::optional<double> median;
};
CensoredFse FseOverSeeds(const std::vector<std::optional<double>>& fse);

// How the post-warm-up episodes of some runs ended, in % of them (pooled over the runs). The
// classes overlap: a crash may follow an unreasonable action.
struct FailureBreakdown {
  std::int64_t episodes = 0;
  double crashed = 0.0;       // ended by a collision
  double offroad = 0.0;       // had a step that ended off the road
  double unreasonable = 0.0;  // had an unreasonable action
  double clean_limit = 0.0;   // reached the time limit with no crash and no unreasonable action
  double other_end = 0.0;     // ended neither by a crash nor the time limit (clear-road rule)
  bool complete = true;       // every run recorded offroad_steps and truncated
};
FailureBreakdown BreakDown(const std::vector<const RunRecord*>& runs);

// The difference of two cells' means over seeds, mean(a) - mean(b), with Welch's 95% interval
// (Satterthwaite's degrees of freedom, rounded down, at least 1); no interval unless both have
// 2 values or more.
struct Difference {
  double diff = 0.0;
  std::optional<double> ci95;
  double dof = 0.0;
};
Difference WelchDifference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace fullcycle::lib
