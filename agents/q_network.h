// Q-networks as torch::nn modules: an MLP and a dueling network Q = V + (A - mean A), both built
// from chains of nn::Linear so that the fused kernels can follow the same plan.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "agents/agent_config.h"
#include "env/numpy_rng.h"

namespace fullcycle::agents {

// Everything that fixes a Q-network's shape.
struct QNetworkSpec {
  std::int64_t obs_size = 25;    // flattened observation length (floats)
  std::int64_t num_actions = 5;  // outputs
  bool dueling = false;          // dueling architecture instead of the plain MLP
  NetworkConfig network;
};

// The spec of the network `config.algorithm` uses.
QNetworkSpec MakeQNetworkSpec(const AgentConfig& config, std::int64_t obs_size,
                              std::int64_t num_actions);

// Linear layers in a chain, named "0", "1", ..., with the activation between them and, when
// activate_last, after the last one too.
class LinearStackImpl : public torch::nn::Module {
 public:
  LinearStackImpl(std::int64_t in_features, const std::vector<std::int64_t>& widths,
                  Activation activation, bool activate_last);

  torch::Tensor forward(torch::Tensor x);

  const std::vector<torch::nn::Linear>& layers() const { return layers_; }
  Activation activation() const { return activation_; }
  bool activate_last() const { return activate_last_; }
  std::int64_t out_features() const;

 private:
  std::vector<torch::nn::Linear> layers_;
  Activation activation_;
  bool activate_last_;
};
TORCH_MODULE(LinearStack);

// A Q-network: an optional trunk followed by one stream (Q) or two (V, A). The plan is explicit
// so that QNetworkKernels can evaluate the very same parameters without autograd.
class QNetworkImpl : public torch::nn::Module {
 public:
  // obs [B, obs_size] -> Q [B, num_actions], with autograd.
  virtual torch::Tensor forward(const torch::Tensor& obs) = 0;

  // The trunk (a null holder when there is none); its output feeds every stream.
  const LinearStack& trunk() const { return trunk_; }
  // {q} for the MLP, {value, advantage} for the dueling network.
  const std::vector<LinearStack>& streams() const { return streams_; }
  bool dueling() const { return streams_.size() == 2; }
  std::int64_t obs_size() const { return obs_size_; }
  std::int64_t num_actions() const { return num_actions_; }

  // Every Linear in plan order: trunk, then the streams in order.
  std::vector<torch::nn::Linear> LinearLayers() const;

 protected:
  QNetworkImpl(std::int64_t obs_size, std::int64_t num_actions)
      : obs_size_(obs_size), num_actions_(num_actions) {}

  LinearStack trunk_{nullptr};
  std::vector<LinearStack> streams_;

 private:
  std::int64_t obs_size_;
  std::int64_t num_actions_;
};

// obs -> hidden... -> num_actions; parameters "q.<i>.weight|bias".
class MlpQNetworkImpl : public QNetworkImpl {
 public:
  explicit MlpQNetworkImpl(const QNetworkSpec& spec);
  torch::Tensor forward(const torch::Tensor& obs) override;
};
TORCH_MODULE(MlpQNetwork);

// Q = V + (A - mean_a A). separate_streams: V and A each obs -> stream_hidden... -> out (the
// authors' DuDQN). shared_trunk: obs -> hidden... ("trunk"), then the two streams.
// Parameters "trunk.<i>.*", "value.<i>.*", "advantage.<i>.*".
class DuelingQNetworkImpl : public QNetworkImpl {
 public:
  explicit DuelingQNetworkImpl(const QNetworkSpec& spec);
  torch::Tensor forward(const torch::Tensor& obs) override;
};
TORCH_MODULE(DuelingQNetwork);

// The MLP or dueling module the spec asks for, with torch's own (unseeded) initial values.
std::shared_ptr<QNetworkImpl> MakeQNetwork(const QNetworkSpec& spec);

// Overwrites every Linear's weight then bias, layer by layer in plan order, with draws from
// `rng` (weights row-major [out, in]): torch_default or normal(0, sigma) weights, biases
// uniform +-1/sqrt(fan_in). Same rng state -> identical values on every run and build.
void InitializeWeights(QNetworkImpl& net, const NetworkConfig& config, env::NumpyRng& rng);

// Copies every parameter value of `from` into `to` (same spec).
void CopyParameters(const QNetworkImpl& from, QNetworkImpl& to);

}  // namespace fullcycle::agents
