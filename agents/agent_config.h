// AgentConfig: every knob of a DQN / Double DQN / Dueling DQN learner, with documented defaults.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fullcycle::agents {

enum class Algorithm { kDqn, kDoubleDqn, kDuelingDqn };
enum class Activation { kRelu, kTanh };
enum class InitScheme { kTorchDefault, kNormal };
enum class DuelingLayout { kSharedTrunk, kSeparateStreams };
enum class LossKind { kMse, kHuber };
enum class TargetUpdateKind { kHard, kSoft };
enum class EpsilonScheduleKind { kConstant, kLinear, kExponential };

// One row of a name <-> enum table (the YAML spelling of a value).
template <typename E>
struct EnumName {
  std::string_view name;
  E value;
};

inline constexpr std::array<EnumName<Algorithm>, 3> kAlgorithmNames = {{
    {"dqn", Algorithm::kDqn},
    {"double_dqn", Algorithm::kDoubleDqn},
    {"dueling_dqn", Algorithm::kDuelingDqn},
}};
inline constexpr std::array<EnumName<Activation>, 2> kActivationNames = {{
    {"relu", Activation::kRelu},
    {"tanh", Activation::kTanh},
}};
inline constexpr std::array<EnumName<InitScheme>, 2> kInitSchemeNames = {{
    {"torch_default", InitScheme::kTorchDefault},
    {"normal", InitScheme::kNormal},
}};
inline constexpr std::array<EnumName<DuelingLayout>, 2> kDuelingLayoutNames = {{
    {"shared_trunk", DuelingLayout::kSharedTrunk},
    {"separate_streams", DuelingLayout::kSeparateStreams},
}};
inline constexpr std::array<EnumName<LossKind>, 2> kLossNames = {{
    {"mse", LossKind::kMse},
    {"huber", LossKind::kHuber},
}};
inline constexpr std::array<EnumName<TargetUpdateKind>, 2> kTargetUpdateNames = {{
    {"hard", TargetUpdateKind::kHard},
    {"soft", TargetUpdateKind::kSoft},
}};
inline constexpr std::array<EnumName<EpsilonScheduleKind>, 3> kEpsilonScheduleNames = {{
    {"constant", EpsilonScheduleKind::kConstant},
    {"linear", EpsilonScheduleKind::kLinear},
    {"exponential", EpsilonScheduleKind::kExponential},
}};

// The value spelled `name` in `table`, or nullopt.
template <typename E, std::size_t N>
constexpr std::optional<E> EnumFromName(const std::array<EnumName<E>, N>& table,
                                        std::string_view name) {
  for (const auto& row : table) {
    if (row.name == name) return row.value;
  }
  return std::nullopt;
}

// The spelling of `value` in `table` ("?" for a value outside the table).
template <typename E, std::size_t N>
constexpr std::string_view EnumToName(const std::array<EnumName<E>, N>& table, E value) {
  for (const auto& row : table) {
    if (row.value == value) return row.name;
  }
  return "?";
}

// "a | b | c": the allowed spellings, for error messages.
template <typename E, std::size_t N>
std::string AllowedNames(const std::array<EnumName<E>, N>& table) {
  std::string out;
  for (const auto& row : table) {
    if (!out.empty()) out += " | ";
    out += row.name;
  }
  return out;
}

// Adam's constants (torch.optim.Adam defaults; the authors change none of them).
inline constexpr double kAdamBeta1 = 0.9;
inline constexpr double kAdamBeta2 = 0.999;
inline constexpr double kAdamEps = 1e-8;

// The Q-network's shape and initialisation.
struct NetworkConfig {
  // Hidden widths of the MLP; for a shared_trunk dueling net, the trunk's widths (units).
  std::vector<std::int64_t> hidden = {1024, 1024};
  // Hidden widths of each dueling stream, V and A alike (units). Authors: one layer of 1024.
  std::vector<std::int64_t> stream_hidden = {1024};
  // Dueling layout: separate_streams (authors: V and A each read the observation) or shared_trunk.
  DuelingLayout dueling_layout = DuelingLayout::kSeparateStreams;
  Activation activation = Activation::kRelu;  // nonlinearity after every hidden layer
  // torch_default: kaiming-uniform +-1/sqrt(fan_in) on weights and biases; normal: weights
  // ~ N(0, init_sigma), biases as torch_default (the authors' `weight.data.normal_(0, 0.1)`).
  InitScheme init = InitScheme::kTorchDefault;
  double init_sigma = 0.1;  // standard deviation of the normal weight init (weight units)
};

// Epsilon-greedy exploration, as a function of env steps taken (warm-up included).
struct ExplorationConfig {
  EpsilonScheduleKind schedule = EpsilonScheduleKind::kLinear;  // authors: constant 0.1
  double start = 1.0;                // epsilon at step 0, and always for constant (probability)
  double end = 0.05;                 // final epsilon of linear / exponential (probability)
  std::int64_t decay_steps = 20000;  // linear: steps to reach `end`; exponential: e-folding steps
};

// A learner's configuration. Defaults: the paper's Table 1 numbers (lr, gamma, batch, memory,
// train_times) and its Eq. 2 (a periodically copied target); where the paper is silent, textbook
// DQN (done mask, PyTorch initialisation, decaying epsilon). The authors' code differs (soft
// updates, no done mask, N(0, 0.1) weights, constant epsilon 0.1): set those explicitly.
struct AgentConfig {
  Algorithm algorithm =
      Algorithm::kDqn;  // dqn | double_dqn | dueling_dqn (dueling + double target)
  NetworkConfig network;
  double lr = 1e-3;                     // Adam learning rate (per update)
  double gamma = 0.9;                   // discount factor (per env step)
  std::int64_t batch_size = 20;         // transitions per update
  std::int64_t replay_capacity = 4000;  // ring-buffer size (transitions)
  std::int64_t warmup = 4000;           // learning starts once the buffer holds this (transitions)
  std::int64_t updates = 200000;        // update budget (gradient steps)
  LossKind loss = LossKind::kMse;       // mean over the batch
  double huber_delta = 1.0;             // Huber threshold (Q units), huber loss only
  double max_grad_norm = 0.0;           // clip the global L2 grad norm to this; 0 = off
  TargetUpdateKind target_update = TargetUpdateKind::kHard;  // hard copy or Polyak average
  std::int64_t target_update_every = 500;  // period (updates); checked before counting: update 0
  double tau = 0.01;                 // soft-update weight of the online net (authors' DDQN: 0.1)
  bool bootstrap_terminals = false;  // true: no done mask in the target (authors' code)
  ExplorationConfig epsilon;
};

// Upper bounds of the sizes a config sets: far beyond the paper's (two layers of 1024, batches
// of 20, 4,000 transitions, 200,000 updates), they keep a learner's memory and an update's time
// bounded (see CheckAgentFitsObservation for the limits that depend on the observation).
inline constexpr std::size_t kMaxHiddenLayers = 8;              // per list (hidden, stream_hidden)
inline constexpr std::int64_t kMaxLayerWidth = 4096;            // [units]
inline constexpr std::int64_t kMaxBatchSize = 4096;             // [transitions]
inline constexpr std::int64_t kMaxReplayCapacity = 10'000'000;  // [transitions]
inline constexpr std::int64_t kMaxUpdates = 1'000'000'000'000;  // [updates]

// Throws std::invalid_argument naming the key path below `where` (e.g. "agent.lr: must be > 0")
// on the first bad field, with the allowed values or range.
void Validate(const AgentConfig& config, std::string_view where);

// The number of parameters (weights and biases) of the config's Q-network for `obs_size` inputs
// and `num_actions` outputs (what the Learner builds; the target network is as large again).
std::int64_t QNetworkParameterCount(const AgentConfig& config, std::int64_t obs_size,
                                    std::int64_t num_actions);

// Whether the algorithm uses the dueling network.
constexpr bool UsesDuelingNetwork(Algorithm algorithm) {
  return algorithm == Algorithm::kDuelingDqn;
}
// Whether the target's next action comes from the online network (the Double DQN target).
constexpr bool UsesDoubleTarget(Algorithm algorithm) { return algorithm != Algorithm::kDqn; }

}  // namespace fullcycle::agents
