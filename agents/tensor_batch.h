// A sampled replay batch held in tensors; s and s' are the two halves of one [2B, obs] buffer so
// that the Double DQN target can run a single forward pass over [s; s'].
#pragma once

#include <ATen/ATen.h>

#include <cstdint>

#include "agents/replay_buffer.h"

namespace fullcycle::agents {

struct TensorBatch {
  at::Tensor states;   // [2B, obs_size] float: rows [0, B) are s, rows [B, 2B) are s'
  at::Tensor actions;  // [B] int64
  at::Tensor rewards;  // [B] float
  at::Tensor dones;    // [B] float, 1 = done

  std::int64_t size() const { return actions.size(0); }
  at::Tensor obs() const { return states.narrow(0, 0, size()); }
  at::Tensor next_obs() const { return states.narrow(0, size(), size()); }

  // Zero-filled tensors for `batch` transitions of obs_size floats.
  static TensorBatch Allocate(std::int64_t batch, std::int64_t obs_size) {
    TensorBatch out;
    out.states = at::zeros({2 * batch, obs_size}, at::kFloat);
    out.actions = at::zeros({batch}, at::kLong);
    out.rewards = at::zeros({batch}, at::kFloat);
    out.dones = at::zeros({batch}, at::kFloat);
    return out;
  }

  // Raw destinations for ReplayBuffer::Sample.
  BatchOut Out() const {
    const std::int64_t row_floats = size() * states.size(1);
    return BatchOut{states.data_ptr<float>(), states.data_ptr<float>() + row_floats,
                    actions.data_ptr<std::int64_t>(), rewards.data_ptr<float>(),
                    dones.data_ptr<float>()};
  }
};

}  // namespace fullcycle::agents
