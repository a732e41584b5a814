// Validation of AgentConfig: ranges and cross-field rules, errors naming the key path.
#include "agents/agent_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fullcycle::agents {
namespace {

// Builds "where.key: message" and throws it.
[[noreturn]] void Fail(std::string_view where, std::string_view key, const std::string& message) {
  std::string path(where);
  if (!path.empty()) path += '.';
  path += key;
  throw std::invalid_argument(path + ": " + message);
}

template <typename E, std::size_t N>
void CheckEnum(const std::array<EnumName<E>, N>& table, E value, std::string_view where,
               std::string_view key) {
  if (EnumToName(table, value) == "?") Fail(where, key, "must be one of " + AllowedNames(table));
}

void CheckPositive(double value, std::string_view where, std::string_view key) {
  if (!(std::isfinite(value) && value > 0.0)) Fail(where, key, "must be > 0");
}

void CheckUnitInterval(double value, std::string_view where, std::string_view key) {
  if (!(value >= 0.0 && value <= 1.0)) Fail(where, key, "must be in [0, 1]");
}

void CheckWidths(const std::vector<std::int64_t>& widths, std::string_view where,
                 std::string_view key) {
  if (widths.size() > kMaxHiddenLayers) {
    Fail(where, key,
         "at most " + std::to_string(kMaxHiddenLayers) + " layers, got " +
             std::to_string(widths.size()));
  }
  for (std::size_t i = 0; i < widths.size(); ++i) {
    if (widths[i] < 1) {
      std::ostringstream message;
      message << "entry " << i << " is " << widths[i] << "; every width must be >= 1";
      Fail(where, key, message.str());
    }
    if (widths[i] > kMaxLayerWidth) {
      Fail(where, key,
           "entry " + std::to_string(i) + " is " + std::to_string(widths[i]) +
               "; every width must be in [1, " + std::to_string(kMaxLayerWidth) + "]");
    }
  }
}

// Weights and biases of a stack of linear layers of `widths` after `inputs` features.
std::int64_t StackParameters(std::int64_t inputs, const std::vector<std::int64_t>& widths) {
  std::int64_t count = 0;
  for (const std::int64_t width : widths) {
    count += (inputs + 1) * width;
    inputs = width;
  }
  return count;
}

// "must be in [low, high], got value" for a value above `high`.
void CheckAtMost(std::int64_t value, std::int64_t low, std::int64_t high, std::string_view where,
                 std::string_view key) {
  if (value > high) {
    Fail(where, key,
         "must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
             std::to_string(value));
  }
}

void ValidateNetwork(const NetworkConfig& network, Algorithm algorithm, std::string_view where) {
  CheckWidths(network.hidden, where, "network.hidden");
  CheckWidths(network.stream_hidden, where, "network.stream_hidden");
  CheckEnum(kDuelingLayoutNames, network.dueling_layout, where, "network.dueling_layout");
  CheckEnum(kActivationNames, network.activation, where, "network.activation");
  CheckEnum(kInitSchemeNames, network.init, where, "network.init");
  if (network.init == InitScheme::kNormal)
    CheckPositive(network.init_sigma, where, "network.init_sigma");
  if (UsesDuelingNetwork(algorithm) && network.dueling_layout == DuelingLayout::kSharedTrunk &&
      network.hidden.empty()) {
    Fail(where, "network.hidden", "a shared_trunk dueling network needs at least one trunk layer");
  }
}

void ValidateExploration(const ExplorationConfig& epsilon, std::string_view where) {
  CheckEnum(kEpsilonScheduleNames, epsilon.schedule, where, "epsilon.schedule");
  CheckUnitInterval(epsilon.start, where, "epsilon.start");
  CheckUnitInterval(epsilon.end, where, "epsilon.end");
  if (epsilon.decay_steps < 1) Fail(where, "epsilon.decay_steps", "must be >= 1");
}

}  // namespace

void Validate(const AgentConfig& config, std::string_view where) {
  CheckEnum(kAlgorithmNames, config.algorithm, where, "algorithm");
  ValidateNetwork(config.network, config.algorithm, where);
  CheckPositive(config.lr, where, "lr");
  CheckUnitInterval(config.gamma, where, "gamma");
  if (config.batch_size < 1) Fail(where, "batch_size", "must be >= 1");
  CheckAtMost(config.batch_size, 1, kMaxBatchSize, where, "batch_size");
  if (config.replay_capacity < config.batch_size) {
    Fail(where, "replay_capacity",
         "must be >= batch_size (" + std::to_string(config.batch_size) + ")");
  }
  CheckAtMost(config.replay_capacity, config.batch_size, kMaxReplayCapacity, where,
              "replay_capacity");
  if (config.warmup < config.batch_size || config.warmup > config.replay_capacity) {
    Fail(where, "warmup",
         "must be in [batch_size, replay_capacity] = [" + std::to_string(config.batch_size) + ", " +
             std::to_string(config.replay_capacity) + "]");
  }
  if (config.updates < 0) Fail(where, "updates", "must be >= 0");
  CheckAtMost(config.updates, 0, kMaxUpdates, where, "updates");
  CheckEnum(kLossNames, config.loss, where, "loss");
  if (config.loss == LossKind::kHuber) CheckPositive(config.huber_delta, where, "huber_delta");
  if (!(std::isfinite(config.max_grad_norm) && config.max_grad_norm >= 0.0)) {
    Fail(where, "max_grad_norm", "must be >= 0 (0 = no clipping)");
  }
  CheckEnum(kTargetUpdateNames, config.target_update, where, "target_update");
  if (config.target_update_every < 1) Fail(where, "target_update_every", "must be >= 1");
  if (config.target_update == TargetUpdateKind::kSoft && !(config.tau > 0.0 && config.tau <= 1.0)) {
    Fail(where, "tau", "must be in (0, 1]");
  }
  ValidateExploration(config.epsilon, where);
}

std::int64_t QNetworkParameterCount(const AgentConfig& config, std::int64_t obs_size,
                                    std::int64_t num_actions) {
  const NetworkConfig& network = config.network;
  if (!UsesDuelingNetwork(config.algorithm)) {
    std::vector<std::int64_t> widths = network.hidden;
    widths.push_back(num_actions);
    return StackParameters(obs_size, widths);
  }
  // Dueling: a value stream (one output) and an advantage stream, after the trunk if shared.
  std::int64_t count = 0;
  std::int64_t stream_inputs = obs_size;
  if (network.dueling_layout == DuelingLayout::kSharedTrunk) {
    count += StackParameters(obs_size, network.hidden);
    if (!network.hidden.empty()) stream_inputs = network.hidden.back();
  }
  std::vector<std::int64_t> value = network.stream_hidden;
  value.push_back(1);
  std::vector<std::int64_t> advantage = network.stream_hidden;
  advantage.push_back(num_actions);
  return count + StackParameters(stream_inputs, value) + StackParameters(stream_inputs, advantage);
}

}  // namespace fullcycle::agents
