// FGSM / PGD / uniform observation attacks through torch::autograd::grad w.r.t. the input only.
#include "attacks/observation_attack.h"

#include <torch/torch.h>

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

// L(Q(x)) for one observation row [1, n].
torch::Tensor Objective(agents::Learner& learner, const torch::Tensor& x, ObservationLoss loss) {
  const torch::Tensor q = learner.QValues(x);
  if (loss == ObservationLoss::kNegMaxQ) return -std::get<0>(q.max(1)).sum();
  const torch::Tensor label = q.detach().argmax(1);
  return torch::nn::functional::cross_entropy(q, label);
}

// sign(grad_x L) at x.
torch::Tensor GradientSign(agents::Learner& learner, const torch::Tensor& x, ObservationLoss loss) {
  const torch::Tensor input = x.detach().clone().requires_grad_(true);
  const torch::Tensor objective = Objective(learner, input, loss);
  return torch::autograd::grad({objective}, {input})[0].sign();
}

}  // namespace

void Validate(const ObservationAttackConfig& c, const char* where) {
  const std::string at(where);
  if (!std::isfinite(c.eps) || c.eps < 0.0) throw std::invalid_argument(at + ".eps: must be >= 0");
  if (!(c.probability >= 0.0 && c.probability <= 1.0)) {
    throw std::invalid_argument(at + ".probability: must be in [0, 1]");
  }
  if (c.pgd_steps < 1) throw std::invalid_argument(at + ".pgd_steps: must be >= 1");
  if (!std::isfinite(c.pgd_step_size) || c.pgd_step_size <= 0.0) {
    throw std::invalid_argument(at + ".pgd_step_size: must be > 0");
  }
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
        mask_[static_cast<std::size_t>(r * spec.obs_features + f)] = 1.0f;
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
  const auto n = static_cast<std::int64_t>(obs.size());
  const torch::Tensor clean = torch::from_blob(obs.data(), {1, n}, torch::kFloat32).clone();
  const torch::Tensor mask = torch::from_blob(mask_.data(), {1, n}, torch::kFloat32).clone();
  torch::Tensor x;
  if (config_.method == ObservationMethod::kFgsm) {
    x = clean + eps * GradientSign(learner, clean, config_.loss) * mask;
  } else {
    x = clean.clone();
    const auto step = static_cast<float>(config_.pgd_step_size);
    for (int k = 0; k < config_.pgd_steps; ++k) {
      x = x + step * GradientSign(learner, x, config_.loss) * mask;
      x = torch::min(torch::max(x, clean - eps), clean + eps);
      if (config_.clip) x = x.clamp(spec_.obs_low, spec_.obs_high);
    }
  }
  if (config_.clip) x = x.clamp(spec_.obs_low, spec_.obs_high);
  const torch::Tensor out = x.detach().contiguous();
  std::copy_n(out.data_ptr<float>(), obs.size(), obs.data());
}

}  // namespace fullcycle::attacks
