// Observation attacks on the agent's own Q-network: FGSM (FullCycle paper Eq. 5), its iterated
// form PGD, and random sign noise of the same size as a gradient-free baseline.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "attacks/observation_attack_config.h"
#include "env/numpy_rng.h"
#include "env/types.h"

namespace fullcycle::agents {
class Learner;
}

namespace fullcycle::attacks {

// sign(dL/dx) at the observation x (0 where the gradient is 0) for the learner's online
// network, by its fused kernels (no autograd; parameters and their gradients untouched).
void GradientSign(agents::Learner& learner, std::span<const float> x, ObservationLoss loss,
                  std::span<float> sign);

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
