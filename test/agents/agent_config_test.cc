// AgentConfig: defaults are the authors', validation names the key path, enum tables round-trip.
#include "agents/agent_config.h"

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

namespace fullcycle::agents {
namespace {

// The message Validate throws, or "" when it accepts the config.
std::string ErrorOf(const AgentConfig& config) {
  try {
    Validate(config, "agent");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("default AgentConfig is valid: Table 1 numbers, textbook DQN elsewhere", "[config]") {
  const AgentConfig config;
  CHECK(ErrorOf(config).empty());
  CHECK(config.algorithm == Algorithm::kDqn);
  CHECK(config.network.hidden == std::vector<std::int64_t>{1024, 1024});
  CHECK(config.network.init == InitScheme::kTorchDefault);
  CHECK(config.lr == 1e-3);
  CHECK(config.gamma == 0.9);
  CHECK(config.batch_size == 20);
  CHECK(config.replay_capacity == 4000);
  CHECK(config.warmup == 4000);
  CHECK(config.updates == 200000);
  CHECK(config.loss == LossKind::kMse);
  CHECK(config.target_update == TargetUpdateKind::kHard);  // Eq. 2: periodically copied
  CHECK(config.target_update_every == 500);
  CHECK_FALSE(config.bootstrap_terminals);  // terminal transitions are not bootstrapped
  CHECK(config.epsilon.schedule == EpsilonScheduleKind::kLinear);
  CHECK(config.epsilon.start == 1.0);
}

TEST_CASE("Validate names the key path and the rule", "[config]") {
  AgentConfig config;
  SECTION("lr") {
    config.lr = 0.0;
    CHECK(ErrorOf(config) == "agent.lr: must be > 0");
  }
  SECTION("gamma") {
    config.gamma = 1.5;
    CHECK(ErrorOf(config) == "agent.gamma: must be in [0, 1]");
  }
  SECTION("warmup below the batch") {
    config.warmup = 10;
    CHECK(ErrorOf(config) == "agent.warmup: must be in [batch_size, replay_capacity] = [20, 4000]");
  }
  SECTION("warmup above the capacity") {
    config.warmup = 5000;
    CHECK(ErrorOf(config).rfind("agent.warmup:", 0) == 0);
  }
  SECTION("capacity below the batch") {
    config.replay_capacity = 5;
    config.warmup = 5;
    CHECK(ErrorOf(config) == "agent.replay_capacity: must be >= batch_size (20)");
  }
  SECTION("hidden width") {
    config.network.hidden = {64, 0};
    CHECK(ErrorOf(config) == "agent.network.hidden: entry 1 is 0; every width must be >= 1");
  }
  SECTION("init sigma") {
    config.network.init = InitScheme::kNormal;
    config.network.init_sigma = -1.0;
    CHECK(ErrorOf(config) == "agent.network.init_sigma: must be > 0");
  }
  SECTION("tau") {
    config.target_update = TargetUpdateKind::kSoft;
    config.tau = 0.0;
    CHECK(ErrorOf(config) == "agent.tau: must be in (0, 1]");
  }
  SECTION("target period") {
    config.target_update_every = 0;
    CHECK(ErrorOf(config) == "agent.target_update_every: must be >= 1");
  }
  SECTION("grad clip") {
    config.max_grad_norm = -1.0;
    CHECK(ErrorOf(config) == "agent.max_grad_norm: must be >= 0 (0 = no clipping)");
  }
  SECTION("epsilon") {
    config.epsilon.end = 2.0;
    CHECK(ErrorOf(config) == "agent.epsilon.end: must be in [0, 1]");
  }
  SECTION("enum out of the table") {
    config.loss = static_cast<LossKind>(7);
    CHECK(ErrorOf(config) == "agent.loss: must be one of mse | huber");
  }
  SECTION("shared trunk without layers") {
    config.algorithm = Algorithm::kDuelingDqn;
    config.network.dueling_layout = DuelingLayout::kSharedTrunk;
    config.network.hidden = {};
    CHECK(ErrorOf(config).rfind("agent.network.hidden:", 0) == 0);
  }
}

TEST_CASE("enum tables round-trip and list the allowed names", "[config]") {
  for (const auto& row : kAlgorithmNames) {
    CHECK(EnumFromName(kAlgorithmNames, row.name) == row.value);
    CHECK(EnumToName(kAlgorithmNames, row.value) == row.name);
  }
  CHECK(EnumFromName(kAlgorithmNames, "ddqn") == std::nullopt);
  CHECK(AllowedNames(kAlgorithmNames) == "dqn | double_dqn | dueling_dqn");
  CHECK(AllowedNames(kEpsilonScheduleNames) == "constant | linear | exponential");
  CHECK(AllowedNames(kDuelingLayoutNames) == "shared_trunk | separate_streams");
  CHECK(AllowedNames(kInitSchemeNames) == "torch_default | normal");
  CHECK(EnumFromName(kActivationNames, "tanh") == Activation::kTanh);
  CHECK(EnumFromName(kTargetUpdateNames, "hard") == TargetUpdateKind::kHard);
  CHECK(EnumFromName(kLossNames, "huber") == LossKind::kHuber);
}

}  // namespace
}  // namespace fullcycle::agents
