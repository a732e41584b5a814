// One contiguous float buffer holding all parameters of a module.
#include "agents/flat_parameters.h"

#include <cstdint>
#include <stdexcept>

namespace fullcycle::agents {

FlatParameters::FlatParameters(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  auto params = module.parameters();
  std::int64_t total = 0;
  for (const auto& param : params) {
    if (param.scalar_type() != torch::kFloat) {
      throw std::invalid_argument("FlatParameters: only float parameters are supported");
    }
    total += param.numel();
  }
  values_ = torch::empty({total}, torch::kFloat);
  std::int64_t offset = 0;
  for (auto& param : params) {
    torch::Tensor view = values_.narrow(0, offset, param.numel()).view(param.sizes());
    view.copy_(param);
    param.set_data(view);
    offset += param.numel();
  }
}

std::int64_t FlatParameters::OffsetOf(const torch::Tensor& param) const {
  const auto base = reinterpret_cast<std::uintptr_t>(data());
  const auto start = reinterpret_cast<std::uintptr_t>(param.data_ptr<float>());
  const auto offset = static_cast<std::int64_t>((start - base) / sizeof(float));
  if (start < base || offset + param.numel() > numel()) {
    throw std::logic_error("FlatParameters: parameter is not in this buffer");
  }
  return offset;
}

torch::Tensor FlatParameters::ViewOf(const torch::Tensor& flat, const torch::Tensor& param) const {
  if (flat.numel() != numel()) throw std::logic_error("FlatParameters::ViewOf: layout differs");
  return flat.narrow(0, OffsetOf(param), param.numel()).view(param.sizes());
}

torch::Tensor FlatParameters::ZerosLike() const { return torch::zeros({numel()}, torch::kFloat); }

}  // namespace fullcycle::agents
