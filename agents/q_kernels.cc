// The fused evaluation of a QNetwork: forward and hand-written backward with the small-batch
// products of small_gemm.h.
#include "agents/q_kernels.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agents/flat_parameters.h"
#include "agents/q_network.h"
#include "agents/small_gemm.h"

namespace fullcycle::agents {
namespace {

// Floats per gradient block under Adam (32 KiB): the optimiser reads it from L1.
constexpr std::int64_t kBlockFloats = 8 * 1024;

const float* Data(const at::Tensor& t) { return t.data_ptr<float>(); }
float* MutableData(const at::Tensor& t) { return t.data_ptr<float>(); }

}  // namespace

QNetworkKernels::QNetworkKernels(const QNetworkImpl& net, std::int64_t max_rows,
                                 const FlatParameters* flat, const at::Tensor& flat_grads)
    : activation_(net.streams().front()->activation()),
      num_actions_(net.num_actions()),
      max_rows_(max_rows),
      has_grads_(flat != nullptr && flat_grads.defined()) {
  if (max_rows < 1) throw std::invalid_argument("QNetworkKernels: max_rows must be >= 1");
  if (!net.trunk().is_empty()) trunk_ = PlanStack(*net.trunk(), max_rows, flat, flat_grads);
  for (const auto& stream : net.streams()) {
    streams_.push_back(PlanStack(*stream, max_rows, flat, flat_grads));
  }
  q_ = at::zeros({max_rows, num_actions_}, at::kFloat);
  // A block holds at least one weight row and a whole bias.
  std::int64_t block_floats = kBlockFloats;
  for (const auto& linear : net.LinearLayers()) {
    block_floats = std::max({block_floats, linear->weight.size(0), linear->weight.size(1)});
  }
  block_ = at::zeros({block_floats}, at::kFloat);
}

QNetworkKernels::Stack QNetworkKernels::PlanStack(const LinearStackImpl& stack_module,
                                                  std::int64_t max_rows, const FlatParameters* flat,
                                                  const at::Tensor& flat_grads) const {
  Stack stack;
  const auto& layers = stack_module.layers();
  for (std::size_t i = 0; i < layers.size(); ++i) {
    Layer layer;
    layer.weight = layers[i]->weight;
    layer.bias = layers[i]->bias;
    if (!layer.weight.is_contiguous() || !layer.bias.is_contiguous()) {
      throw std::logic_error("QNetworkKernels: parameters must be contiguous");
    }
    if (has_grads_) {
      layer.grad_weight = flat->ViewOf(flat_grads, layer.weight);
      layer.grad_bias = flat->ViewOf(flat_grads, layer.bias);
      layer.weight_offset = flat->OffsetOf(layer.weight);
      layer.bias_offset = flat->OffsetOf(layer.bias);
    }
    const std::int64_t out_features = layer.weight.size(0);
    layer.out = at::zeros({max_rows, out_features}, at::kFloat);
    layer.grad = at::zeros({max_rows, out_features}, at::kFloat);
    layer.activate = stack_module.activate_last() || i + 1 < layers.size();
    stack.push_back(std::move(layer));
  }
  return stack;
}

at::Tensor QNetworkKernels::ForwardStack(Stack& stack, const at::Tensor& input, std::int64_t rows) {
  at::Tensor h = input;
  for (auto& layer : stack) {
    at::Tensor out = layer.out.narrow(0, 0, rows);
    const std::int64_t out_features = layer.weight.size(0);
    GemmForward(Data(h), rows, layer.weight.size(1), Data(layer.weight), Data(layer.bias),
                out_features, MutableData(out));
    if (layer.activate) Activate(MutableData(out), rows * out_features);
    h = out;
  }
  return h;
}

void QNetworkKernels::Activate(float* y, std::int64_t n) const {
  if (activation_ == Activation::kTanh) {
    for (std::int64_t i = 0; i < n; ++i) y[i] = std::tanh(y[i]);
  } else {
    for (std::int64_t i = 0; i < n; ++i) y[i] = y[i] > 0.0f ? y[i] : 0.0f;
  }
}

at::Tensor QNetworkKernels::Forward(const at::Tensor& x) {
  const std::int64_t rows = x.size(0);
  if (rows < 1 || rows > max_rows_ || !x.is_contiguous()) {
    throw std::invalid_argument("QNetworkKernels::Forward: need 1..max_rows contiguous rows");
  }
  input_ = x;
  rows_ = rows;
  const at::Tensor features = trunk_.empty() ? x : ForwardStack(trunk_, x, rows);
  if (streams_.size() == 1) return ForwardStack(streams_[0], features, rows);

  // Dueling: Q = V + (A - mean_a A), row by row.
  const float* value = ForwardStack(streams_[0], features, rows).data_ptr<float>();
  const float* advantage = ForwardStack(streams_[1], features, rows).data_ptr<float>();
  float* q = q_.data_ptr<float>();
  const auto actions_f = static_cast<float>(num_actions_);
  for (std::int64_t i = 0; i < rows; ++i) {
    const float* a = advantage + i * num_actions_;
    float sum = 0.0f;
    for (std::int64_t k = 0; k < num_actions_; ++k) sum += a[k];
    const float mean = sum / actions_f;
    for (std::int64_t k = 0; k < num_actions_; ++k)
      q[i * num_actions_ + k] = value[i] + (a[k] - mean);
  }
  return q_.narrow(0, 0, rows);
}

void QNetworkKernels::ActivationBackward(const at::Tensor& grad, const at::Tensor& out,
                                         std::int64_t rows) const {
  float* g = grad.data_ptr<float>();
  const float* y = out.data_ptr<float>();
  const std::int64_t n = rows * grad.size(1);
  if (activation_ == Activation::kTanh) {
    for (std::int64_t i = 0; i < n; ++i) g[i] = g[i] * (1.0f - y[i] * y[i]);
  } else {
    for (std::int64_t i = 0; i < n; ++i) g[i] = y[i] > 0.0f ? g[i] : 0.0f;
  }
}

void QNetworkKernels::ParameterGradients(Layer& layer, const at::Tensor& grad_out,
                                         const at::Tensor& input, std::int64_t rows) {
  const std::int64_t out_features = layer.weight.size(0);
  const std::int64_t in_features = layer.weight.size(1);
  const float* dy = Data(grad_out);
  if (adam_ == nullptr) {
    GemmWeightGrad(dy, rows, out_features, 0, out_features, Data(input), in_features,
                   MutableData(layer.grad_weight));
    BiasGrad(dy, rows, out_features, MutableData(layer.grad_bias));
    return;
  }
  // Blocks of whole weight rows, Adam on each while it is in L1.
  const FusedAdam& a = *adam_;
  float* block = MutableData(block_);
  const std::int64_t block_rows = std::max<std::int64_t>(1, kBlockFloats / in_features);
  for (std::int64_t o0 = 0; o0 < out_features; o0 += block_rows) {
    const std::int64_t n = std::min(block_rows, out_features - o0);
    GemmWeightGrad(dy, rows, out_features, o0, n, Data(input), in_features, block);
    const std::int64_t at = layer.weight_offset + o0 * in_features;
    squares_ += FusedAdamStep(a.scalars, n * in_features, a.params + at, block, a.exp_avg + at,
                              a.exp_avg_sq + at);
  }
  BiasGrad(dy, rows, out_features, block);
  const std::int64_t b = layer.bias_offset;
  squares_ +=
      FusedAdamStep(a.scalars, out_features, a.params + b, block, a.exp_avg + b, a.exp_avg_sq + b);
}

// Each layer's input gradient is taken before its parameter gradients, so that Adam may update
// the layer's parameters in the same pass.
void QNetworkKernels::BackwardStack(Stack& stack, at::Tensor grad_out, const at::Tensor& input,
                                    const at::Tensor& input_grad, bool accumulate,
                                    std::int64_t rows) {
  for (std::size_t l = stack.size(); l-- > 0;) {
    Layer& layer = stack[l];
    const at::Tensor layer_input =
        l > 0 ? stack[l - 1].out.narrow(0, 0, rows) : input.narrow(0, 0, rows);
    const std::int64_t out_features = layer.weight.size(0);
    const std::int64_t in_features = layer.weight.size(1);
    at::Tensor grad_in;
    if (l > 0) {
      grad_in = stack[l - 1].grad.narrow(0, 0, rows);
      GemmInputGrad(Data(grad_out), rows, out_features, Data(layer.weight), in_features,
                    MutableData(grad_in), /*accumulate=*/false);
      ActivationBackward(grad_in, stack[l - 1].out, rows);
    } else if (input_grad.defined()) {
      GemmInputGrad(Data(grad_out), rows, out_features, Data(layer.weight), in_features,
                    MutableData(input_grad), accumulate);
    }
    if (parameters_) ParameterGradients(layer, grad_out, layer_input, rows);
    if (l > 0) grad_out = grad_in;
  }
}

void QNetworkKernels::Backward(const at::Tensor& grad_q) {
  if (!has_grads_) throw std::logic_error("QNetworkKernels::Backward: built without gradients");
  adam_ = nullptr;
  parameters_ = true;
  BackwardAll(grad_q, at::Tensor());
}

double QNetworkKernels::Backward(const at::Tensor& grad_q, const FusedAdam& adam) {
  if (!has_grads_) throw std::logic_error("QNetworkKernels::Backward: built without gradients");
  adam_ = &adam;
  squares_ = 0.0;
  parameters_ = true;
  BackwardAll(grad_q, at::Tensor());
  adam_ = nullptr;
  return squares_;
}

void QNetworkKernels::InputGradient(const at::Tensor& grad_q, const at::Tensor& grad_x) {
  if (grad_x.dim() != 2 || grad_x.size(0) != grad_q.size(0) || grad_x.size(1) != input_.size(1) ||
      !grad_x.is_contiguous()) {
    throw std::invalid_argument("QNetworkKernels::InputGradient: grad_x must be [rows, obs]");
  }
  adam_ = nullptr;
  parameters_ = false;
  BackwardAll(grad_q, grad_x);
}

void QNetworkKernels::BackwardAll(const at::Tensor& grad_q, const at::Tensor& grad_x) {
  const std::int64_t rows = grad_q.size(0);
  if (rows < 1 || rows > rows_ || grad_q.size(1) != num_actions_ || !grad_q.is_contiguous()) {
    throw std::invalid_argument("QNetworkKernels::Backward: grad_q must be [rows <= batch, A]");
  }
  const at::Tensor features = trunk_.empty() ? input_ : trunk_.back().out;
  const at::Tensor features_grad = trunk_.empty() ? grad_x : trunk_.back().grad.narrow(0, 0, rows);

  if (streams_.size() == 1) {
    BackwardStack(streams_[0], grad_q, features, features_grad, /*accumulate=*/false, rows);
  } else {
    // Dueling: dV = sum_a dQ; dA = dQ - (sum_a dQ) / A.
    at::Tensor grad_value = streams_[0].back().grad.narrow(0, 0, rows);
    at::Tensor grad_advantage = streams_[1].back().grad.narrow(0, 0, rows);
    const float* dq = grad_q.data_ptr<float>();
    float* dv = grad_value.data_ptr<float>();
    float* da = grad_advantage.data_ptr<float>();
    const auto actions = static_cast<float>(num_actions_);
    for (std::int64_t i = 0; i < rows; ++i) {
      float sum = 0.0f;
      for (std::int64_t k = 0; k < num_actions_; ++k) sum += dq[i * num_actions_ + k];
      dv[i] = sum;
      const float mean = sum / actions;
      for (std::int64_t k = 0; k < num_actions_; ++k) {
        da[i * num_actions_ + k] = dq[i * num_actions_ + k] - mean;
      }
    }
    BackwardStack(streams_[0], grad_value, features, features_grad, /*accumulate=*/false, rows);
    BackwardStack(streams_[1], grad_advantage, features, features_grad, /*accumulate=*/true, rows);
  }
  if (!trunk_.empty()) {
    ActivationBackward(features_grad, trunk_.back().out, rows);
    BackwardStack(trunk_, features_grad, input_, grad_x, /*accumulate=*/false, rows);
  }
}

}  // namespace fullcycle::agents
