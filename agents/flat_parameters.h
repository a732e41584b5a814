// One contiguous float buffer holding all parameters of a module; the module's parameters are
// re-pointed to views into it, so flat passes (Adam, soft update) and module code share memory.
#pragma once

#include <torch/nn/module.h>

#include <cstdint>

namespace fullcycle::agents {

class FlatParameters {
 public:
  // Moves every parameter of `module` (in parameters() order, values kept) into one new 1-D
  // float buffer and makes each parameter a view of its slice. The module must outlive this
  // object's use, and must not get new parameters afterwards.
  explicit FlatParameters(torch::nn::Module& module);

  // The buffer, 1-D float [numel()].
  const torch::Tensor& values() const { return values_; }
  float* data() const { return values_.data_ptr<float>(); }
  std::int64_t numel() const { return values_.numel(); }

  // The slice of `flat` (any 1-D float buffer with this layout: gradients, Adam moments, another
  // network's parameters) that corresponds to `param`, shaped like it.
  torch::Tensor ViewOf(const torch::Tensor& flat, const torch::Tensor& param) const;

  // Index of `param`'s first element in the buffer.
  std::int64_t OffsetOf(const torch::Tensor& param) const;

  // A zero-filled buffer with this layout.
  torch::Tensor ZerosLike() const;

 private:
  torch::Tensor values_;
};

}  // namespace fullcycle::agents
