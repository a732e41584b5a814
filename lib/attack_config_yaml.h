// The `attacks:` section of a YAML config: a list of `{type: reward|observation|action, ...}`
// entries <-> attacks::AttackConfig, read with one field table per attack type.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "attacks/attack_set.h"
#include "env/config.h"
#include "lib/json_text.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// Reads the list (null = no attacks). Throws ConfigError("<file>: attacks[i].<key>: <problem>")
// for a bad type, an unknown key (listing the valid ones) or a value out of range.
std::vector<attacks::AttackConfig> ReadAttacksSection(const YAML::Node& section,
                                                      const std::string& file);

// The most gradient passes per attacked step (pgd_steps) and draws per obstacle (max_attempts):
// bounds on the work of one env step.
inline constexpr int kMaxPgdSteps = 1000;
inline constexpr int kMaxPlacementAttempts = 1000;

// Checks the attacks against the env they wrap: one lane weight per lane, the reference layout's
// five lanes, observation rows and feature columns that exist (each listed once). Throws
// ConfigError("<file>: attacks[i].<key>: <problem>").
void CheckAttacksFitEnv(const std::vector<attacks::AttackConfig>& list,
                        const env::HighwayConfig& env, const std::string& file);

// The `attacks:` list of a config file, its `defaults:` includes merged in (none if absent).
std::vector<attacks::AttackConfig> LoadAttacksSection(const std::string& file);

// Every entry with every field, `type` first: what ReadAttacksSection reads back.
Json AttacksToJson(const std::vector<attacks::AttackConfig>& list);

// The documented keys of one attack type: `type`, then the type's own, with their defaults.
struct AttackKeys {
  std::string type;
  std::vector<KeyRow> rows;
};
// Every attack type's keys, in the order of the factory table.
std::vector<AttackKeys> AttackKeyRows();

}  // namespace fullcycle::lib
