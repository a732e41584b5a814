// Bounded rate intervals, the censored FSE and the failure breakdown of fullcycle-report.
#include "lib/report_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fullcycle::lib {
namespace {

// Kish's design effect of a pooled rate p over seeds: the cluster-robust variance of p (seeds as
// clusters) over its binomial variance, at least 1; 1 with one seed or a rate of 0 or 1.
double DesignEffect(const std::vector<SeedCount>& seeds, double events, double trials) {
  const double p = events / trials;
  const double binomial = p * (1.0 - p) / trials;
  if (seeds.size() < 2 || binomial <= 0.0) return 1.0;
  double squares = 0.0;
  for (const SeedCount& s : seeds) squares += (s.events - p * s.trials) * (s.events - p * s.trials);
  const double m = static_cast<double>(seeds.size());
  const double cluster = m / (m - 1.0) * squares / (trials * trials);
  return std::max(1.0, cluster / binomial);
}

}  // namespace

RateInterval PooledRate(const std::vector<SeedCount>& seeds) {
  RateInterval out;
  out.seeds = seeds.size();
  if (seeds.empty()) return out;
  double events = 0.0;
  double trials = 0.0;
  for (const SeedCount& s : seeds) {
    if (!(s.trials > 0.0) || s.events < 0.0 || s.events > s.trials) {
      throw std::invalid_argument("PooledRate: a seed has " + std::to_string(s.events) +
                                  " events among " + std::to_string(s.trials) + " trials");
    }
    events += s.events;
    trials += s.trials;
  }
  const double p = events / trials;
  out.design_effect = DesignEffect(seeds, events, trials);
  const double n = trials / out.design_effect;
  const double z = seeds.size() >= 2 ? StudentT975(seeds.size() - 1) : 1.959964;
  const double z2n = z * z / n;
  const double center = (p + z2n / 2.0) / (1.0 + z2n);
  const double half = z / (1.0 + z2n) * std::sqrt(p * (1.0 - p) / n + z2n / (4.0 * n));
  out.rate = 100.0 * p;
  out.low = 100.0 * std::max(0.0, center - half);
  out.high = 100.0 * std::min(1.0, center + half);
  return out;
}

SeedCount SuccessCount(const RunSummary& summary) {
  return {static_cast<double>(summary.successes), static_cast<double>(summary.episodes)};
}

SeedCount ReasonableCount(const RunSummary& summary) {
  // summary.csv gives ALP (actions per episode) and RR (% reasonable): the counts are integers.
  const double actions = std::round(summary.alp * static_cast<double>(summary.episodes));
  return {std::round(summary.rr / 100.0 * actions), actions};
}

CensoredFse FseOverSeeds(const std::vector<std::optional<double>>& fse) {
  CensoredFse out;
  out.seeds = fse.size();
  std::vector<double> ranked;  // no success ranks above everything: +infinity
  for (const auto& value : fse) {
    if (value) ++out.with_success;
    ranked.push_back(value.value_or(HUGE_VAL));
  }
  if (ranked.empty()) return out;
  std::sort(ranked.begin(), ranked.end());
  const std::size_t mid = ranked.size() / 2;
  const double median =
      ranked.size() % 2 == 1 ? ranked[mid] : (ranked[mid - 1] + ranked[mid]) / 2.0;
  if (std::isfinite(median)) out.median = median;
  return out;
}

FailureBreakdown BreakDown(const std::vector<const RunRecord*>& runs) {
  FailureBreakdown out;
  std::int64_t crashed = 0, offroad = 0, unreasonable = 0, clean = 0, other = 0;
  for (const RunRecord* run : runs) {
    for (const EpisodePoint& e : run->episodes) {
      ++out.episodes;
      if (!e.offroad_steps || !e.truncated) out.complete = false;
      const bool all_reasonable = e.reasonable_actions == e.steps;
      const bool limit = e.truncated.value_or(false);
      crashed += e.crashed;
      offroad += e.offroad_steps.value_or(0) > 0;
      unreasonable += !all_reasonable;
      clean += limit && !e.crashed && all_reasonable;
      other += !limit && !e.crashed;
    }
  }
  if (out.episodes == 0) return out;
  const auto share = [&](std::int64_t count) {
    return 100.0 * static_cast<double>(count) / static_cast<double>(out.episodes);
  };
  out.crashed = share(crashed);
  out.offroad = share(offroad);
  out.unreasonable = share(unreasonable);
  out.clean_limit = share(clean);
  out.other_end = share(other);
  return out;
}

Difference WelchDifference(const std::vector<double>& a, const std::vector<double>& b) {
  Difference out;
  const MeanCi ma = MeanAndCi(a);
  const MeanCi mb = MeanAndCi(b);
  out.diff = ma.mean - mb.mean;
  if (a.size() < 2 || b.size() < 2) return out;
  const double na = static_cast<double>(a.size());
  const double nb = static_cast<double>(b.size());
  // The squared standard error of each mean.
  const double va = *ma.sd * *ma.sd / na;
  const double vb = *mb.sd * *mb.sd / nb;
  if (va + vb == 0.0) {
    out.ci95 = 0.0;
    return out;
  }
  out.dof = (va + vb) * (va + vb) / (va * va / (na - 1.0) + vb * vb / (nb - 1.0));
  const auto dof = static_cast<std::size_t>(std::max(1.0, std::floor(out.dof)));
  out.ci95 = StudentT975(dof) * std::sqrt(va + vb);
  return out;
}

}  // namespace fullcycle::lib
