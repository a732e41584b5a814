// The observation attacks of a run's list, applied in list order.
#include "attacks/observation_chain.h"

#include <utility>

#include "env/state_io.h"

namespace fullcycle::attacks {

void ObservationAttackChain::Perturb(agents::Learner& learner, std::span<float> obs) {
  for (const auto& attack : attacks_) attack->Perturb(learner, obs);
}

void ObservationAttackChain::SaveCarriedState(env::StateWriter& out) const {
  for (const auto& attack : attacks_) out.PutRng(attack->rng().state());
}

void ObservationAttackChain::LoadCarriedState(env::StateReader& in) {
  for (const auto& attack : attacks_) attack->rng().set_state(in.GetRng());
}

std::shared_ptr<ObservationAttackChain> BuildObservationChain(
    const std::vector<AttackConfig>& attacks, std::uint64_t run_seed, const env::EnvSpec& spec) {
  std::vector<std::shared_ptr<ObservationAttack>> list;
  for (std::size_t i = 0; i < attacks.size(); ++i) {
    const auto* config = std::get_if<ObservationAttackConfig>(&attacks[i].options);
    if (config != nullptr) {
      list.push_back(std::make_shared<ObservationAttack>(*config, spec, AttackSeed(run_seed, i)));
    }
  }
  if (list.empty()) return nullptr;
  return std::make_shared<ObservationAttackChain>(std::move(list));
}

ObservationHook AsHook(std::shared_ptr<ObservationAttackChain> chain) {
  if (!chain) return {};
  return [chain = std::move(chain)](agents::Learner& learner, std::span<float> obs) {
    chain->Perturb(learner, obs);
  };
}

ObservationHook BuildObservationHook(const std::vector<AttackConfig>& attacks,
                                     std::uint64_t run_seed, const env::EnvSpec& spec) {
  return AsHook(BuildObservationChain(attacks, run_seed, spec));
}

}  // namespace fullcycle::attacks
