// Reward capping (Eq. 8) as an env decorator.
#include "attacks/reward_capping.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "env/state_io.h"

namespace fullcycle::attacks {

void Validate(const RewardCappingConfig& config, const char* where) {
  if (!std::isfinite(config.eps) || config.eps < 0.0 || config.eps > 2.0) {
    throw std::invalid_argument(std::string(where) + ".eps: must be in [0, 2]");
  }
  if (!std::isfinite(config.initial_max)) {
    throw std::invalid_argument(std::string(where) + ".initial_max: must be finite");
  }
}

RewardCapping::RewardCapping(std::unique_ptr<env::Env> inner, const RewardCappingConfig& config)
    : EnvDecorator(std::move(inner)), config_(config), r_max_(config.initial_max) {
  Validate(config_, "reward");
}

double RewardCapping::Cap(double reward, double eps, double& r_max) {
  r_max = std::max(r_max, reward);
  return reward >= r_max ? (2.0 - eps) * r_max - reward : reward;
}

env::ResetResult RewardCapping::Reset(std::optional<std::uint64_t> seed) {
  if (seed || config_.scope == CapScope::kEpisode) r_max_ = config_.initial_max;
  return inner().Reset(seed);
}

env::StepResult RewardCapping::Step(int action) {
  env::StepResult result = inner().Step(action);
  result.reward = Cap(result.reward, config_.eps, r_max_);
  return result;
}

void RewardCapping::SaveCarriedState(env::StateWriter& out) const {
  EnvDecorator::SaveCarriedState(out);
  out.PutDouble(r_max_);
}

void RewardCapping::LoadCarriedState(env::StateReader& in) {
  EnvDecorator::LoadCarriedState(in);
  r_max_ = in.GetDouble();
}

std::unique_ptr<env::Env> RewardCapping::Clone() const {
  return std::make_unique<RewardCapping>(*this);
}

}  // namespace fullcycle::attacks
