// Learner checkpoints: both networks, Adam's moments and the counters in one LibTorch archive.
#include "agents/checkpoint.h"

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <stdexcept>

namespace fullcycle::agents {
namespace {

torch::Tensor Scalar(std::int64_t value) { return torch::tensor(value, torch::kLong); }

// Reads `key` into `destination` in place (copy_), so flat-buffer views stay views.
// `full_key` is the dotted path from the root, for messages.
void ReadInto(torch::serialize::InputArchive& archive, const std::string& key,
              const std::string& full_key, const torch::Tensor& destination,
              const std::string& path) {
  torch::Tensor value;
  if (!archive.try_read(key, value)) throw std::runtime_error(path + ": missing entry " + full_key);
  if (value.sizes() != destination.sizes()) {
    throw std::runtime_error(path + ": entry " + full_key + " has shape " +
                             c10::str(value.sizes()) + ", expected " +
                             c10::str(destination.sizes()));
  }
  destination.copy_(value);
}

// Module::load would re-point parameters at the loaded storage; this copies instead.
void ReadModule(torch::serialize::InputArchive& archive, torch::nn::Module& module,
                const std::string& prefix, const std::string& path) {
  for (const auto& param : module.named_parameters(/*recurse=*/false)) {
    ReadInto(archive, param.key(), prefix + param.key(), param.value(), path);
  }
  for (const auto& child : module.named_children()) {
    torch::serialize::InputArchive child_archive;
    if (!archive.try_read(child.key(), child_archive)) {
      throw std::runtime_error(path + ": missing entry " + prefix + child.key());
    }
    ReadModule(child_archive, *child.value(), prefix + child.key() + ".", path);
  }
}

std::int64_t ReadScalar(torch::serialize::InputArchive& archive, const std::string& key,
                        const std::string& path) {
  torch::Tensor value;
  if (!archive.try_read(key, value) || value.numel() != 1) {
    throw std::runtime_error(path + ": missing entry counters." + key);
  }
  return value.item<std::int64_t>();
}

}  // namespace

void SaveCheckpoint(const Learner& learner, const std::string& path) {
  torch::serialize::OutputArchive root;
  torch::serialize::OutputArchive online;
  learner.online().save(online);
  root.write("online", online);
  torch::serialize::OutputArchive target;
  learner.target().save(target);
  root.write("target", target);
  torch::serialize::OutputArchive adam;
  adam.write("exp_avg", learner.exp_avg());
  adam.write("exp_avg_sq", learner.exp_avg_sq());
  root.write("adam", adam);
  torch::serialize::OutputArchive counters;
  counters.write("updates_done", Scalar(learner.updates_done()));
  counters.write("env_steps", Scalar(learner.env_steps()));
  counters.write("format_version", Scalar(kCheckpointFormatVersion));
  root.write("counters", counters);
  root.save_to(path);
}

void LoadCheckpoint(Learner& learner, const std::string& path) {
  torch::NoGradGuard no_grad;
  torch::serialize::InputArchive root;
  root.load_from(path);
  torch::serialize::InputArchive counters;
  if (!root.try_read("counters", counters)) throw std::runtime_error(path + ": missing counters");
  if (ReadScalar(counters, "format_version", path) != kCheckpointFormatVersion) {
    throw std::runtime_error(path + ": unsupported checkpoint format version");
  }
  for (const std::string name : {"online", "target"}) {
    torch::serialize::InputArchive net;
    if (!root.try_read(name, net)) throw std::runtime_error(path + ": missing entry " + name);
    ReadModule(net, name == "online" ? learner.online() : learner.target(), name + ".", path);
  }
  torch::serialize::InputArchive adam;
  if (!root.try_read("adam", adam)) throw std::runtime_error(path + ": missing entry adam");
  ReadInto(adam, "exp_avg", "adam.exp_avg", learner.exp_avg(), path);
  ReadInto(adam, "exp_avg_sq", "adam.exp_avg_sq", learner.exp_avg_sq(), path);
  learner.RestoreCounters(ReadScalar(counters, "updates_done", path),
                          ReadScalar(counters, "env_steps", path));
}

}  // namespace fullcycle::agents
