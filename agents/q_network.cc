// Q-networks as torch::nn modules: the MLP and the dueling network.
#include "agents/q_network.h"

#include <torch/nn/functional/activation.h>

#include <stdexcept>
#include <string>

#include "agents/weight_init.h"

namespace fullcycle::agents {
namespace {

torch::Tensor Activate(const torch::Tensor& x, Activation activation) {
  return activation == Activation::kTanh ? torch::tanh(x) : torch::relu(x);
}

}  // namespace

QNetworkSpec MakeQNetworkSpec(const AgentConfig& config, std::int64_t obs_size,
                              std::int64_t num_actions) {
  QNetworkSpec spec;
  spec.obs_size = obs_size;
  spec.num_actions = num_actions;
  spec.dueling = UsesDuelingNetwork(config.algorithm);
  spec.network = config.network;
  return spec;
}

LinearStackImpl::LinearStackImpl(std::int64_t in_features, const std::vector<std::int64_t>& widths,
                                 Activation activation, bool activate_last)
    : activation_(activation), activate_last_(activate_last) {
  std::int64_t fan_in = in_features;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    layers_.push_back(register_module(std::to_string(i), torch::nn::Linear(fan_in, widths[i])));
    fan_in = widths[i];
  }
}

torch::Tensor LinearStackImpl::forward(torch::Tensor x) {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    x = layers_[i]->forward(x);
    if (activate_last_ || i + 1 < layers_.size()) x = Activate(x, activation_);
  }
  return x;
}

std::int64_t LinearStackImpl::out_features() const {
  return layers_.back()->options.out_features();
}

std::vector<torch::nn::Linear> QNetworkImpl::LinearLayers() const {
  std::vector<torch::nn::Linear> out;
  if (!trunk_.is_empty()) out = trunk_->layers();
  for (const auto& stream : streams_) {
    out.insert(out.end(), stream->layers().begin(), stream->layers().end());
  }
  return out;
}

MlpQNetworkImpl::MlpQNetworkImpl(const QNetworkSpec& spec)
    : QNetworkImpl(spec.obs_size, spec.num_actions) {
  std::vector<std::int64_t> widths = spec.network.hidden;
  widths.push_back(spec.num_actions);
  streams_.push_back(register_module(
      "q", LinearStack(spec.obs_size, widths, spec.network.activation, /*activate_last=*/false)));
}

torch::Tensor MlpQNetworkImpl::forward(const torch::Tensor& obs) {
  return streams_[0]->forward(obs);
}

DuelingQNetworkImpl::DuelingQNetworkImpl(const QNetworkSpec& spec)
    : QNetworkImpl(spec.obs_size, spec.num_actions) {
  const Activation activation = spec.network.activation;
  std::int64_t stream_in = spec.obs_size;
  if (spec.network.dueling_layout == DuelingLayout::kSharedTrunk) {
    if (spec.network.hidden.empty()) {
      throw std::invalid_argument("DuelingQNetwork: shared_trunk needs at least one trunk layer");
    }
    trunk_ = register_module("trunk", LinearStack(spec.obs_size, spec.network.hidden, activation,
                                                  /*activate_last=*/true));
    stream_in = trunk_->out_features();
  }
  std::vector<std::int64_t> value_widths = spec.network.stream_hidden;
  value_widths.push_back(1);
  std::vector<std::int64_t> advantage_widths = spec.network.stream_hidden;
  advantage_widths.push_back(spec.num_actions);
  streams_.push_back(register_module("value", LinearStack(stream_in, value_widths, activation,
                                                          /*activate_last=*/false)));
  streams_.push_back(register_module(
      "advantage", LinearStack(stream_in, advantage_widths, activation, /*activate_last=*/false)));
}

torch::Tensor DuelingQNetworkImpl::forward(const torch::Tensor& obs) {
  const torch::Tensor features = trunk_.is_empty() ? obs : trunk_->forward(obs);
  const torch::Tensor value = streams_[0]->forward(features);
  const torch::Tensor advantage = streams_[1]->forward(features);
  return value + (advantage - advantage.mean(/*dim=*/1, /*keepdim=*/true));
}

std::shared_ptr<QNetworkImpl> MakeQNetwork(const QNetworkSpec& spec) {
  if (spec.dueling) return std::make_shared<DuelingQNetworkImpl>(spec);
  return std::make_shared<MlpQNetworkImpl>(spec);
}

void InitializeWeights(QNetworkImpl& net, const NetworkConfig& config, env::NumpyRng& rng) {
  torch::NoGradGuard no_grad;
  for (const auto& layer : net.LinearLayers()) {
    const std::int64_t fan_in = layer->options.in_features();
    const double bound = TorchDefaultLinearBound(fan_in);
    torch::Tensor weight = layer->weight;
    torch::Tensor bias = layer->bias;
    if (!weight.is_contiguous() || !bias.is_contiguous()) {
      throw std::logic_error("InitializeWeights: parameters must be contiguous");
    }
    if (config.init == InitScheme::kNormal) {
      FillNormal(rng, config.init_sigma, weight.numel(), weight.data_ptr<float>());
    } else {
      FillUniform(rng, bound, weight.numel(), weight.data_ptr<float>());
    }
    FillUniform(rng, bound, bias.numel(), bias.data_ptr<float>());
  }
}

void CopyParameters(const QNetworkImpl& from, QNetworkImpl& to) {
  torch::NoGradGuard no_grad;
  const auto source = from.parameters();
  auto destination = to.parameters();
  if (source.size() != destination.size()) {
    throw std::invalid_argument("CopyParameters: the networks differ in shape");
  }
  for (std::size_t i = 0; i < source.size(); ++i) destination[i].copy_(source[i]);
}

}  // namespace fullcycle::agents
