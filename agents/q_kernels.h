// The fused evaluation of a QNetwork: forward and hand-written backward through its Linear
// chains with the project's small-batch products (small_gemm.h) on the module's own parameter
// tensors, into preallocated buffers (no autograd graph, no per-call buffer allocation).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "agents/agent_config.h"
#include "agents/flat_ops.h"

namespace fullcycle::agents {

class FlatParameters;
class LinearStackImpl;
class QNetworkImpl;

// One Adam step to apply during a backward pass, on buffers of the FlatParameters layout.
struct FusedAdam {
  AdamStepScalars scalars;
  float* params = nullptr;
  float* exp_avg = nullptr;
  float* exp_avg_sq = nullptr;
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

  // The same gradients fed straight into `adam` (each layer's once its input gradient, the
  // last use of its parameters, is taken); the gradient buffer is not written. Returns the
  // squared norm of the gradients.
  double Backward(const at::Tensor& grad_q, const FusedAdam& adam);

  // dLoss/dx for the first grad_q.size(0) rows of the last Forward's batch into grad_x
  // [rows, obs_size], given dLoss/dQ; no parameter gradient is computed or written. Works
  // without a gradient buffer (e.g. for an FGSM attack on the acting network).
  void InputGradient(const at::Tensor& grad_q, const at::Tensor& grad_x);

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
  // dLoss/dW and dLoss/db of one layer, into the buffer views or into adam_.
  void ParameterGradients(Layer& layer, const at::Tensor& grad_out, const at::Tensor& input,
                          std::int64_t rows);
  // The hidden layers' activation, in place on n values.
  void Activate(float* y, std::int64_t n) const;
  void BackwardAll(const at::Tensor& grad_q, const at::Tensor& grad_x);
  void ActivationBackward(const at::Tensor& grad, const at::Tensor& out, std::int64_t rows) const;

  Activation activation_;
  std::int64_t num_actions_;
  std::int64_t max_rows_;
  bool has_grads_;
  Stack trunk_;
  std::vector<Stack> streams_;
  at::Tensor q_;                     // [max_rows, num_actions], dueling output
  at::Tensor input_;                 // the last Forward's x
  at::Tensor block_;                 // scratch for gradient blocks under adam_
  const FusedAdam* adam_ = nullptr;  // set during a Backward with Adam
  double squares_ = 0.0;             // its sum of squared gradients
  bool parameters_ = true;           // false during InputGradient
  std::int64_t rows_ = 0;
};

}  // namespace fullcycle::agents
