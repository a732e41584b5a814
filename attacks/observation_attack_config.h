// The options of an observation attack (`type: observation`) and their validation, without
// LibTorch: what reading a config needs of the attack (observation_attack.h runs it).
#pragma once

#include <vector>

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

// Throws std::invalid_argument naming `where` for a bad field.
void Validate(const ObservationAttackConfig& config, const char* where);

}  // namespace fullcycle::attacks
