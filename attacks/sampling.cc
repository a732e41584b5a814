// Poisson and truncated-normal draws on raw engine bits, and the truncated normal's moments.
#include "attacks/sampling.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fullcycle::attacks {
namespace {

// Standard normal density.
double NormalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

// Acklam's rational approximation of the normal quantile (relative error < 1.15e-9).
double AcklamQuantile(double p) {
  constexpr double kA[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                           1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double kB[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                           6.680131188771972e+01, -1.328068155288572e+01};
  constexpr double kC[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                           -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double kD[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                           3.754408661907416e+00};
  constexpr double kLowTail = 0.02425;  // below it (and above 1 - it) the tail formula applies
  if (p < kLowTail) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((kC[0] * q + kC[1]) * q + kC[2]) * q + kC[3]) * q + kC[4]) * q + kC[5]) /
           ((((kD[0] * q + kD[1]) * q + kD[2]) * q + kD[3]) * q + 1.0);
  }
  if (p > 1.0 - kLowTail) return -AcklamQuantile(1.0 - p);
  const double q = p - 0.5;
  const double r = q * q;
  return (((((kA[0] * r + kA[1]) * r + kA[2]) * r + kA[3]) * r + kA[4]) * r + kA[5]) * q /
         (((((kB[0] * r + kB[1]) * r + kB[2]) * r + kB[3]) * r + kB[4]) * r + 1.0);
}

void CheckTruncatedNormal(const TruncatedNormal& tn) {
  if (!(tn.sigma > 0.0) || !(tn.low < tn.high)) {
    throw std::invalid_argument("truncated normal needs sigma > 0 and low < high");
  }
}

}  // namespace

std::int64_t SamplePoisson(env::NumpyRng& rng, double lambda) {
  if (!(lambda >= 0.0)) throw std::invalid_argument("Poisson lambda must be >= 0");
  const double limit = std::exp(-lambda);
  std::int64_t count = 0;
  double product = rng.NextDouble();
  while (product > limit) {
    ++count;
    product *= rng.NextDouble();
  }
  return count;
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double NormalQuantile(double p) {
  if (p <= 0.0) return -INFINITY;
  if (p >= 1.0) return INFINITY;
  const double x = AcklamQuantile(p);
  // One Halley step on Phi(x) - p.
  const double e = NormalCdf(x) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double SampleTruncatedNormal(env::NumpyRng& rng, const TruncatedNormal& tn) {
  CheckTruncatedNormal(tn);
  const double cdf_low = NormalCdf((tn.low - tn.mu) / tn.sigma);
  const double cdf_high = NormalCdf((tn.high - tn.mu) / tn.sigma);
  const double p = cdf_low + rng.NextDouble() * (cdf_high - cdf_low);
  return std::clamp(tn.mu + tn.sigma * NormalQuantile(p), tn.low, tn.high);
}

double TruncatedNormalMean(const TruncatedNormal& tn) {
  CheckTruncatedNormal(tn);
  const double alpha = (tn.low - tn.mu) / tn.sigma;
  const double beta = (tn.high - tn.mu) / tn.sigma;
  const double mass = NormalCdf(beta) - NormalCdf(alpha);
  return tn.mu + tn.sigma * (NormalPdf(alpha) - NormalPdf(beta)) / mass;
}

double TruncatedNormalVariance(const TruncatedNormal& tn) {
  CheckTruncatedNormal(tn);
  const double alpha = (tn.low - tn.mu) / tn.sigma;
  const double beta = (tn.high - tn.mu) / tn.sigma;
  const double mass = NormalCdf(beta) - NormalCdf(alpha);
  const double shift = (NormalPdf(alpha) - NormalPdf(beta)) / mass;
  const double spread = (alpha * NormalPdf(alpha) - beta * NormalPdf(beta)) / mass;
  return tn.sigma * tn.sigma * (1.0 + spread - shift * shift);
}

}  // namespace fullcycle::attacks
