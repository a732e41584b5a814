// The fused evaluation of a QNetwork: forward and hand-written backward through its Linear
// chains with the project's small-batch products (small_gemm.h) on the module's own parameter
// tensors, into preallocated buffers (no autograd graph, no per-call buffer allocation).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "agents/agent_config.h"

namespace fullcycle::agents {

class FlatParameters;
class LinearStackImpl;
class QNetworkImpl;

// Receives final gradient values block by block during a streamed Backward, e.g. to apply the
// optimiser while the block is still in cache. Offsets index the FlatParameters buffer.
class GradientSink {
 public:
  virtual ~GradientSink() = default;
  virtual void Consume(std::int64_t offset, std::int64_t count, const float* grad) = 0;
};

class QNetworkKernels {
 public:
  // Plans `net` for batches of up to max_rows rows. With `flat` (the FlatParameters of `net`)
  // and `flat_grads` (a buffer of its layout), Backward writes the gradients there.
  QNetworkKernels(const QNetworkImpl& net, std::int64_t max_rows,
                  const FlatParameters* flat = nullptr, const at::Tensor& flat_grads = {});

  // Q(x) for x [rows, obs_size] (contiguous float, rows <= max_rows), the same math as
  // net.forward. Returns a view [rows, num_actions] of an internal buffer, valid until the next
  // Forward. Keeps the activations (and a handle on x) for Backward.
  at::Tensor Forward(const at::Tensor& x);

  // Overwrites the gradient buffer with dLoss/dparams for the first grad_q.size(0) rows of the
  // last Forward's batch, given dLoss/dQ [rows, num_actions] for those rows.
  void Backward(const at::Tensor& grad_q);

  // The same gradients, streamed: each block of a layer's weight (and its bias) gradient goes to
  // `sink` as soon as it is computed, after every use of that layer's parameters in this
  // backward pass, so the sink may update the parameters in place. The buffer is not written.
  void Backward(const at::Tensor& grad_q, GradientSink& sink);

 private:
  struct Layer {
    at::Tensor weight;       // [out, in], the module's parameter
    at::Tensor bias;         // [out]
    at::Tensor grad_weight;  // views into flat_grads (undefined without gradients)
    at::Tensor grad_bias;
    at::Tensor out;   // [max_rows, out]: the layer's output (after its activation, if any)
    at::Tensor grad;  // [max_rows, out]: dLoss/d(pre-activation output) scratch
    std::int64_t weight_offset = 0;  // in the flat buffer
    std::int64_t bias_offset = 0;
    bool activate = false;
  };
  using Stack = std::vector<Layer>;

  Stack PlanStack(const LinearStackImpl& stack_module, std::int64_t max_rows,
                  const FlatParameters* flat, const at::Tensor& flat_grads) const;
  at::Tensor ForwardStack(Stack& stack, const at::Tensor& input, std::int64_t rows);
  // Backpropagates from dLoss/d(pre-activation output of the last layer) `grad_out`; writes (or,
  // with accumulate, adds) dLoss/d(input) into input_grad when it is defined.
  void BackwardStack(Stack& stack, at::Tensor grad_out, const at::Tensor& input,
                     const at::Tensor& input_grad, bool accumulate, std::int64_t rows);
  // dLoss/dW and dLoss/db of one layer, into the buffer views or, in blocks, into sink_.
  void ParameterGradients(Layer& layer, const at::Tensor& grad_out, const at::Tensor& input,
                          std::int64_t rows);
  // The hidden layers' activation, in place on n values.
  void Activate(float* y, std::int64_t n) const;
  void BackwardAll(const at::Tensor& grad_q);
  void ActivationBackward(const at::Tensor& grad, const at::Tensor& out, std::int64_t rows) const;

  Activation activation_;
  std::int64_t num_actions_;
  std::int64_t max_rows_;
  bool has_grads_;
  Stack trunk_;
  std::vector<Stack> streams_;
  at::Tensor q_;                  // [max_rows, num_actions], dueling output
  at::Tensor input_;              // the last Forward's x
  at::Tensor block_;              // scratch for streamed gradient blocks
  GradientSink* sink_ = nullptr;  // set during a streamed Backward
  std::int64_t rows_ = 0;
};

}  // namespace fullcycle::agents
