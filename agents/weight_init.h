// Reproducible weight-initialisation draws from an explicit NumPy-compatible PCG64 stream
// (never torch's hidden global generator): PyTorch nn.Linear's default bounds and a normal.
#pragma once

#include <cstdint>

#include "env/numpy_rng.h"

namespace fullcycle::agents {

// PyTorch nn.Linear's default bound for weights and biases alike: kaiming_uniform(a = sqrt(5))
// gives gain * sqrt(3 / fan_in) = 1 / sqrt(fan_in).
double TorchDefaultLinearBound(std::int64_t fan_in);

// values[i] = float(Uniform(-bound, bound)), in order.
void FillUniform(env::NumpyRng& rng, double bound, std::int64_t n, float* values);

// values[i] = float(sigma * z) with z standard normal by Box-Muller (cosine branch) on two
// 53-bit uniforms per value: z = sqrt(-2 ln(1 - u1)) cos(2 pi u2).
void FillNormal(env::NumpyRng& rng, double sigma, std::int64_t n, float* values);

// The learner's stream ids (env::DeriveSeed of the run seed).
inline constexpr std::uint64_t kInitStream = 1;
inline constexpr std::uint64_t kReplayStream = 2;
inline constexpr std::uint64_t kExplorationStream = 3;

}  // namespace fullcycle::agents
