// Observation attacks: FGSM against closed-form gradients of a linear Q, its effect on a deeper
// network, PGD's eps ball, masks, clipping, probability and the uniform baseline.
#include "attacks/observation_attack.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "agents/learner.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::attacks {
namespace {

constexpr int kRows = 2;
constexpr int kFeatures = 3;
constexpr int kObs = kRows * kFeatures;
constexpr int kActions = 3;

env::EnvSpec Spec() {
  env::EnvSpec spec;
  spec.obs_rows = kRows;
  spec.obs_features = kFeatures;
  spec.num_actions = kActions;
  return spec;
}

std::unique_ptr<agents::Learner> MakeLearner(std::vector<std::int64_t> hidden) {
  agents::AgentConfig config;
  config.algorithm = agents::Algorithm::kDqn;
  config.network.hidden = std::move(hidden);
  return std::make_unique<agents::Learner>(config, kObs, kActions, 7);
}

// Q(x) = W x + b with W[a][i] = kW[a][i].
constexpr float kW[kActions][kObs] = {{0.5f, -1.0f, 0.2f, 0.0f, 0.3f, -0.7f},
                                      {-0.4f, 0.6f, 0.1f, -0.9f, 0.8f, 0.25f},
                                      {0.3f, 0.2f, -0.5f, 0.7f, -0.1f, 0.4f}};
constexpr float kB[kActions] = {0.1f, 0.0f, -0.2f};

std::unique_ptr<agents::Learner> LinearLearner() {
  auto learner = MakeLearner({});
  torch::NoGradGuard no_grad;
  auto params = learner->online().parameters();
  REQUIRE(params.size() == 2);
  params[0].copy_(torch::from_blob(const_cast<float*>(&kW[0][0]), {kActions, kObs}).clone());
  params[1].copy_(torch::from_blob(const_cast<float*>(kB), {kActions}).clone());
  return learner;
}

std::vector<double> LinearQ(const std::vector<float>& x) {
  std::vector<double> q(kActions);
  for (int a = 0; a < kActions; ++a) {
    q[a] = kB[a];
    for (int i = 0; i < kObs; ++i) q[a] += kW[a][i] * x[static_cast<std::size_t>(i)];
  }
  return q;
}

int Argmax(const std::vector<double>& q) {
  return static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
}

double Sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

const std::vector<float> kX = {0.1f, -0.2f, 0.3f, 0.05f, -0.4f, 0.2f};

TEST_CASE("FGSM moves every entry by exactly eps along the sign of the closed-form gradient",
          "[attacks][fgsm]") {
  auto learner = LinearLearner();
  const std::vector<double> q = LinearQ(kX);
  const int greedy = Argmax(q);
  REQUIRE(learner->GreedyAction(kX.data()) == greedy);
  ObservationAttackConfig config;
  config.clip = false;
  config.eps = 0.05;

  SECTION("neg_max_q: grad = -W[greedy]") {
    config.loss = ObservationLoss::kNegMaxQ;
    ObservationAttack attack(config, Spec(), 1);
    std::vector<float> x = kX;
    attack.Perturb(*learner, x);
    double linf = 0.0;
    for (int i = 0; i < kObs; ++i) {
      const double delta = x[static_cast<std::size_t>(i)] - kX[static_cast<std::size_t>(i)];
      linf = std::max(linf, std::abs(delta));
      CHECK(delta == Approx(-config.eps * Sign(kW[greedy][i])).margin(1e-7));
    }
    CHECK(linf == Approx(config.eps).margin(1e-7));
    CHECK(LinearQ(x)[static_cast<std::size_t>(greedy)] < q[static_cast<std::size_t>(greedy)]);
  }

  SECTION("cross_entropy: grad = sum_a (softmax_a - [a = greedy]) W[a]") {
    ObservationAttack attack(config, Spec(), 1);
    std::vector<float> x = kX;
    attack.Perturb(*learner, x);
    double z = 0.0;
    for (double v : q) z += std::exp(v);
    auto cross_entropy = [&](const std::vector<float>& input) {
      const std::vector<double> qi = LinearQ(input);
      double zi = 0.0;
      for (double v : qi) zi += std::exp(v);
      return std::log(zi) - qi[static_cast<std::size_t>(greedy)];
    };
    for (int i = 0; i < kObs; ++i) {
      double grad = 0.0;
      for (int a = 0; a < kActions; ++a) {
        grad +=
            (std::exp(q[static_cast<std::size_t>(a)]) / z - (a == greedy ? 1.0 : 0.0)) * kW[a][i];
      }
      const double delta = x[static_cast<std::size_t>(i)] - kX[static_cast<std::size_t>(i)];
      CHECK(delta == Approx(config.eps * Sign(grad)).margin(1e-7));
    }
    CHECK(cross_entropy(x) > cross_entropy(kX));
  }

  SECTION("parameter gradients are left untouched") {
    ObservationAttack attack(config, Spec(), 1);
    std::vector<float> x = kX;
    attack.Perturb(*learner, x);
    for (const auto& p : learner->online().parameters()) {
      CHECK((!p.grad().defined() || p.grad().abs().sum().item<float>() == 0.0f));
    }
  }
}

TEST_CASE("FGSM lowers the greedy action's Q on a nonlinear network", "[attacks][fgsm]") {
  auto learner = MakeLearner({32, 32});
  ObservationAttackConfig config;
  config.loss = ObservationLoss::kNegMaxQ;
  config.eps = 0.01;
  config.clip = false;
  ObservationAttack attack(config, Spec(), 1);
  env::NumpyRng rng(3);
  int lowered = 0;
  constexpr int kTrials = 50;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<float> x(kObs);
    for (float& v : x) v = static_cast<float>(rng.Uniform(-0.8, 0.8));
    auto q_of = [&](const std::vector<float>& in) {
      torch::NoGradGuard no_grad;
      return learner->QValues(torch::from_blob(const_cast<float*>(in.data()), {1, kObs}).clone());
    };
    const torch::Tensor q = q_of(x);
    const auto greedy = q.argmax(1).item<std::int64_t>();
    std::vector<float> adv = x;
    attack.Perturb(*learner, adv);
    if (q_of(adv)[0][greedy].item<float>() < q[0][greedy].item<float>()) ++lowered;
  }
  CHECK(lowered >= kTrials * 9 / 10);
}

TEST_CASE("PGD stays in the eps ball and the bounds", "[attacks][pgd]") {
  auto learner = MakeLearner({32, 32});
  ObservationAttackConfig config;
  config.method = ObservationMethod::kPgd;
  config.eps = 0.05;
  config.pgd_steps = 10;
  config.pgd_step_size = 0.02;
  ObservationAttack attack(config, Spec(), 1);
  std::vector<float> x = {0.99f, -0.99f, 0.0f, 0.5f, -0.3f, 1.0f};
  std::vector<float> adv = x;
  attack.Perturb(*learner, adv);
  bool moved = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK(std::abs(adv[i] - x[i]) <= config.eps + 1e-6);
    CHECK(adv[i] >= -1.0f);
    CHECK(adv[i] <= 1.0f);
    moved = moved || adv[i] != x[i];
  }
  CHECK(moved);
}

TEST_CASE("masks, clipping, probability and the uniform baseline", "[attacks][observation]") {
  auto learner = LinearLearner();
  ObservationAttackConfig config;
  SECTION("only the selected rows and features change") {
    config.rows = {1};
    config.features = {0, 2};
    config.clip = false;
    ObservationAttack attack(config, Spec(), 1);
    std::vector<float> x = kX;
    attack.Perturb(*learner, x);
    for (int i = 0; i < kObs; ++i) {
      const bool allowed = i / kFeatures == 1 && (i % kFeatures == 0 || i % kFeatures == 2);
      INFO(i);
      CHECK((x[static_cast<std::size_t>(i)] != kX[static_cast<std::size_t>(i)]) == allowed);
    }
  }
  SECTION("clipping to the Spec() bounds") {
    config.method = ObservationMethod::kUniform;
    config.eps = 0.5;
    ObservationAttack attack(config, Spec(), 1);
    std::vector<float> x(kObs, 0.9f);
    attack.Perturb(*learner, x);
    for (float v : x) CHECK((v == 1.0f || v == Approx(0.4f)));
  }
  SECTION("probability 0 never attacks") {
    config.probability = 0.0;
    ObservationAttack attack(config, Spec(), 1);
    std::vector<float> x = kX;
    attack.Perturb(*learner, x);
    CHECK(x == kX);
  }
  SECTION("uniform: +-eps per entry from its own seeded stream") {
    config.method = ObservationMethod::kUniform;
    ObservationAttack a(config, Spec(), 9);
    ObservationAttack b(config, Spec(), 9);
    std::vector<float> x = kX;
    std::vector<float> y = kX;
    a.Perturb(*learner, x);
    b.Perturb(*learner, y);
    CHECK(x == y);
    for (std::size_t i = 0; i < x.size(); ++i)
      CHECK(std::abs(x[i] - kX[i]) == Approx(0.05).margin(1e-7));
  }
  ObservationAttackConfig bad_rows;
  bad_rows.rows = {2};
  CHECK_THROWS_AS(ObservationAttack(bad_rows, Spec(), 1), std::invalid_argument);
}

}  // namespace
}  // namespace fullcycle::attacks
