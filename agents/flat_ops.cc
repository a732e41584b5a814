// Fused element-wise passes over flat float buffers (Adam step, soft update, squared norm).
// Built with -fno-math-errno so that sqrtf and fmaf vectorise; both stay correctly rounded.
#include "agents/flat_ops.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <xmmintrin.h>  // _mm_getcsr, _mm_setcsr
#endif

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

// sqrt(v) / c for the step's scalar c = sqrt(1 - beta2^step), correctly rounded. With FMA it
// needs no divide (the divider is what bounds Adam): q0 = x * RN(1/c) is within an ulp of x / c,
// its residual x - q0 c is exact in one FMA, and q0 + residual * RN(1/c) rounds to RN(x / c)
// (Markstein's theorem; the test checks every significand of x for the step's c values).
// x = inf keeps the divide's inf, where the residual is NaN: c <= 1 makes q >= x for every other
// x >= 0, so the larger of the two is q, or inf for x = inf (x = sqrt(v) >= 0 or NaN). Written
// as a compare and select it is one max instruction, which the AVX2 clone vectorises.
template <bool kFma>
[[gnu::always_inline]] inline float DivideBySqrtBias(const AdamStepScalars& s, float x) {
  if constexpr (!kFma) {
    return x / s.sqrt_bias_correction2;
  } else {
    const float q0 = x * s.inv_sqrt_bias_correction2;
    const float residual = std::fma(-q0, s.sqrt_bias_correction2, x);
    const float q = std::fma(residual, s.inv_sqrt_bias_correction2, q0);
    return q > x ? q : x;
  }
}

// One Adam element; returns the raw gradient for the norm.
template <bool kFma, bool kScaled>
[[gnu::always_inline]] inline float AdamElement(const AdamStepScalars& s, std::int64_t i,
                                                float* __restrict params,
                                                const float* __restrict grads,
                                                float* __restrict exp_avg,
                                                float* __restrict exp_avg_sq) {
  const float raw = grads[i];
  const float g = kScaled ? raw * s.grad_scale : raw;
  const float m = exp_avg[i] * s.beta1 + s.one_minus_beta1 * g;
  const float v = exp_avg_sq[i] * s.beta2 + s.one_minus_beta2 * g * g;
  exp_avg[i] = m;
  exp_avg_sq[i] = v;
  const float denom = DivideBySqrtBias<kFma>(s, std::sqrt(v)) + s.eps;
  params[i] += s.neg_step_size * (m / denom);
  return raw;
}

template <bool kFma>
[[gnu::always_inline]] inline double AdamStep(const AdamStepScalars& s, std::int64_t n,
                                              float* __restrict params,
                                              const float* __restrict grads,
                                              float* __restrict exp_avg,
                                              float* __restrict exp_avg_sq) {
  const AdamStepScalars local = s;  // a copy no store can alias, so the loop vectorises
  // The scaling is chosen outside the loop: a branch inside keeps the AVX2 clone scalar.
  if (local.grad_scale != 1.0f) {
    return ChunkedSumOfSquares(n, [&](std::int64_t i) {
      return AdamElement<kFma, true>(local, i, params, grads, exp_avg, exp_avg_sq);
    });
  }
  return ChunkedSumOfSquares(n, [&](std::int64_t i) {
    return AdamElement<kFma, false>(local, i, params, grads, exp_avg, exp_avg_sq);
  });
}

// The steps are called only through FusedAdamStep, under FlushSubnormals; noinline keeps
// their arithmetic inside the floating-point mode it sets.
using AdamStepFn = double (*)(const AdamStepScalars&, std::int64_t, float*, const float*, float*,
                              float*);

#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::noinline]] __attribute__((target("avx512f,avx2,fma"))) double AdamStepAvx512(
    const AdamStepScalars& s, std::int64_t n, float* __restrict params,
    const float* __restrict grads, float* __restrict exp_avg, float* __restrict exp_avg_sq) {
  return AdamStep<true>(s, n, params, grads, exp_avg, exp_avg_sq);
}

[[gnu::noinline]] __attribute__((target("avx2,fma"))) double AdamStepAvx2(
    const AdamStepScalars& s, std::int64_t n, float* __restrict params,
    const float* __restrict grads, float* __restrict exp_avg, float* __restrict exp_avg_sq) {
  return AdamStep<true>(s, n, params, grads, exp_avg, exp_avg_sq);
}
#endif

[[gnu::noinline]] double AdamStepPortable(const AdamStepScalars& s, std::int64_t n,
                                          float* __restrict params, const float* __restrict grads,
                                          float* __restrict exp_avg, float* __restrict exp_avg_sq) {
  return AdamStep<false>(s, n, params, grads, exp_avg, exp_avg_sq);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2,fma"))) void DivideAllAvx2(const AdamStepScalars& s, std::int64_t n,
                                                       const float* __restrict x,
                                                       float* __restrict out) {
  for (std::int64_t i = 0; i < n; ++i) out[i] = DivideBySqrtBias<true>(s, x[i]);
}
#endif

void DivideAllPortable(const AdamStepScalars& s, std::int64_t n, const float* __restrict x,
                       float* __restrict out) {
  for (std::int64_t i = 0; i < n; ++i) out[i] = DivideBySqrtBias<false>(s, x[i]);
}

// Adam's arithmetic with subnormals flushed to zero (read as 0 and written as 0: the MXCSR's DAZ
// and FTZ bits on x86-64, restored on exit; elsewhere nothing changes). A first moment whose
// gradient stays 0 decays by RN(m b1) into the subnormal range, where the smallest values are
// fixed points, and each such element then costs a microcoded operation in every step. What the
// flush drops is below 2^-126 in a moment: it moves a step by less than
// lr / ((1 - b1) eps) 2^-126 (2^-106 for the paper's lr and eps) and the denominator not at
// all (sqrt of a subnormal, divided by sqrt(1 - b2^t) >= sqrt(1 - b2), is below half an ulp of
// eps).
class FlushSubnormals {
 public:
#if defined(__x86_64__) && defined(__GNUC__)
  FlushSubnormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFtz | kDaz); }
  ~FlushSubnormals() { _mm_setcsr(saved_); }
#else
  FlushSubnormals() = default;
#endif
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

 private:
#if defined(__x86_64__) && defined(__GNUC__)
  static constexpr unsigned kFtz = 0x8000;
  static constexpr unsigned kDaz = 0x0040;
  unsigned saved_;
#endif
};

AdamStepFn AdamStepFor(GemmPath path) {
  path = ResolveGemmPath(path);
#if defined(__x86_64__) && defined(__GNUC__)
  if (path == GemmPath::kAvx512) return AdamStepAvx512;
  if (path == GemmPath::kAvx2) return AdamStepAvx2;
#endif
  return AdamStepPortable;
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
  s.inv_sqrt_bias_correction2 = 1.0f / s.sqrt_bias_correction2;
  s.eps = static_cast<float>(eps);
  s.neg_step_size = static_cast<float>(-(lr / bias_correction1));
  s.grad_scale = grad_scale;
  return s;
}

// The squared norm of the raw gradients, summed as ChunkedSumOfSquares does.
double FusedAdamStep(const AdamStepScalars& s, std::int64_t n, float* params, const float* grads,
                     float* exp_avg, float* exp_avg_sq, GemmPath path) {
  const FlushSubnormals flush;
  if (path == GemmPath::kAuto) {
    static const AdamStepFn selected = AdamStepFor(GemmPath::kAuto);
    return selected(s, n, params, grads, exp_avg, exp_avg_sq);
  }
  return AdamStepFor(path)(s, n, params, grads, exp_avg, exp_avg_sq);
}

void DivideBySqrtBiasCorrection(const AdamStepScalars& s, std::int64_t n, const float* x,
                                float* out, GemmPath path) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (ResolveGemmPath(path) != GemmPath::kPortable) return DivideAllAvx2(s, n, x, out);
#else
  (void)ResolveGemmPath(path);
#endif
  DivideAllPortable(s, n, x, out);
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
