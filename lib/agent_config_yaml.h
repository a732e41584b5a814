// The `agent:` section of a YAML config <-> agents::AgentConfig.
#pragma once

#include <yaml-cpp/yaml.h>

#include "agents/agent_config.h"
#include "lib/json_text.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// The fields of AgentConfig (nested: network, epsilon).
const FieldTable<agents::AgentConfig>& AgentFieldTable();

// Reads an `agent:` section over the defaults and validates it. Throws ConfigError
// ("<file>: agent.<key.path>: <problem>").
agents::AgentConfig ReadAgentSection(const YAML::Node& section, const std::string& file);

}  // namespace fullcycle::lib
