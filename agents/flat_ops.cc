// Fused element-wise passes over flat float buffers (Adam step, soft update, squared norm).
// Built with -fno-math-errno so that sqrtf vectorises; sqrt stays correctly rounded.
#include "agents/flat_ops.h"

#include <algorithm>
#include <cmath>

namespace fullcycle::agents {

namespace {

// x86-64 builds carry AVX-512 and AVX2 clones of the hot loops, picked at load time (ifunc).
// Without FMA contraction every clone rounds identically.
#if defined(__x86_64__) && defined(__GNUC__)
#define FULLCYCLE_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define FULLCYCLE_VECTOR_CLONES
#endif

constexpr int kLanes = 16;             // independent partial sums per chunk
constexpr std::int64_t kChunk = 1024;  // elements summed in float before adding in double

double SumLanes(const float (&partial)[kLanes]) {
  double sum = 0.0;
  for (const float p : partial) sum += p;
  return sum;
}

// The sum of value(i)^2 over [0, n), value(i) called once per i in increasing order. Chunks of
// kLanes independent float partial sums keep the loop vectorisable; each chunk's partials are
// added in double. Inlined into each vector clone of its callers.
template <typename Value>
[[gnu::always_inline]] inline double ChunkedSumOfSquares(std::int64_t n, Value&& value) {
  double total = 0.0;
  for (std::int64_t start = 0; start < n; start += kChunk) {
    const std::int64_t end = std::min(n, start + kChunk);
    float partial[kLanes] = {};
    std::int64_t i = start;
    for (; i + kLanes <= end; i += kLanes) {
      for (int k = 0; k < kLanes; ++k) {
        const float x = value(i + k);
        partial[k] += x * x;
      }
    }
    for (; i < end; ++i) {
      const float x = value(i);
      partial[0] += x * x;
    }
    total += SumLanes(partial);
  }
  return total;
}

// One Adam element; returns the raw gradient for the norm.
inline float AdamElement(const AdamStepScalars& s, bool scaled, std::int64_t i,
                         float* __restrict params, const float* __restrict grads,
                         float* __restrict exp_avg, float* __restrict exp_avg_sq) {
  const float raw = grads[i];
  const float g = scaled ? raw * s.grad_scale : raw;
  const float m = exp_avg[i] * s.beta1 + s.one_minus_beta1 * g;
  const float v = exp_avg_sq[i] * s.beta2 + s.one_minus_beta2 * g * g;
  exp_avg[i] = m;
  exp_avg_sq[i] = v;
  const float denom = std::sqrt(v) / s.sqrt_bias_correction2 + s.eps;
  params[i] += s.neg_step_size * (m / denom);
  return raw;
}

}  // namespace

AdamStepScalars MakeAdamStepScalars(double lr, double beta1, double beta2, double eps,
                                    std::int64_t step, float grad_scale) {
  const double t = static_cast<double>(step);
  const double bias_correction1 = 1.0 - std::pow(beta1, t);
  const double bias_correction2 = 1.0 - std::pow(beta2, t);
  AdamStepScalars s;
  s.beta1 = static_cast<float>(beta1);
  s.one_minus_beta1 = static_cast<float>(1.0 - beta1);
  s.beta2 = static_cast<float>(beta2);
  s.one_minus_beta2 = static_cast<float>(1.0 - beta2);
  s.sqrt_bias_correction2 = static_cast<float>(std::sqrt(bias_correction2));
  s.eps = static_cast<float>(eps);
  s.neg_step_size = static_cast<float>(-(lr / bias_correction1));
  s.grad_scale = grad_scale;
  return s;
}

// The squared norm of the raw gradients, summed as ChunkedSumOfSquares does.
FULLCYCLE_VECTOR_CLONES
double FusedAdamStep(const AdamStepScalars& s, std::int64_t n, float* __restrict params,
                     const float* __restrict grads, float* __restrict exp_avg,
                     float* __restrict exp_avg_sq) {
  const bool scaled = s.grad_scale != 1.0f;
  return ChunkedSumOfSquares(n, [&](std::int64_t i) {
    return AdamElement(s, scaled, i, params, grads, exp_avg, exp_avg_sq);
  });
}

FULLCYCLE_VECTOR_CLONES
void SoftUpdate(double tau, std::int64_t n, const float* __restrict online,
                float* __restrict target) {
  const auto w_online = static_cast<float>(tau);
  const auto w_target = static_cast<float>(1.0 - tau);
  for (std::int64_t i = 0; i < n; ++i) target[i] = w_online * online[i] + w_target * target[i];
}

FULLCYCLE_VECTOR_CLONES
double SquaredNorm(std::int64_t n, const float* x) {
  return ChunkedSumOfSquares(n, [x](std::int64_t i) { return x[i]; });
}

}  // namespace fullcycle::agents
