// The learner's fused Q-values and input gradient of one observation (what the FGSM attack uses)
// against LibTorch autograd through the module, on every network shape, and without side effects
// on the parameters.
#include <algorithm>
#include <string>
#include <vector>

#include "agents/learner.h"
#include "env/numpy_rng.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::agents {
namespace {

constexpr std::int64_t kObs = 20;
constexpr std::int64_t kActions = 5;

std::vector<float> Random(std::int64_t n, env::NumpyRng& rng) {
  std::vector<float> out(static_cast<std::size_t>(n));
  for (float& x : out) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  return out;
}

// Checks QValuesOf and ObservationGradient against autograd for random observations and dL/dQ.
void CheckAgainstAutograd(const AgentConfig& config) {
  Learner learner(config, kObs, kActions, 11);
  const torch::Tensor before = learner.online_values().clone();
  env::NumpyRng rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    CAPTURE(trial);
    std::vector<float> obs = Random(kObs, rng);
    const std::vector<float> grad_q = Random(kActions, rng);
    std::vector<float> fused(kObs);
    const float* q = learner.QValuesOf(obs.data());
    const std::vector<float> q_fused(q, q + kActions);
    learner.ObservationGradient(grad_q.data(), fused.data());

    const torch::Tensor x =
        torch::from_blob(obs.data(), {1, kObs}, torch::kFloat).clone().requires_grad_(true);
    const torch::Tensor q_ref = learner.QValues(x);
    const torch::Tensor dq =
        torch::from_blob(const_cast<float*>(grad_q.data()), {1, kActions}, torch::kFloat).clone();
    const torch::Tensor grad = torch::autograd::grad({(q_ref * dq).sum()}, {x})[0];
    for (std::int64_t a = 0; a < kActions; ++a) {
      REQUIRE(q_fused[a] == Approx(q_ref[0][a].item<float>()).epsilon(1e-5).margin(1e-6));
    }
    const double scale = grad.abs().max().item<double>();
    for (std::int64_t i = 0; i < kObs; ++i) {
      const double reference = grad[0][i].item<double>();
      REQUIRE(fused[i] == Approx(reference).margin(1e-5 * scale));
      // FGSM uses the sign: it agrees wherever the gradient is not at rounding level.
      if (std::abs(reference) > 1e-4 * scale) REQUIRE((fused[i] > 0) == (reference > 0));
    }
  }
  REQUIRE(torch::equal(before, learner.online_values()));
}

TEST_CASE("the fused input gradient is autograd's on every network shape", "[input_gradient]") {
  AgentConfig dqn;  // the authors' 20-1024-1024-5
  SECTION("MLP, ReLU, full size") { CheckAgainstAutograd(dqn); }
  SECTION("MLP, tanh") {
    dqn.network.hidden = {64, 32};
    dqn.network.activation = Activation::kTanh;
    CheckAgainstAutograd(dqn);
  }
  SECTION("dueling, separate streams") {
    dqn.algorithm = Algorithm::kDuelingDqn;
    CheckAgainstAutograd(dqn);
  }
  SECTION("dueling, shared trunk") {
    dqn.algorithm = Algorithm::kDuelingDqn;
    dqn.network.dueling_layout = DuelingLayout::kSharedTrunk;
    dqn.network.hidden = {48};
    dqn.network.stream_hidden = {24};
    CheckAgainstAutograd(dqn);
  }
}

}  // namespace
}  // namespace fullcycle::agents
