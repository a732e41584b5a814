// FGSM / PGD / uniform observation attacks; the input gradient by the learner's fused kernels.
#include "attacks/observation_attack.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "agents/learner.h"

namespace fullcycle::attacks {
namespace {

bool Contains(const std::vector<int>& list, int value) {
  return list.empty() || std::find(list.begin(), list.end(), value) != list.end();
}

void CheckIndices(const std::vector<int>& list, int size, const std::string& where) {
  for (int i : list) {
    if (i < 0 || i >= size) {
      throw std::invalid_argument(where + ": index " + std::to_string(i) + " outside 0.." +
                                  std::to_string(size - 1));
    }
  }
}

// dL/dQ at q: cross-entropy against the greedy label, softmax(q) - onehot(label); -max_a Q,
// -1 at the (first) greedy action.
void LossGradient(ObservationLoss loss, const float* q, int actions, float* grad_q) {
  const int label = static_cast<int>(std::max_element(q, q + actions) - q);
  if (loss == ObservationLoss::kNegMaxQ) {
    std::fill_n(grad_q, actions, 0.0f);
    grad_q[label] = -1.0f;
    return;
  }
  double total = 0.0;
  for (int a = 0; a < actions; ++a) total += std::exp(double{q[a]} - double{q[label]});
  for (int a = 0; a < actions; ++a) {
    const double p = std::exp(double{q[a]} - double{q[label]}) / total;
    grad_q[a] = static_cast<float>(a == label ? p - 1.0 : p);
  }
}

float Sign(float g) { return g > 0.0f ? 1.0f : (g < 0.0f ? -1.0f : 0.0f); }

}  // namespace

void GradientSign(agents::Learner& learner, std::span<const float> x, ObservationLoss loss,
                  std::span<float> sign) {
  const int actions = static_cast<int>(learner.num_actions());
  std::vector<float> grad_q(static_cast<std::size_t>(actions));
  LossGradient(loss, learner.QValuesOf(x.data()), actions, grad_q.data());
  learner.ObservationGradient(grad_q.data(), sign.data());
  for (float& g : sign) g = Sign(g);
}

ObservationAttack::ObservationAttack(const ObservationAttackConfig& config,
                                     const env::EnvSpec& spec, std::uint64_t seed)
    : config_(config), spec_(spec), rng_(seed) {
  Validate(config_, "observation");
  CheckIndices(config_.rows, spec.obs_rows, "observation.rows");
  CheckIndices(config_.features, spec.obs_features, "observation.features");
  mask_.assign(static_cast<std::size_t>(spec.ObsSize()), 0.0f);
  for (int r = 0; r < spec.obs_rows; ++r) {
    for (int f = 0; f < spec.obs_features; ++f) {
      if (Contains(config_.rows, r) && Contains(config_.features, f)) {
        mask_[static_cast<std::size_t>(r) * spec.obs_features + f] = 1.0f;
      }
    }
  }
}

void ObservationAttack::Perturb(agents::Learner& learner, std::span<float> obs) {
  if (obs.size() != mask_.size()) throw std::invalid_argument("observation attack: bad size");
  if (config_.probability < 1.0 && !(rng_.NextDouble() < config_.probability)) return;
  const auto eps = static_cast<float>(config_.eps);
  if (config_.method == ObservationMethod::kUniform) {
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const float sign = (rng_.NextUint64() >> 63) != 0 ? 1.0f : -1.0f;
      obs[i] += eps * sign * mask_[i];
      if (config_.clip) obs[i] = std::clamp(obs[i], spec_.obs_low, spec_.obs_high);
    }
    return;
  }
  // Members, not locals: no allocation per attacked step.
  std::vector<float>& clean = clean_;
  std::vector<float>& sign = sign_;
  clean.assign(obs.begin(), obs.end());
  sign.resize(obs.size());
  auto clip = [&](float& x) {
    if (config_.clip) x = std::clamp(x, spec_.obs_low, spec_.obs_high);
  };
  if (config_.method == ObservationMethod::kFgsm) {
    GradientSign(learner, clean, config_.loss, sign);
    for (std::size_t i = 0; i < obs.size(); ++i) obs[i] = clean[i] + eps * sign[i] * mask_[i];
  } else {
    const auto step = static_cast<float>(config_.pgd_step_size);
    for (int k = 0; k < config_.pgd_steps; ++k) {
      GradientSign(learner, obs, config_.loss, sign);
      for (std::size_t i = 0; i < obs.size(); ++i) {
        obs[i] = std::clamp(obs[i] + step * sign[i] * mask_[i], clean[i] - eps, clean[i] + eps);
        clip(obs[i]);
      }
    }
  }
  for (float& x : obs) clip(x);
}

}  // namespace fullcycle::attacks
