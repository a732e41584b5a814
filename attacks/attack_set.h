// The attacks a run lists under `attacks:`: their configs, and the explicit name -> factory
// table that turns the list into env decorators (composed in list order), each attack drawing
// from its own stream of the run seed. Without LibTorch: the observation attacks' hook, which
// needs it, is built by observation_chain.h.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "attacks/lane_obstacles.h"
#include "attacks/observation_attack_config.h"
#include "attacks/reward_capping.h"
#include "env/types.h"

namespace fullcycle::attacks {

// One entry of the list: `type: reward` (capping), `observation` (FGSM/PGD/uniform) or
// `action` (lane-restriction obstacles), with that attack's options.
struct AttackConfig {
  std::variant<RewardCappingConfig, ObservationAttackConfig, LaneObstaclesConfig> options;
};

// The `type:` spelling of an entry, and the list of valid spellings ("reward | ...").
const char* AttackTypeName(const AttackConfig& attack);
std::string AttackTypeNames();
// The valid spellings, in table order.
std::vector<std::string> AttackTypes();
// A default-configured attack of a type; false if the name is unknown.
bool MakeDefaultAttack(const std::string& type, AttackConfig& out);

using EnvWrapper = std::function<std::unique_ptr<env::Env>(std::unique_ptr<env::Env>)>;

// Whether an observation attack of the list asks replay to store perturbed observations.
bool StoresPerturbedObservations(const std::vector<AttackConfig>& attacks);

// The stream of the attack at `index` of the list: DeriveSeed(run_seed, kAttackStreamBase + i).
inline constexpr std::uint64_t kAttackStreamBase = 0x61740000;  // "at"
std::uint64_t AttackSeed(std::uint64_t run_seed, std::size_t index);

// The env decorators of the list, in list order (the first wraps the simulator).
std::vector<EnvWrapper> BuildEnvWrappers(const std::vector<AttackConfig>& attacks,
                                         std::uint64_t run_seed);
}  // namespace fullcycle::attacks
