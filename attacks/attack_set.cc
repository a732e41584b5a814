// The name -> factory table of the attacks.
#include "attacks/attack_set.h"

#include <algorithm>
#include <array>

#include "env/numpy_rng.h"

namespace fullcycle::attacks {
namespace {

// One attack type: its name, a default config, and the env decorator it adds to a run (null for
// the observation attack, which observation_chain.h builds).
struct AttackFactory {
  const char* name;
  AttackConfig (*make_default)();
  EnvWrapper (*wrap)(const AttackConfig&, std::uint64_t seed);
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

// The table, in the order of the variant's alternatives.
const std::array<AttackFactory, 3> kFactories = {{
    {"reward", [] { return AttackConfig{RewardCappingConfig{}}; }, &WrapReward},
    {"observation", [] { return AttackConfig{ObservationAttackConfig{}}; }, nullptr},
    {"action", [] { return AttackConfig{LaneObstaclesConfig{}}; }, &WrapObstacles},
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

}  // namespace fullcycle::attacks
