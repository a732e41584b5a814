// Fused element-wise passes over flat float buffers: the Adam step, the soft target update and
// the squared L2 norm. Plain loops, one pass each, no allocation.
#pragma once

#include <cstdint>

#include "agents/small_gemm.h"

namespace fullcycle::agents {

// The per-step scalars of one Adam step, as torch::optim::Adam (1.13, amsgrad off, no weight
// decay) computes them in double before its float kernels.
struct AdamStepScalars {
  float beta1 = 0.0f;
  float one_minus_beta1 = 0.0f;
  float beta2 = 0.0f;
  float one_minus_beta2 = 0.0f;
  float sqrt_bias_correction2 = 0.0f;      // sqrt(1 - beta2^step)
  float inv_sqrt_bias_correction2 = 0.0f;  // 1 / sqrt_bias_correction2, rounded to float
  float eps = 0.0f;
  float neg_step_size = 0.0f;  // -lr / (1 - beta1^step)
  float grad_scale = 1.0f;     // gradient clipping coefficient (1 = none)
};

// Scalars for step number `step` (1-based, counted after the increment as torch does).
AdamStepScalars MakeAdamStepScalars(double lr, double beta1, double beta2, double eps,
                                    std::int64_t step, float grad_scale);

// torch.optim.Adam, element by element (g = grad * grad_scale):
//   m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g g;
//   p += -lr/bc1 * m / (sqrt(v) / sqrt(bc2) + eps).
// Returns sum grad_i^2 of the unscaled gradients (the squared norm, in the same pass). Every
// operation is correctly rounded float arithmetic with subnormal inputs and results flushed to
// zero (on x86-64; the caller's floating-point mode is restored), so the result is the same on
// every `path` (the learner's kernel path, GemmPath in small_gemm.h; kAuto follows
// FULLCYCLE_GEMM_KERNEL).
double FusedAdamStep(const AdamStepScalars& s, std::int64_t n, float* params, const float* grads,
                     float* exp_avg, float* exp_avg_sq, GemmPath path = GemmPath::kAuto);

// out[i] = x[i] / s.sqrt_bias_correction2 for x[i] >= 0 or NaN, correctly rounded, as
// FusedAdamStep divides on `path` (without a divide where the path has FMA). Needs
// 0 < sqrt_bias_correction2 <= 1, as MakeAdamStepScalars gives. Exposed for its test.
void DivideBySqrtBiasCorrection(const AdamStepScalars& s, std::int64_t n, const float* x,
                                float* out, GemmPath path = GemmPath::kAuto);

// target = tau * online + (1 - tau) * target (the authors' Polyak update, in float).
void SoftUpdate(double tau, std::int64_t n, const float* online, float* target);

// sum x_i^2, accumulated in double.
double SquaredNorm(std::int64_t n, const float* x);

}  // namespace fullcycle::agents
