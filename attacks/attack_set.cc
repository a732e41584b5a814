// The name -> factory table of the attacks.
#include "attacks/attack_set.h"

#include <algorithm>
#include <array>

#include "env/state_io.h"

namespace fullcycle::attacks {
namespace {

using ObservationList = std::vector<std::shared_ptr<ObservationAttack>>;

// One attack type: its name, a default config, and what it adds to a run (either may be null).
struct AttackFactory {
  const char* name;
  AttackConfig (*make_default)();
  EnvWrapper (*wrap)(const AttackConfig&, std::uint64_t seed);
  std::shared_ptr<ObservationAttack> (*observe)(const AttackConfig&, std::uint64_t seed,
                                                const env::EnvSpec& spec);
};

EnvWrapper WrapReward(const AttackConfig& attack, std::uint64_t /*seed*/) {
  const auto config = std::get<RewardCappingConfig>(attack.options);
  return [config](std::unique_ptr<env::Env> inner) -> std::unique_ptr<env::Env> {
    return std::make_unique<RewardCapping>(std::move(inner), config);
  };
}

EnvWrapper WrapObstacles(const AttackConfig& attack, std::uint64_t seed) {
  const auto config = std::get<LaneObstaclesConfig>(attack.options);
  return [config, seed](std::unique_ptr<env::Env> inner) -> std::unique_ptr<env::Env> {
    return std::make_unique<LaneObstacles>(std::move(inner), config, seed);
  };
}

std::shared_ptr<ObservationAttack> MakeObservation(const AttackConfig& attack, std::uint64_t seed,
                                                   const env::EnvSpec& spec) {
  return std::make_shared<ObservationAttack>(std::get<ObservationAttackConfig>(attack.options),
                                             spec, seed);
}

// The table, in the order of the variant's alternatives.
const std::array<AttackFactory, 3> kFactories = {{
    {"reward", [] { return AttackConfig{RewardCappingConfig{}}; }, &WrapReward, nullptr},
    {"observation", [] { return AttackConfig{ObservationAttackConfig{}}; }, nullptr,
     &MakeObservation},
    {"action", [] { return AttackConfig{LaneObstaclesConfig{}}; }, &WrapObstacles, nullptr},
}};

const AttackFactory& FactoryOf(const AttackConfig& attack) {
  return kFactories[attack.options.index()];
}

}  // namespace

const char* AttackTypeName(const AttackConfig& attack) { return FactoryOf(attack).name; }

std::string AttackTypeNames() {
  std::string names;
  for (const AttackFactory& factory : kFactories) {
    names += (names.empty() ? "" : " | ") + std::string(factory.name);
  }
  return names;
}

std::vector<std::string> AttackTypes() {
  std::vector<std::string> names;
  for (const AttackFactory& factory : kFactories) names.emplace_back(factory.name);
  return names;
}

bool MakeDefaultAttack(const std::string& type, AttackConfig& out) {
  for (const AttackFactory& factory : kFactories) {
    if (type == factory.name) {
      out = factory.make_default();
      return true;
    }
  }
  return false;
}

std::uint64_t AttackSeed(std::uint64_t run_seed, std::size_t index) {
  return env::DeriveSeed(run_seed, kAttackStreamBase + index);
}

std::vector<EnvWrapper> BuildEnvWrappers(const std::vector<AttackConfig>& attacks,
                                         std::uint64_t run_seed) {
  std::vector<EnvWrapper> wrappers;
  for (std::size_t i = 0; i < attacks.size(); ++i) {
    const AttackFactory& factory = FactoryOf(attacks[i]);
    if (factory.wrap != nullptr)
      wrappers.push_back(factory.wrap(attacks[i], AttackSeed(run_seed, i)));
  }
  return wrappers;
}

bool StoresPerturbedObservations(const std::vector<AttackConfig>& attacks) {
  return std::any_of(attacks.begin(), attacks.end(), [](const AttackConfig& attack) {
    const auto* observation = std::get_if<ObservationAttackConfig>(&attack.options);
    return observation != nullptr && observation->store_perturbed;
  });
}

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
  ObservationList list;
  for (std::size_t i = 0; i < attacks.size(); ++i) {
    const AttackFactory& factory = FactoryOf(attacks[i]);
    if (factory.observe != nullptr) {
      list.push_back(factory.observe(attacks[i], AttackSeed(run_seed, i), spec));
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
