// Observation attacks on the agent's own Q-network: FGSM (FullCycle paper Eq. 5), its iterated
// form PGD, and random sign noise of the same size as a gradient-free baseline.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "env/numpy_rng.h"
#include "env/types.h"

namespace fullcycle::agents {
class Learner;
}

namespace fullcycle::attacks {

enum class ObservationMethod {
  kFgsm,     // x + eps sign(grad_x L), one step
  kPgd,      // iterated FGSM projected onto the eps ball
  kUniform,  // x + eps s, s a uniformly random sign per entry
};

// The objective L the gradient methods ascend.
enum class ObservationLoss {
  kCrossEntropy,  // cross-entropy of softmax(Q(x)) against the greedy action (paper, default)
  kNegMaxQ,       // -max_a Q(x, a) (the authors' code)
};

struct ObservationAttackConfig {
  ObservationMethod method = ObservationMethod::kFgsm;    // fgsm | pgd | uniform
  ObservationLoss loss = ObservationLoss::kCrossEntropy;  // cross_entropy | neg_max_q
  double eps = 0.05;              // [normalised obs units] L-inf radius of the perturbation
  bool clip = true;               // clip x_adv to the observation bounds of Spec()
  std::vector<int> rows;          // observation rows that may change (empty = all)
  std::vector<int> features;      // feature columns that may change (empty = all)
  double probability = 1.0;       // [-] chance that a step is attacked
  int pgd_steps = 10;             // [iterations] of pgd
  double pgd_step_size = 0.0125;  // [normalised obs units] per pgd iteration
  // Replay stores the perturbed observations (s and s' as the agent saw them) instead of the
  // clean ones (the paper's and the authors' choice, the default).
  bool store_perturbed = false;
};

// sign(dL/dx) at the observation x (0 where the gradient is 0) for the learner's online
// network, by its fused kernels (no autograd; parameters and their gradients untouched).
void GradientSign(agents::Learner& learner, std::span<const float> x, ObservationLoss loss,
                  std::span<float> sign);

// Throws std::invalid_argument naming `where` for a bad field.
void Validate(const ObservationAttackConfig& config, const char* where);

class ObservationAttack {
 public:
  // `spec` gives the shape and the clipping bounds; `seed` is this attack's stream.
  ObservationAttack(const ObservationAttackConfig& config, const env::EnvSpec& spec,
                    std::uint64_t seed);

  // Perturbs `obs` in place for the learner's greedy choice. Parameter gradients are untouched.
  void Perturb(agents::Learner& learner, std::span<float> obs);

  // The 0/1 mask of entries that may change (row-major like the observation).
  const std::vector<float>& mask() const { return mask_; }
  // The attack's own stream (probability draws, uniform noise): carried across episodes.
  const env::NumpyRng& rng() const { return rng_; }
  env::NumpyRng& rng() { return rng_; }

 private:
  ObservationAttackConfig config_;
  env::EnvSpec spec_;
  std::vector<float> mask_;
  env::NumpyRng rng_;
  std::vector<float> clean_;  // Perturb's scratch: the observation before the attack
  std::vector<float> sign_;   // and the gradient's sign
};

}  // namespace fullcycle::attacks
