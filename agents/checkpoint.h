// Learner checkpoints: both networks, Adam's moments and the counters in one LibTorch archive.
//
// Format: a torch::serialize::OutputArchive, i.e. a zip file holding a TorchScript module
// whose parameters are the tensors below; inspected here with `unzip -l`: <stem>/data.pkl,
// <stem>/data/<n> (raw tensor storage), <stem>/code/__torch__/*.py (one `Module` class per
// nesting level listing its __parameters__), <stem>/constants.pkl, <stem>/version. Keys:
//   online.<module parameter names>, target.<module parameter names>   e.g. online.q.0.weight
//   adam.exp_avg, adam.exp_avg_sq (flat float, in online.parameters() order)
//   counters.updates_done, counters.env_steps, counters.format_version (int64 scalars)
// This is the container torch.jit.load reads, so in Python `torch.jit.load(path).state_dict()`
// should give those keys (e.g. to load "online.*" into an equivalent nn.Module); that has not
// been tried: there is no Python torch on this machine.
#pragma once

#include <string>

#include "agents/learner.h"

namespace fullcycle::agents {

inline constexpr std::int64_t kCheckpointFormatVersion = 1;

// Writes the learner's state to `path` (throws on I/O errors).
void SaveCheckpoint(const Learner& learner, const std::string& path);

// Restores a checkpoint into a learner of the same network shape: parameters, target, Adam
// moments and counters. The replay buffer and the RNG streams are not part of it. Throws
// std::runtime_error naming the key on a missing entry or a shape mismatch.
void LoadCheckpoint(Learner& learner, const std::string& path);

}  // namespace fullcycle::agents
