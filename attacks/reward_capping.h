// The reward attack by capping accumulation (FullCycle paper Eq. 8): a reward that ties or sets
// the running maximum is reflected below it, r <- (2 - eps) r_max - r.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "attacks/env_decorator.h"

namespace fullcycle::attacks {

// When the running maximum starts over.
enum class CapScope {
  kEpisode,  // r_max reset at every episode (the paper's reward-only attack, `rew_new_*`)
  kRun,      // r_max kept for the whole run (the authors' FullCycle script, `oar_new_*`)
};

struct RewardCappingConfig {
  double eps = 0.2;                     // [reward units / r_max] reflection margin; 0.2 as coded
  CapScope scope = CapScope::kEpisode;  // episode | run
  double initial_max = 0.0;             // [reward] r_max before the first step (the code's 0)
};

// Throws std::invalid_argument naming `where` for an out-of-range field.
void Validate(const RewardCappingConfig& config, const char* where);

class RewardCapping : public EnvDecorator {
 public:
  RewardCapping(std::unique_ptr<env::Env> inner, const RewardCappingConfig& config);

  // A seeded reset starts the run over (r_max reset in both scopes).
  env::ResetResult Reset(std::optional<std::uint64_t> seed) override;
  // The reward is capped; clean_reward keeps the wrapped env's reward.
  env::StepResult Step(int action) override;
  std::unique_ptr<env::Env> Clone() const override;
  // The wrapped env's, then r_max (kept across episodes in the run scope).
  void SaveCarriedState(env::StateWriter& out) const override;
  void LoadCarriedState(env::StateReader& in) override;

  // The Eq. 8 update of one reward: raises r_max, returns the attacked reward.
  static double Cap(double reward, double eps, double& r_max);

  double running_max() const { return r_max_; }

 private:
  RewardCappingConfig config_;
  double r_max_;
};

}  // namespace fullcycle::attacks
