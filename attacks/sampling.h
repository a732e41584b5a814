// Reproducible draws for the obstacle attack from raw NumPy-generator bits: Poisson (Knuth) and
// the truncated normal (inverse CDF), with the closed-form moments the tests check against.
#pragma once

#include <cstdint>

#include "env/numpy_rng.h"

namespace fullcycle::attacks {

// N ~ Poisson(lambda) by Knuth's product of uniforms (lambda >= 0; meant for small lambda).
std::int64_t SamplePoisson(env::NumpyRng& rng, double lambda);

// The standard normal CDF and its inverse (Acklam's rational approximation refined by one
// Halley step: about 1e-15 relative error on (0, 1)).
double NormalCdf(double z);
double NormalQuantile(double p);

// Parameters of TN(mu, sigma^2, low, high): a normal truncated to [low, high].
struct TruncatedNormal {
  double mu = 0.0;     // mean of the parent normal
  double sigma = 1.0;  // standard deviation of the parent normal (> 0)
  double low = -1.0;   // lower truncation point (< high)
  double high = 1.0;   // upper truncation point
};

// One draw by inversion: u uniform on [Phi(a), Phi(b)], x = mu + sigma Phi^-1(u), clamped to
// [low, high] against rounding.
double SampleTruncatedNormal(env::NumpyRng& rng, const TruncatedNormal& tn);

// The closed-form mean and variance of the truncated normal.
double TruncatedNormalMean(const TruncatedNormal& tn);
double TruncatedNormalVariance(const TruncatedNormal& tn);

}  // namespace fullcycle::attacks
