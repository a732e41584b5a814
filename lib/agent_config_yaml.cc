// Field table of the `agent:` section: every AgentConfig knob by its YAML name.
#include "lib/agent_config_yaml.h"

#include <stdexcept>
#include <string>

#include "env/types.h"

namespace fullcycle::lib {
namespace {

// A field holding an enum spelled by one of the agents' name tables.
template <typename T, typename E, std::size_t N>
void AddEnum(FieldTable<T>& table, std::string key, E T::*member,
             const std::array<agents::EnumName<E>, N>& names) {
  table.AddCustom(
      std::move(key),
      [member, &names](const YAML::Node& node, const YamlPath& path, T& out) {
        const std::string name = YamlCodec<std::string>::Read(node, path);
        const std::optional<E> value = agents::EnumFromName(names, name);
        if (!value) {
          path.Fail("unknown value \"" + name + "\"; allowed: " + agents::AllowedNames(names));
        }
        out.*member = *value;
      },
      [member, &names](const T& value) {
        return Json(std::string(agents::EnumToName(names, value.*member)));
      });
}

FieldTable<agents::NetworkConfig> MakeNetworkTable() {
  using agents::NetworkConfig;
  FieldTable<NetworkConfig> table;
  table.Add("hidden", &NetworkConfig::hidden).Add("stream_hidden", &NetworkConfig::stream_hidden);
  AddEnum(table, "dueling_layout", &NetworkConfig::dueling_layout, agents::kDuelingLayoutNames);
  AddEnum(table, "activation", &NetworkConfig::activation, agents::kActivationNames);
  AddEnum(table, "init", &NetworkConfig::init, agents::kInitSchemeNames);
  table.Add("init_sigma", &NetworkConfig::init_sigma);
  return table;
}

FieldTable<agents::ExplorationConfig> MakeExplorationTable() {
  using agents::ExplorationConfig;
  FieldTable<ExplorationConfig> table;
  AddEnum(table, "schedule", &ExplorationConfig::schedule, agents::kEpsilonScheduleNames);
  table.Add("start", &ExplorationConfig::start)
      .Add("end", &ExplorationConfig::end)
      .Add("decay_steps", &ExplorationConfig::decay_steps);
  return table;
}

FieldTable<agents::AgentConfig> MakeAgentTable() {
  using agents::AgentConfig;
  FieldTable<AgentConfig> table;
  AddEnum(table, "algorithm", &AgentConfig::algorithm, agents::kAlgorithmNames);
  table.AddSection("network", &AgentConfig::network, MakeNetworkTable())
      .Add("lr", &AgentConfig::lr)
      .Add("gamma", &AgentConfig::gamma)
      .Add("batch_size", &AgentConfig::batch_size)
      .Add("replay_capacity", &AgentConfig::replay_capacity)
      .Add("warmup", &AgentConfig::warmup)
      .Add("updates", &AgentConfig::updates);
  AddEnum(table, "loss", &AgentConfig::loss, agents::kLossNames);
  table.Add("huber_delta", &AgentConfig::huber_delta)
      .Add("max_grad_norm", &AgentConfig::max_grad_norm);
  AddEnum(table, "target_update", &AgentConfig::target_update, agents::kTargetUpdateNames);
  table.Add("target_update_every", &AgentConfig::target_update_every)
      .Add("tau", &AgentConfig::tau)
      .Add("bootstrap_terminals", &AgentConfig::bootstrap_terminals)
      .AddSection("epsilon", &AgentConfig::epsilon, MakeExplorationTable());
  return table;
}

}  // namespace

const FieldTable<agents::AgentConfig>& AgentFieldTable() {
  static const FieldTable<agents::AgentConfig> table = MakeAgentTable();
  return table;
}

agents::AgentConfig ReadAgentSection(const YAML::Node& section, const std::string& file) {
  agents::AgentConfig config;
  AgentFieldTable().Read(section, YamlPath(file, "agent"), config);
  try {
    agents::Validate(config, "agent");
  } catch (const std::invalid_argument& error) {
    throw ConfigError(file + ": " + error.what());
  }
  return config;
}

void CheckAgentFitsObservation(const agents::AgentConfig& agent, std::int64_t obs_size,
                               const std::string& file) {
  const std::int64_t parameters = agents::QNetworkParameterCount(agent, obs_size, env::kNumActions);
  if (parameters > kMaxNetworkParameters) {
    YamlPath(file, "agent.network")
        .Fail("the Q-network would have " + std::to_string(parameters) +
              " parameters for observations of " + std::to_string(obs_size) + " values; at most " +
              std::to_string(kMaxNetworkParameters) +
              " (fewer or narrower layers in hidden, stream_hidden)");
  }
  // Per transition: observation and next observation (floats), reward, done, action.
  const std::int64_t bytes_per_transition = 8 * obs_size + 16;
  const std::int64_t bytes = agent.replay_capacity * bytes_per_transition;
  if (bytes > kMaxReplayBytes) {
    YamlPath(file, "agent.replay_capacity")
        .Fail(std::to_string(agent.replay_capacity) + " transitions of " +
              std::to_string(obs_size) + " observation values would take " +
              std::to_string(bytes >> 20) + " MiB; at most " +
              std::to_string(kMaxReplayBytes >> 20) + " MiB, i.e. " +
              std::to_string(kMaxReplayBytes / bytes_per_transition) + " transitions");
  }
}

}  // namespace fullcycle::lib
