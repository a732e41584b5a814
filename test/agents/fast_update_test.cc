// The fused update is the textbook LibTorch update's math: from identical weights and batches,
// losses and metrics agree to 1e-4 relative, parameters to a small share of one Adam step.
#include <string>
#include <vector>

#include "agents/learner.h"
#include "agents/single_thread.h"
#include "agents/textbook_update.h"
#include "env/numpy_rng.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::agents {
namespace {

constexpr std::int64_t kObs = 20;
constexpr std::int64_t kActions = 5;

void FillReplay(Learner& learner, std::uint64_t seed) {
  env::NumpyRng rng(seed);
  std::vector<float> obs(kObs), next_obs(kObs);
  for (std::int64_t i = 0; i < learner.config().replay_capacity; ++i) {
    for (auto& x : obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    for (auto& x : next_obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    learner.Observe({obs.data(), rng.Integers(kActions), static_cast<float>(rng.NextDouble()),
                     next_obs.data(), rng.NextDouble() < 0.2});
  }
}

struct ParamDiff {
  double max = 0.0;          // largest |a - b|
  double share_above = 0.0;  // share of the parameters with |a - b| > 1e-6
};

// Adam divides each step by the gradient's own running size, so an element whose gradient is
// near zero amplifies a rounding difference: a few parameters differ more than the rest.
ParamDiff Compare(const QNetworkImpl& a, const QNetworkImpl& b) {
  ParamDiff diff;
  double above = 0.0;
  double count = 0.0;
  const auto pa = a.parameters();
  const auto pb = b.parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const torch::Tensor d = (pa[i] - pb[i]).abs();
    diff.max = std::max(diff.max, d.max().item<double>());
    above += (d > 1e-6).sum().item<double>();
    count += static_cast<double>(d.numel());
  }
  diff.share_above = above / count;
  return diff;
}

// Runs `updates` updates of both implementations on the same batches and compares.
void CheckSameMath(const AgentConfig& config, int updates, double param_tolerance) {
  Learner fast(config, kObs, kActions, 17);
  FillReplay(fast, 23);
  TextbookLearner textbook(config, fast.online(), fast.target());
  TensorBatch batch = TensorBatch::Allocate(config.batch_size, kObs);
  for (int i = 0; i < updates; ++i) {
    CAPTURE(i);
    fast.replay().Sample(config.batch_size, batch.Out());
    const UpdateMetrics ours = textbook.UpdateOn(batch);
    const UpdateMetrics reference = fast.UpdateOn(batch);
    REQUIRE(ours.loss == Approx(reference.loss).epsilon(1e-4).margin(1e-9));
    CHECK(ours.q_mean == Approx(reference.q_mean).epsilon(1e-4).margin(1e-6));
    CHECK(ours.target_mean == Approx(reference.target_mean).epsilon(1e-4).margin(1e-6));
    CHECK(ours.td_abs_mean == Approx(reference.td_abs_mean).epsilon(1e-4).margin(1e-6));
    CHECK(ours.grad_norm == Approx(reference.grad_norm).epsilon(1e-4));
    CHECK(ours.target_updated == reference.target_updated);
  }
  for (const ParamDiff& diff :
       {Compare(fast.online(), textbook.online()), Compare(fast.target(), textbook.target())}) {
    CHECK(diff.max < param_tolerance);
    CHECK(diff.share_above < 1e-3);
  }
}

AgentConfig Small(Algorithm algorithm) {
  AgentConfig config;
  config.algorithm = algorithm;
  config.network.hidden = {64, 48};
  config.network.stream_hidden = {32};
  config.batch_size = 16;
  config.replay_capacity = 200;
  config.warmup = 200;
  config.target_update_every = 3;
  return config;
}

TEST_CASE("fused == textbook on the authors' settings, small networks", "[fast_update]") {
  UseSingleThread();
  for (const Algorithm algorithm :
       {Algorithm::kDqn, Algorithm::kDoubleDqn, Algorithm::kDuelingDqn}) {
    CAPTURE(std::string(EnumToName(kAlgorithmNames, algorithm)));
    CheckSameMath(Small(algorithm), 40, 1e-5);
  }
}

TEST_CASE("fused == textbook across the options", "[fast_update]") {
  UseSingleThread();
  AgentConfig config = Small(Algorithm::kDoubleDqn);
  SECTION("huber, clipping, hard target, done mask, tanh, torch init") {
    config.loss = LossKind::kHuber;
    config.huber_delta = 0.5;
    config.max_grad_norm = 0.5;
    config.target_update = TargetUpdateKind::kHard;
    config.bootstrap_terminals = false;
    config.network.activation = Activation::kTanh;
    config.network.init = InitScheme::kTorchDefault;
    CheckSameMath(config, 12, 1e-5);
  }
  SECTION("dueling with a shared trunk, clipping, dqn-style soft target") {
    config.algorithm = Algorithm::kDuelingDqn;
    config.network.dueling_layout = DuelingLayout::kSharedTrunk;
    config.max_grad_norm = 1.0;
    config.tau = 0.3;
    CheckSameMath(config, 12, 1e-5);
  }
}

TEST_CASE("fused == textbook on the authors' full-size networks", "[fast_update]") {
  UseSingleThread();
  AgentConfig dqn;  // Linear(20, 1024) - Linear(1024, 1024) - Linear(1024, 5), batch 20
  dqn.replay_capacity = 200;
  dqn.warmup = 200;
  // 3% of one Adam step (lr 1e-3) at most, on the few elements whose gradient is near zero.
  CheckSameMath(dqn, 4, 3e-5);
  AgentConfig ddqn = dqn;
  ddqn.algorithm = Algorithm::kDoubleDqn;
  CheckSameMath(ddqn, 4, 3e-5);
  AgentConfig dueling = dqn;
  dueling.algorithm = Algorithm::kDuelingDqn;
  CheckSameMath(dueling, 4, 3e-5);
}

}  // namespace
}  // namespace fullcycle::agents
