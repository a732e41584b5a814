// Q-network modules, their fused kernels (forward and backward against autograd), flat parameter
// views and the seeded initialisation.
#include "agents/q_network.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "agents/flat_parameters.h"
#include "agents/q_kernels.h"
#include "agents/single_thread.h"
#include "env/numpy_rng.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::agents {
namespace {

QNetworkSpec SmallSpec(bool dueling, DuelingLayout layout, Activation activation) {
  QNetworkSpec spec;
  spec.obs_size = 6;
  spec.num_actions = 4;
  spec.dueling = dueling;
  spec.network.hidden = {16, 12};
  spec.network.stream_hidden = {10};
  spec.network.dueling_layout = layout;
  spec.network.activation = activation;
  spec.network.init = InitScheme::kTorchDefault;
  return spec;
}

std::vector<QNetworkSpec> AllLayouts() {
  std::vector<QNetworkSpec> specs;
  for (const Activation activation : {Activation::kRelu, Activation::kTanh}) {
    specs.push_back(SmallSpec(false, DuelingLayout::kSeparateStreams, activation));
    specs.push_back(SmallSpec(true, DuelingLayout::kSeparateStreams, activation));
    specs.push_back(SmallSpec(true, DuelingLayout::kSharedTrunk, activation));
  }
  return specs;
}

std::vector<std::string> Names(const QNetworkImpl& net) {
  std::vector<std::string> names;
  for (const auto& item : net.named_parameters()) names.push_back(item.key());
  return names;
}

TEST_CASE("networks have the documented parameter names and shapes", "[q_network]") {
  UseSingleThread();
  const auto mlp =
      MakeQNetwork(SmallSpec(false, DuelingLayout::kSeparateStreams, Activation::kRelu));
  CHECK(Names(*mlp) == std::vector<std::string>{"q.0.weight", "q.0.bias", "q.1.weight", "q.1.bias",
                                                "q.2.weight", "q.2.bias"});
  CHECK(mlp->forward(torch::zeros({3, 6})).sizes() == torch::IntArrayRef{3, 4});

  const auto separate =
      MakeQNetwork(SmallSpec(true, DuelingLayout::kSeparateStreams, Activation::kRelu));
  CHECK(Names(*separate) == std::vector<std::string>{"value.0.weight", "value.0.bias",
                                                     "value.1.weight", "value.1.bias",
                                                     "advantage.0.weight", "advantage.0.bias",
                                                     "advantage.1.weight", "advantage.1.bias"});
  CHECK(separate->named_parameters()["value.1.weight"].sizes() == torch::IntArrayRef{1, 10});
  CHECK(separate->named_parameters()["advantage.0.weight"].sizes() == torch::IntArrayRef{10, 6});

  const auto shared = MakeQNetwork(SmallSpec(true, DuelingLayout::kSharedTrunk, Activation::kRelu));
  CHECK(Names(*shared).front() == "trunk.0.weight");
  CHECK(shared->named_parameters()["value.0.weight"].sizes() == torch::IntArrayRef{10, 12});
}

TEST_CASE("the dueling output averages to V over the actions", "[q_network]") {
  const auto net =
      MakeQNetwork(SmallSpec(true, DuelingLayout::kSeparateStreams, Activation::kRelu));
  auto* dueling = dynamic_cast<DuelingQNetworkImpl*>(net.get());
  REQUIRE(dueling != nullptr);
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({5, 6});
  const torch::Tensor q = net->forward(x);
  const torch::Tensor v = dueling->streams()[0].ptr()->forward(x);
  CHECK(torch::allclose(q.mean(1, true), v, 1e-5, 1e-6));
}

TEST_CASE("kernels reproduce forward and autograd's gradients", "[q_network][kernels]") {
  UseSingleThread();
  for (const QNetworkSpec& spec : AllLayouts()) {
    CAPTURE(spec.dueling, static_cast<int>(spec.network.dueling_layout),
            static_cast<int>(spec.network.activation));
    const auto net = MakeQNetwork(spec);
    env::NumpyRng rng(5);
    InitializeWeights(*net, spec.network, rng);
    FlatParameters flat(*net);
    torch::Tensor grads = flat.ZerosLike();
    QNetworkKernels kernels(*net, 8, &flat, grads);

    const torch::Tensor x = torch::randn({8, spec.obs_size});
    torch::Tensor q_fast;
    {
      torch::NoGradGuard no_grad;
      q_fast = kernels.Forward(x).clone();
    }
    const torch::Tensor q_ref = net->forward(x);
    CHECK(torch::allclose(q_fast, q_ref.detach(), 1e-5, 1e-6));

    // dLoss/dQ on the first 5 rows only, as in an update over [s; s'].
    const torch::Tensor grad_q = torch::randn({5, spec.num_actions});
    {
      torch::NoGradGuard no_grad;
      kernels.Backward(grad_q);
    }
    net->zero_grad();
    (q_ref.narrow(0, 0, 5) * grad_q).sum().backward();
    for (const auto& param : net->named_parameters()) {
      CAPTURE(param.key());
      CHECK(torch::allclose(flat.ViewOf(grads, param.value()), param.value().grad(), 1e-5, 1e-6));
    }
  }
}

TEST_CASE("parameters are views into the flat buffer", "[q_network]") {
  const auto net =
      MakeQNetwork(SmallSpec(false, DuelingLayout::kSeparateStreams, Activation::kRelu));
  FlatParameters flat(*net);
  std::int64_t total = 0;
  for (const auto& p : net->parameters()) total += p.numel();
  CHECK(flat.numel() == total);
  torch::NoGradGuard no_grad;
  flat.values().fill_(0.0f);
  CHECK(net->forward(torch::ones({1, 6})).abs().sum().item<float>() == 0.0f);
  const torch::Tensor bias = net->named_parameters()["q.2.bias"];
  CHECK(flat.ViewOf(flat.values(), bias).data_ptr<float>() == bias.data_ptr<float>());
}

// FNV-1a over the bytes of every parameter, in parameters() order.
std::uint64_t Hash(const QNetworkImpl& net) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& p : net.parameters()) {
    const auto* bytes = static_cast<const unsigned char*>(p.data_ptr());
    for (std::int64_t i = 0; i < p.numel() * 4; ++i) h = (h ^ bytes[i]) * 1099511628211ULL;
  }
  return h;
}

TEST_CASE("initialisation is a pure function of the seed", "[q_network][determinism]") {
  const QNetworkSpec spec = SmallSpec(false, DuelingLayout::kSeparateStreams, Activation::kRelu);
  auto make = [&](InitScheme init, std::uint64_t seed) {
    QNetworkSpec s = spec;
    s.network.init = init;
    auto net = MakeQNetwork(s);
    env::NumpyRng rng(seed);
    InitializeWeights(*net, s.network, rng);
    return net;
  };
  CHECK(Hash(*make(InitScheme::kNormal, 42)) == Hash(*make(InitScheme::kNormal, 42)));
  CHECK(Hash(*make(InitScheme::kNormal, 42)) != Hash(*make(InitScheme::kNormal, 43)));
  CHECK(Hash(*make(InitScheme::kTorchDefault, 42)) != Hash(*make(InitScheme::kNormal, 42)));

  // Golden values: the same bits on every run and build (NumPy PCG64 draws, glibc log/cos).
  const std::uint64_t normal_hash = Hash(*make(InitScheme::kNormal, 42));
  const std::uint64_t uniform_hash = Hash(*make(InitScheme::kTorchDefault, 42));
  std::printf("init golden hashes: normal %llu, torch_default %llu\n",
              static_cast<unsigned long long>(normal_hash),
              static_cast<unsigned long long>(uniform_hash));
  CHECK(normal_hash == 12632025471089976431ULL);
  CHECK(uniform_hash == 12418004731913487573ULL);
}

TEST_CASE("initial values follow the requested distributions", "[q_network]") {
  QNetworkSpec spec;
  spec.obs_size = 64;
  spec.num_actions = 5;
  spec.network.hidden = {512};
  spec.network.init = InitScheme::kNormal;
  auto net = MakeQNetwork(spec);
  env::NumpyRng rng(1);
  InitializeWeights(*net, spec.network, rng);  // normal(0, 0.1) weights
  const torch::Tensor w = net->named_parameters()["q.0.weight"];
  const torch::Tensor b = net->named_parameters()["q.0.bias"];
  CHECK(w.mean().item<double>() == Approx(0.0).margin(0.002));
  CHECK(w.std().item<double>() == Approx(0.1).epsilon(0.01));
  CHECK(b.abs().max().item<double>() <= 1.0 / 8.0);  // bias: uniform +-1/sqrt(64)

  spec.network.init = InitScheme::kTorchDefault;
  net = MakeQNetwork(spec);
  InitializeWeights(*net, spec.network, rng);
  const torch::Tensor u = net->named_parameters()["q.0.weight"];
  CHECK(u.abs().max().item<double>() <= 1.0 / 8.0);
  CHECK(u.std().item<double>() == Approx(1.0 / 8.0 / std::sqrt(3.0)).epsilon(0.02));
}

}  // namespace
}  // namespace fullcycle::agents
