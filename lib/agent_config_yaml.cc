// Field table of the `agent:` section: every AgentConfig knob by its YAML name.
#include "lib/agent_config_yaml.h"

#include <stdexcept>
#include <string>

#include "env/types.h"
#include "lib/yaml_enum.h"

namespace fullcycle::lib {
namespace {

using agents::AgentConfig;

FieldTable<agents::NetworkConfig> MakeNetworkTable() {
  using agents::NetworkConfig;
  const Allowed widths =
      Range(1, agents::kMaxLayerWidth)
          .And("at most " + std::to_string(agents::kMaxHiddenLayers) + " layers");
  FieldTable<NetworkConfig> table;
  table
      .Add("hidden", &NetworkConfig::hidden,
           {"[units] hidden widths of the MLP; of the trunk for a shared_trunk dueling net",
            widths.Given("at least one layer for a shared_trunk dueling net")})
      .Add("stream_hidden", &NetworkConfig::stream_hidden,
           {"[units] hidden widths of each dueling stream, V and A alike", widths});
  AddEnum(table, "dueling_layout", &NetworkConfig::dueling_layout, agents::kDuelingLayoutNames,
          "dueling net: V and A each read the observation, or share a trunk of `hidden`");
  AddEnum(table, "activation", &NetworkConfig::activation, agents::kActivationNames,
          "nonlinearity after every hidden layer");
  AddEnum(table, "init", &NetworkConfig::init, agents::kInitSchemeNames,
          "weight init: PyTorch's default, or N(0, init_sigma) weights with default biases");
  table.Add("init_sigma", &NetworkConfig::init_sigma,
            {"standard deviation of the normal weight init",
             Above(0).Given("checked when init is normal")});
  return table;
}

FieldTable<agents::ExplorationConfig> MakeExplorationTable() {
  using agents::ExplorationConfig;
  FieldTable<ExplorationConfig> table;
  AddEnum(table, "schedule", &ExplorationConfig::schedule, agents::kEpsilonScheduleNames,
          "epsilon over env steps (warm-up included): constant start, or decaying to end");
  table
      .Add("start", &ExplorationConfig::start,
           {"[probability] epsilon at step 0, and always for constant", Range(0, 1)})
      .Add("end", &ExplorationConfig::end,
           {"[probability] final epsilon of linear and exponential", Range(0, 1)})
      .Add("decay_steps", &ExplorationConfig::decay_steps,
           {"[env steps] linear: steps to reach end; exponential: e-folding steps", AtLeast(1)});
  return table;
}

// The learner's budget and replay sizes.
void AddSizes(FieldTable<AgentConfig>& table) {
  table
      .Add("batch_size", &AgentConfig::batch_size,
           {"[transitions] per update",
            Range(1, agents::kMaxBatchSize).Given("<= warmup <= replay_capacity")})
      .Add("replay_capacity", &AgentConfig::replay_capacity,
           {"[transitions] replay ring-buffer size",
            Rule("[batch_size, " + std::to_string(agents::kMaxReplayCapacity) +
                 "], and the buffer at most " + std::to_string(kMaxReplayBytes >> 30) + " GiB")})
      .Add("warmup", &AgentConfig::warmup,
           {"[transitions] learning starts once the buffer holds this many",
            Rule("[batch_size, replay_capacity]")})
      .Add("updates", &AgentConfig::updates,
           {"[gradient steps] the training budget", Range(0, agents::kMaxUpdates)});
}

FieldTable<AgentConfig> MakeAgentTable() {
  FieldTable<AgentConfig> table;
  AddEnum(table, "algorithm", &AgentConfig::algorithm, agents::kAlgorithmNames,
          "the learner: DQN, Double DQN, or Dueling DQN (with the Double DQN target)");
  table.AddSection("network", &AgentConfig::network, MakeNetworkTable())
      .Add("lr", &AgentConfig::lr, {"Adam learning rate", Above(0)})
      .Add("gamma", &AgentConfig::gamma, {"discount factor per env step", Range(0, 1)});
  AddSizes(table);
  AddEnum(table, "loss", &AgentConfig::loss, agents::kLossNames, "TD loss, mean over the batch");
  table
      .Add("huber_delta", &AgentConfig::huber_delta,
           {"[Q units] Huber threshold", Above(0).Given("checked when loss is huber")})
      .Add("max_grad_norm", &AgentConfig::max_grad_norm,
           {"clip the global L2 gradient norm to this", AtLeast(0).And("0 = no clipping")});
  AddEnum(table, "target_update", &AgentConfig::target_update, agents::kTargetUpdateNames,
          "target network: copied (hard) or Polyak-averaged by tau (soft)");
  table
      .Add("target_update_every", &AgentConfig::target_update_every,
           {"[updates] period of the target update, from update 0", AtLeast(1)})
      .Add("tau", &AgentConfig::tau,
           {"soft update: weight of the online net",
            AboveUpTo(0, 1).Given("checked when target_update is soft")})
      .Add("bootstrap_terminals", &AgentConfig::bootstrap_terminals,
           {"true: no done mask in the TD target (the authors' code)"})
      .AddSection("epsilon", &AgentConfig::epsilon, MakeExplorationTable());
  return table;
}

}  // namespace

const FieldTable<agents::AgentConfig>& AgentFieldTable() {
  static const FieldTable<agents::AgentConfig> table = MakeAgentTable();
  return table;
}

std::vector<KeyRow> AgentKeyRows() { return AgentFieldTable().Rows(agents::AgentConfig{}); }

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
