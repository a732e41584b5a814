// The observation hook of a run: its list's observation attacks (FGSM / PGD / uniform), applied
// one after another to what the agent sees, each drawing from its own stream of the run seed.
// Needs LibTorch (the gradients); attack_set.h, the rest of the list, does not.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "attacks/attack_set.h"
#include "attacks/observation_attack.h"
#include "env/types.h"

namespace fullcycle::attacks {

using ObservationHook = std::function<void(agents::Learner&, std::span<float>)>;

// The observation attacks of a list, applied one after another, each with its own stream.
class ObservationAttackChain {
 public:
  explicit ObservationAttackChain(std::vector<std::shared_ptr<ObservationAttack>> attacks)
      : attacks_(std::move(attacks)) {}
  void Perturb(agents::Learner& learner, std::span<float> obs);
  // Every attack's stream, in list order (what a resumable checkpoint keeps of them).
  void SaveCarriedState(env::StateWriter& out) const;
  void LoadCarriedState(env::StateReader& in);

 private:
  std::vector<std::shared_ptr<ObservationAttack>> attacks_;
};

// The chain of the list's observation attacks; null if the list has none.
std::shared_ptr<ObservationAttackChain> BuildObservationChain(
    const std::vector<AttackConfig>& attacks, std::uint64_t run_seed, const env::EnvSpec& spec);
// The chain as a hook, or an empty function.
ObservationHook AsHook(std::shared_ptr<ObservationAttackChain> chain);
// AsHook(BuildObservationChain(...)).
ObservationHook BuildObservationHook(const std::vector<AttackConfig>& attacks,
                                     std::uint64_t run_seed, const env::EnvSpec& spec);

}  // namespace fullcycle::attacks
