// AgentConfig: defaults are the authors', validation names the key path, enum tables round-trip.
#include "agents/agent_config.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "agents/q_network.h"
#include "test/agents/torch_catch.h"  // after the torch headers: Catch2's CHECK, not glog's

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
  SECTION("sizes beyond the bounds") {
    config.network.hidden = {64, 5000};
    CHECK(ErrorOf(config) ==
          "agent.network.hidden: entry 1 is 5000; every width must be in [1, 4096]");
    config.network.hidden = std::vector<std::int64_t>(9, 8);
    CHECK(ErrorOf(config) == "agent.network.hidden: at most 8 layers, got 9");
    config.network.hidden = {64};
    config.batch_size = 5000;
    CHECK(ErrorOf(config) == "agent.batch_size: must be in [1, 4096], got 5000");
    config.batch_size = 20;
    config.replay_capacity = 10'000'001;
    CHECK(ErrorOf(config) == "agent.replay_capacity: must be in [20, 10000000], got 10000001");
    config.replay_capacity = 4000;
    config.updates = 1'000'000'000'001;
    CHECK(ErrorOf(config) == "agent.updates: must be in [0, 1000000000000], got 1000000000001");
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

TEST_CASE("the parameter count is that of the network the learner builds", "[config]") {
  struct Case {
    Algorithm algorithm;
    DuelingLayout layout;
    std::vector<std::int64_t> hidden;
    std::vector<std::int64_t> stream_hidden;
  };
  const std::vector<Case> cases = {
      {Algorithm::kDqn, DuelingLayout::kSeparateStreams, {1024, 1024}, {1024}},
      {Algorithm::kDoubleDqn, DuelingLayout::kSeparateStreams, {}, {}},
      {Algorithm::kDuelingDqn, DuelingLayout::kSeparateStreams, {64, 32}, {48}},
      {Algorithm::kDuelingDqn, DuelingLayout::kSeparateStreams, {64}, {}},
      {Algorithm::kDuelingDqn, DuelingLayout::kSharedTrunk, {64, 32}, {16, 8}},
  };
  for (const Case& c : cases) {
    AgentConfig config;
    config.algorithm = c.algorithm;
    config.network.dueling_layout = c.layout;
    config.network.hidden = c.hidden;
    config.network.stream_hidden = c.stream_hidden;
    const auto network = MakeQNetwork(MakeQNetworkSpec(config, 20, 5));
    std::int64_t parameters = 0;
    for (const auto& tensor : network->parameters()) parameters += tensor.numel();
    INFO(EnumToName(kAlgorithmNames, c.algorithm));
    CHECK(QNetworkParameterCount(config, 20, 5) == parameters);
  }
}

}  // namespace
}  // namespace fullcycle::agents
