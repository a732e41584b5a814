// Learner: TD targets of each algorithm against hand-computed values on tiny networks with set
// weights, the target-update schedule, warm-up and budget, acting, determinism.
#include "agents/learner.h"

#include <cmath>
#include <vector>

#include "agents/single_thread.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::agents {
namespace {

// A tiny config: batch 1, no hidden layer (Q is affine), 2 inputs, 2 actions.
AgentConfig TinyConfig(Algorithm algorithm) {
  AgentConfig config;
  config.algorithm = algorithm;
  config.network.hidden = {};
  config.network.stream_hidden = {};
  config.batch_size = 1;
  config.replay_capacity = 1;
  config.warmup = 1;
  config.gamma = 0.5;
  config.target_update = TargetUpdateKind::kSoft;
  config.tau = 0.5;
  config.target_update_every = 1000;
  return config;
}

void Set(const torch::nn::Linear& layer, std::vector<float> weight, std::vector<float> bias) {
  torch::NoGradGuard no_grad;
  layer->weight.copy_(torch::tensor(weight).view(layer->weight.sizes()));
  layer->bias.copy_(torch::tensor(bias));
}

TensorBatch OneTransition(std::vector<float> s, std::int64_t a, float r, std::vector<float> s2,
                          bool done) {
  TensorBatch batch = TensorBatch::Allocate(1, 2);
  batch.states.copy_(torch::tensor({s[0], s[1], s2[0], s2[1]}).view({2, 2}));
  batch.actions[0] = a;
  batch.rewards[0] = r;
  batch.dones[0] = done ? 1.0f : 0.0f;
  return batch;
}

// Online Q(x) = W x + b with W = [[1, 0], [0, 2]], b = [0, 0.5]; target W' = [[3, 0], [0, 1]],
// b' = 0. The first update soft-syncs the target with tau = 0.5 before computing y, so the
// target in use is W_t = [[2, 0], [0, 1.5]], b_t = [0, 0.25].
// s = (1, 1), a = 1, r = 1, s' = (1, 0.8).
//   Q(s)       = (1, 2.5)           -> Q(s, a) = 2.5
//   Q_online(s') = (1, 2.1)         -> argmax 1
//   Q_t(s')    = (2, 1.45)          -> max 2 (DQN), at argmax online 1.45 (double)
void SetMlpWeights(Learner& learner) {
  Set(learner.online().LinearLayers()[0], {1, 0, 0, 2}, {0, 0.5f});
  Set(learner.target().LinearLayers()[0], {3, 0, 0, 1}, {0, 0});
}

TEST_CASE("DQN target: r + gamma max_a Q_target(s', a)", "[learner][targets]") {
  UseSingleThread();
  Learner learner(TinyConfig(Algorithm::kDqn), 2, 2, 1);
  SetMlpWeights(learner);
  const UpdateMetrics m = learner.UpdateOn(OneTransition({1, 1}, 1, 1.0f, {1, 0.8f}, false));
  CHECK(m.target_updated == 1.0);
  CHECK(m.q_mean == Approx(2.5));
  CHECK(m.target_mean == Approx(1.0 + 0.5 * 2.0));
  CHECK(m.loss == Approx((2.5 - 2.0) * (2.5 - 2.0)));
  CHECK(m.td_abs_mean == Approx(0.5));
  // The soft sync really moved the target: W_t[0][0] = 0.5 * 1 + 0.5 * 3.
  CHECK(learner.target().LinearLayers()[0]->weight[0][0].item<float>() == 2.0f);
}

TEST_CASE("Double DQN target: Q_target at argmax Q_online(s')", "[learner][targets]") {
  Learner learner(TinyConfig(Algorithm::kDoubleDqn), 2, 2, 1);
  SetMlpWeights(learner);
  const UpdateMetrics m = learner.UpdateOn(OneTransition({1, 1}, 1, 1.0f, {1, 0.8f}, false));
  CHECK(m.target_mean == Approx(1.0 + 0.5 * 1.45));
  CHECK(m.loss == Approx(std::pow(2.5 - 1.725, 2)));
}

TEST_CASE("the done mask applies only without bootstrap_terminals", "[learner][targets]") {
  AgentConfig config = TinyConfig(Algorithm::kDqn);
  config.bootstrap_terminals = false;
  Learner masked(config, 2, 2, 1);
  SetMlpWeights(masked);
  CHECK(masked.UpdateOn(OneTransition({1, 1}, 1, 1.0f, {1, 0.8f}, true)).target_mean ==
        Approx(1.0));
  AgentConfig authors_config = TinyConfig(Algorithm::kDqn);
  authors_config.bootstrap_terminals = true;  // the authors' code: bootstrap through terminals
  Learner authors(authors_config, 2, 2, 1);
  SetMlpWeights(authors);
  CHECK(authors.UpdateOn(OneTransition({1, 1}, 1, 1.0f, {1, 0.8f}, true)).target_mean ==
        Approx(2.0));
}

// Dueling, separate streams without hidden layers: V(x) = v.x + c, A(x) = W x + d,
// Q = V + A - mean A. Online: v = (1, 1), c = 0; W = [[1, 0], [0, 3]], d = 0.
// Target: v' = (0, 0), c' = 1; W' = [[2, 0], [0, 0]], d' = 0; tau = 0.5 gives
// v_t = (0.5, 0.5), c_t = 0.5, W_t = [[1.5, 0], [0, 1.5]].
// s = (1, 1), a = 0, r = 0, s' = (2, 1).
//   Q(s): V = 2, A = (1, 3), mean 2 -> Q = (1, 3); Q(s, 0) = 1
//   Q_online(s'): V = 3, A = (2, 3) -> argmax 1
//   Q_t(s'): V = 2, A = (3, 1.5), mean 2.25 -> Q = (2.75, 1.25); at action 1: 1.25
TEST_CASE("Dueling DQN: Q = V + A - mean A with the double target", "[learner][targets]") {
  Learner learner(TinyConfig(Algorithm::kDuelingDqn), 2, 2, 1);
  REQUIRE(learner.online().dueling());
  const auto online = learner.online().LinearLayers();  // value.0, advantage.0
  const auto target = learner.target().LinearLayers();
  Set(online[0], {1, 1}, {0});
  Set(online[1], {1, 0, 0, 3}, {0, 0});
  Set(target[0], {0, 0}, {1});
  Set(target[1], {2, 0, 0, 0}, {0, 0});
  const UpdateMetrics m = learner.UpdateOn(OneTransition({1, 1}, 0, 0.0f, {2, 1}, false));
  CHECK(m.q_mean == Approx(1.0));
  CHECK(m.target_mean == Approx(0.5 * 1.25));
  CHECK(m.loss == Approx(std::pow(1.0 - 0.625, 2)));
}

TEST_CASE("huber loss is quadratic inside delta and linear outside", "[learner][targets]") {
  AgentConfig config = TinyConfig(Algorithm::kDqn);
  config.loss = LossKind::kHuber;
  config.huber_delta = 0.2;
  Learner learner(config, 2, 2, 1);
  SetMlpWeights(learner);
  const UpdateMetrics m = learner.UpdateOn(OneTransition({1, 1}, 1, 1.0f, {1, 0.8f}, false));
  CHECK(m.loss == Approx(0.2 * (0.5 - 0.1)));  // |d| = 0.5 > delta
}

// Counts the target syncs over `updates` updates.
int CountSyncs(AgentConfig config, int updates) {
  Learner learner(config, 2, 2, 3);
  const TensorBatch batch = OneTransition({1, 1}, 0, 0.0f, {0, 1}, false);
  int syncs = 0;
  for (int i = 0; i < updates; ++i) syncs += learner.UpdateOn(batch).target_updated > 0.0 ? 1 : 0;
  return syncs;
}

TEST_CASE("the target syncs at update 0 and every period after", "[learner][schedule]") {
  AgentConfig config = TinyConfig(Algorithm::kDqn);
  config.target_update_every = 60;
  CHECK(CountSyncs(config, 1) == 1);
  CHECK(CountSyncs(config, 60) == 1);
  CHECK(CountSyncs(config, 61) == 2);
  CHECK(CountSyncs(config, 121) == 3);
}

TEST_CASE("a hard sync copies the online network", "[learner][schedule]") {
  AgentConfig config = TinyConfig(Algorithm::kDoubleDqn);
  config.target_update = TargetUpdateKind::kHard;
  config.target_update_every = 2;
  Learner learner(config, 2, 2, 3);
  const TensorBatch batch = OneTransition({1, 1}, 0, 1.0f, {0, 1}, false);
  learner.UpdateOn(batch);  // sync, then a step: the online net moves away
  CHECK(!torch::equal(learner.online_values(), learner.target_values()));
  learner.UpdateOn(batch);
  const torch::Tensor online_before_sync = learner.online_values().clone();
  learner.UpdateOn(batch);  // update 2 copies first, then steps
  CHECK(torch::equal(learner.target_values(), online_before_sync));
  CHECK(learner.updates_done() == 3);
}

TEST_CASE("learning starts at warm-up and stops at the budget", "[learner][schedule]") {
  AgentConfig config;
  config.network.hidden = {8};
  config.batch_size = 4;
  config.replay_capacity = 10;
  config.warmup = 6;
  config.updates = 3;
  Learner learner(config, 3, 5, 9);
  const std::vector<float> obs = {0.1f, 0.2f, 0.3f};
  for (int i = 0; i < 5; ++i) {
    learner.Observe({obs.data(), i % 5, 0.5f, obs.data(), false});
    CHECK_FALSE(learner.ReadyToLearn());
  }
  learner.Observe({obs.data(), 0, 0.5f, obs.data(), false});
  CHECK(learner.ReadyToLearn());
  CHECK(learner.env_steps() == 6);
  for (int i = 0; i < 3; ++i) learner.Update();
  CHECK_FALSE(learner.ReadyToLearn());
  CHECK(learner.updates_done() == 3);
}

TEST_CASE("greedy acting takes the argmax of Q; epsilon 1 acts uniformly", "[learner][act]") {
  AgentConfig config;
  config.network.hidden = {16};
  config.epsilon.start = 1.0;
  Learner learner(config, 4, 5, 2);
  std::vector<float> obs = {0.5f, -0.2f, 0.1f, 0.9f};
  const torch::Tensor q = learner.QValues(torch::tensor(obs).view({1, 4})).detach();
  CHECK(learner.Act(obs.data(), /*explore=*/false) == q.argmax(1).item<std::int64_t>());
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 5000; ++i) ++counts[learner.Act(obs.data(), /*explore=*/true)];
  for (const int c : counts) CHECK(std::abs(c - 1000) < 150);
}

TEST_CASE("QValues is differentiable with respect to the observation", "[learner][act]") {
  AgentConfig config;
  config.network.hidden = {16, 16};
  config.network.activation = Activation::kTanh;
  Learner learner(config, 4, 5, 2);
  const torch::Tensor x = torch::tensor({0.3f, -0.1f, 0.2f, 0.4f}).view({1, 4}).requires_grad_();
  const torch::Tensor q = learner.QValues(x);
  const torch::Tensor grad = torch::autograd::grad({q.select(1, 2).sum()}, {x})[0];
  // Central finite difference on the first input.
  torch::NoGradGuard no_grad;
  const float h = 1e-2f;
  torch::Tensor plus = x.detach().clone();
  torch::Tensor minus = x.detach().clone();
  plus[0][0] += h;
  minus[0][0] -= h;
  const double fd =
      (learner.QValues(plus)[0][2].item<double>() - learner.QValues(minus)[0][2].item<double>()) /
      (2.0 * h);
  CHECK(grad[0][0].item<double>() == Approx(fd).epsilon(1e-2));
  CHECK(grad.abs().sum().item<double>() > 0.0);
}

// Trains a small learner on a fixed synthetic stream and returns its flat parameters and actions.
std::pair<torch::Tensor, std::vector<int>> Run(Algorithm algorithm, std::uint64_t seed) {
  AgentConfig config;
  config.algorithm = algorithm;
  config.network.hidden = {32, 32};
  config.network.stream_hidden = {16};
  config.batch_size = 8;
  config.replay_capacity = 64;
  config.warmup = 16;
  config.epsilon.start = 0.3;
  Learner learner(config, 5, 5, seed);
  env::NumpyRng data(99);
  std::vector<float> obs(5), next_obs(5);
  std::vector<int> actions;
  for (int step = 0; step < 80; ++step) {
    for (auto& x : obs) x = static_cast<float>(data.Uniform(-1, 1));
    for (auto& x : next_obs) x = static_cast<float>(data.Uniform(-1, 1));
    const int action = learner.Act(obs.data(), true);
    actions.push_back(action);
    learner.Observe({obs.data(), action, static_cast<float>(data.NextDouble()), next_obs.data(),
                     step % 17 == 0});
    if (learner.ReadyToLearn()) learner.Update();
  }
  return {learner.online_values().clone(), actions};
}

TEST_CASE("same seed: identical weights and actions; other seed: others",
          "[learner][determinism]") {
  for (const Algorithm algorithm :
       {Algorithm::kDqn, Algorithm::kDoubleDqn, Algorithm::kDuelingDqn}) {
    const auto a = Run(algorithm, 5);
    const auto b = Run(algorithm, 5);
    const auto c = Run(algorithm, 6);
    CHECK(torch::equal(a.first, b.first));
    CHECK(a.second == b.second);
    CHECK_FALSE(torch::equal(a.first, c.first));
    CHECK(a.second != c.second);
  }
}

}  // namespace
}  // namespace fullcycle::agents
