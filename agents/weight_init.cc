// Reproducible weight-initialisation draws from an explicit NumPy-compatible PCG64 stream.
#include "agents/weight_init.h"

#include <cmath>
#include <numbers>

namespace fullcycle::agents {

double TorchDefaultLinearBound(std::int64_t fan_in) {
  return fan_in > 0 ? 1.0 / std::sqrt(static_cast<double>(fan_in)) : 0.0;
}

void FillUniform(env::NumpyRng& rng, double bound, std::int64_t n, float* values) {
  for (std::int64_t i = 0; i < n; ++i) values[i] = static_cast<float>(rng.Uniform(-bound, bound));
}

void FillNormal(env::NumpyRng& rng, double sigma, std::int64_t n, float* values) {
  for (std::int64_t i = 0; i < n; ++i) {
    const double u1 = 1.0 - rng.NextDouble();  // in (0, 1], so the log is finite
    const double u2 = rng.NextDouble();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    values[i] = static_cast<float>(sigma * z);
  }
}

}  // namespace fullcycle::agents
