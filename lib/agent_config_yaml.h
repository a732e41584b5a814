// The `agent:` section of a YAML config <-> agents::AgentConfig.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "agents/agent_config.h"
#include "lib/json_text.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// The fields of AgentConfig (nested: network, epsilon).
const FieldTable<agents::AgentConfig>& AgentFieldTable();
// Its documented keys, with the defaults of AgentConfig.
std::vector<KeyRow> AgentKeyRows();

// Reads an `agent:` section over the defaults and validates it. Throws ConfigError
// ("<file>: agent.<key.path>: <problem>").
agents::AgentConfig ReadAgentSection(const YAML::Node& section, const std::string& file);

// The largest Q-network [parameters] (the paper's DQN has 1.1 million) and replay storage
// [bytes] a config may ask for: bounds on what a learner allocates.
inline constexpr std::int64_t kMaxNetworkParameters = 20'000'000;
inline constexpr std::int64_t kMaxReplayBytes = std::int64_t{4} << 30;

// Checks the Q-network's and the replay buffer's size for observations of `obs_size` values.
// Throws ConfigError ("<file>: agent.network: ..." or "<file>: agent.replay_capacity: ...").
void CheckAgentFitsObservation(const agents::AgentConfig& agent, std::int64_t obs_size,
                               const std::string& file);

}  // namespace fullcycle::lib
