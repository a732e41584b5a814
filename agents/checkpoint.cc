// Learner checkpoints: LibTorch archives with an integrity checksum, written atomically.
#include "agents/checkpoint.h"

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "agents/atomic_file.h"
#include "env/state_io.h"

namespace fullcycle::agents {
namespace {

using torch::serialize::InputArchive;
using torch::serialize::OutputArchive;

// A 64-bit hash of byte ranges, eight bytes at a time (a multiply-xorshift mix per word).
class Checksum {
 public:
  void Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (; size >= 8; bytes += 8, size -= 8) {
      std::uint64_t word;
      std::memcpy(&word, bytes, 8);
      Mix(word);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, bytes, size);
    Mix(tail ^ (static_cast<std::uint64_t>(size) << 56));
  }
  void Add(const torch::Tensor& tensor) {
    const torch::Tensor t = tensor.contiguous();
    Add(t.data_ptr(), static_cast<std::size_t>(t.numel()) * t.element_size());
  }
  void Add(std::uint64_t word) { Mix(word); }
  std::uint64_t value() const { return hash_; }

 private:
  void Mix(std::uint64_t word) {
    hash_ = (hash_ ^ word) * 0x9E3779B97F4A7C15ULL;
    hash_ ^= hash_ >> 29;
  }
  std::uint64_t hash_ = 0x6675636C65ULL;
};

torch::Tensor Scalar(std::int64_t value) { return torch::tensor(value, torch::kLong); }

torch::Tensor Words(const std::vector<std::uint64_t>& words) {
  return torch::from_blob(const_cast<std::uint64_t*>(words.data()),
                          {static_cast<std::int64_t>(words.size())}, torch::kLong)
      .clone();
}

// The generator's state as the carried-state word list lays it out (env/state_io.h).
std::vector<std::uint64_t> RngWords(const env::NumpyRngState& state) {
  env::StateWriter words;
  words.PutRng(state);
  return words.words();
}

// The held rows of a replay array (rows [0, held) of `row_size` values).
template <typename T>
torch::Tensor HeldRows(std::span<T> values, std::int64_t held, std::int64_t row_size,
                       torch::ScalarType type) {
  std::vector<std::int64_t> shape = {held};
  if (row_size > 1) shape.push_back(row_size);
  return torch::from_blob(const_cast<std::remove_const_t<T>*>(values.data()), shape, type);
}

struct ReplayTensors {
  torch::Tensor obs, next_obs, actions, rewards, dones;
};

ReplayTensors HeldReplay(const ReplayBuffer& replay) {
  const ConstReplayArrays arrays = replay.Storage();
  const std::int64_t held = replay.size();
  return {HeldRows(arrays.obs, held, replay.obs_size(), torch::kFloat),
          HeldRows(arrays.next_obs, held, replay.obs_size(), torch::kFloat),
          HeldRows(arrays.actions, held, 1, torch::kLong),
          HeldRows(arrays.rewards, held, 1, torch::kFloat),
          HeldRows(arrays.dones, held, 1, torch::kFloat)};
}

// The checksum of everything a checkpoint holds; `carried` null for a model checkpoint.
std::uint64_t StateChecksum(const Learner& learner, const CarriedState* carried) {
  Checksum sum;
  for (const torch::Tensor& t : {learner.online_values(), learner.target_values(),
                                 learner.exp_avg(), learner.exp_avg_sq()}) {
    sum.Add(t);
  }
  sum.Add(static_cast<std::uint64_t>(learner.updates_done()));
  sum.Add(static_cast<std::uint64_t>(learner.env_steps()));
  if (carried == nullptr) return sum.value();
  const ReplayTensors replay = HeldReplay(learner.replay());
  for (const torch::Tensor& t :
       {replay.obs, replay.next_obs, replay.actions, replay.rewards, replay.dones}) {
    sum.Add(t);
  }
  sum.Add(static_cast<std::uint64_t>(learner.replay().total_added()));
  for (const auto& words :
       {RngWords(learner.exploration_rng().state()), RngWords(learner.replay().rng().state())}) {
    for (const std::uint64_t w : words) sum.Add(w);
  }
  for (const auto& [name, words] : *carried) {
    sum.Add(name.data(), name.size());
    sum.Add(words.data(), words.size() * sizeof(std::uint64_t));
  }
  return sum.value();
}

void WriteLearner(OutputArchive& root, const Learner& learner) {
  OutputArchive online;
  learner.online().save(online);
  root.write("online", online);
  OutputArchive target;
  learner.target().save(target);
  root.write("target", target);
  OutputArchive adam;
  adam.write("exp_avg", learner.exp_avg());
  adam.write("exp_avg_sq", learner.exp_avg_sq());
  root.write("adam", adam);
  OutputArchive counters;
  counters.write("updates_done", Scalar(learner.updates_done()));
  counters.write("env_steps", Scalar(learner.env_steps()));
  counters.write("format_version", Scalar(kCheckpointFormatVersion));
  root.write("counters", counters);
}

void WriteResumeParts(OutputArchive& root, const Learner& learner, const CarriedState& carried) {
  const ReplayTensors held = HeldReplay(learner.replay());
  OutputArchive replay;
  replay.write("obs", held.obs);
  replay.write("next_obs", held.next_obs);
  replay.write("actions", held.actions);
  replay.write("rewards", held.rewards);
  replay.write("dones", held.dones);
  replay.write("total_added", Scalar(learner.replay().total_added()));
  root.write("replay", replay);
  OutputArchive streams;
  streams.write("exploration", Words(RngWords(learner.exploration_rng().state())));
  streams.write("replay", Words(RngWords(learner.replay().rng().state())));
  root.write("streams", streams);
  OutputArchive carried_archive;
  for (const auto& [name, words] : carried) carried_archive.write(name, Words(words));
  root.write("carried", carried_archive);
}

// Saves through AtomicFile. The writer never throws into LibTorch (its stream writer would
// write again from a destructor): the first error is kept and thrown after save_to.
void WriteArchive(OutputArchive& root, std::uint64_t checksum, const std::string& path) {
  OutputArchive integrity;
  integrity.write("checksum", Scalar(static_cast<std::int64_t>(checksum)));
  root.write("integrity", integrity);
  AtomicFile file(path);
  std::string error;
  root.save_to([&file, &error](const void* data, std::size_t size) -> std::size_t {
    if (error.empty()) {
      try {
        file.Write(data, size);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    return size;
  });
  if (!error.empty()) throw std::runtime_error(error);
  file.Commit();
}

// --- Loading ---

[[noreturn]] void Bad(const std::string& path, const std::string& what) {
  throw CheckpointError(path + ": " + what);
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string MissingEntry(const std::string& full_key) {
  return "missing entry " + full_key + " (a checkpoint of another network or kind?)";
}

InputArchive Child(InputArchive& archive, const std::string& key, const std::string& full_key,
                   const std::string& path) {
  InputArchive child;
  if (!archive.try_read(key, child)) Bad(path, MissingEntry(full_key));
  return child;
}

torch::Tensor ReadTensor(InputArchive& archive, const std::string& key, const std::string& full_key,
                         const std::string& path) {
  torch::Tensor value;
  if (!archive.try_read(key, value)) Bad(path, MissingEntry(full_key));
  return value;
}

// Reads `key` into `destination` in place (copy_), so flat-buffer views stay views.
void ReadInto(InputArchive& archive, const std::string& key, const std::string& full_key,
              const torch::Tensor& destination, const std::string& path) {
  const torch::Tensor value = ReadTensor(archive, key, full_key, path);
  if (value.sizes() != destination.sizes() || value.scalar_type() != destination.scalar_type()) {
    Bad(path, "entry " + full_key + " has shape " + c10::str(value.sizes()) + ", expected " +
                  c10::str(destination.sizes()) + " (a checkpoint of another network or config)");
  }
  destination.copy_(value);
}

// Module::load would re-point parameters at the loaded storage; this copies instead.
void ReadModule(InputArchive& archive, torch::nn::Module& module, const std::string& prefix,
                const std::string& path) {
  for (const auto& param : module.named_parameters(/*recurse=*/false)) {
    ReadInto(archive, param.key(), prefix + param.key(), param.value(), path);
  }
  for (const auto& child : module.named_children()) {
    InputArchive child_archive = Child(archive, child.key(), prefix + child.key(), path);
    ReadModule(child_archive, *child.value(), prefix + child.key() + ".", path);
  }
}

std::int64_t ReadScalar(InputArchive& archive, const std::string& key, const std::string& full_key,
                        const std::string& path) {
  const torch::Tensor value = ReadTensor(archive, key, full_key, path);
  if (value.numel() != 1 || value.scalar_type() != torch::kLong) {
    Bad(path, "entry " + full_key + " is not an integer");
  }
  return value.item<std::int64_t>();
}

std::vector<std::uint64_t> ReadWords(InputArchive& archive, const std::string& key,
                                     const std::string& full_key, const std::string& path) {
  const torch::Tensor value = ReadTensor(archive, key, full_key, path).contiguous();
  if (value.dim() != 1 || value.scalar_type() != torch::kLong) {
    Bad(path, "entry " + full_key + " is not a list of integers");
  }
  const auto* data = static_cast<const std::uint64_t*>(value.data_ptr());
  return {data, data + value.numel()};
}

env::NumpyRngState ReadRng(InputArchive& archive, const std::string& key,
                           const std::string& full_key, const std::string& path) {
  const std::vector<std::uint64_t> words = ReadWords(archive, key, full_key, path);
  try {
    env::StateReader reader(words, full_key);
    const env::NumpyRngState state = reader.GetRng();
    reader.Finish();
    return state;
  } catch (const env::StateFormatError& error) {
    Bad(path, error.what());
  }
}

// The learner part; returns the format version.
std::int64_t ReadLearner(InputArchive& root, Learner& learner, const std::string& path) {
  InputArchive counters = Child(root, "counters", "counters", path);
  const std::int64_t version =
      ReadScalar(counters, "format_version", "counters.format_version", path);
  if (version < 1 || version > kCheckpointFormatVersion) {
    Bad(path, "unsupported checkpoint format version " + std::to_string(version));
  }
  for (const std::string name : {"online", "target"}) {
    InputArchive net = Child(root, name, name, path);
    ReadModule(net, name == "online" ? learner.online() : learner.target(), name + ".", path);
  }
  InputArchive adam = Child(root, "adam", "adam", path);
  ReadInto(adam, "exp_avg", "adam.exp_avg", learner.exp_avg(), path);
  ReadInto(adam, "exp_avg_sq", "adam.exp_avg_sq", learner.exp_avg_sq(), path);
  const std::int64_t updates = ReadScalar(counters, "updates_done", "counters.updates_done", path);
  const std::int64_t steps = ReadScalar(counters, "env_steps", "counters.env_steps", path);
  if (updates < 0 || steps < 0) Bad(path, "negative counters");
  learner.RestoreCounters(updates, steps);
  return version;
}

void ReadReplay(InputArchive& root, ReplayBuffer& replay, const std::string& path) {
  InputArchive archive = Child(root, "replay", "replay", path);
  const std::int64_t total = ReadScalar(archive, "total_added", "replay.total_added", path);
  if (total < 0) Bad(path, "entry replay.total_added is negative");
  replay.RestoreCounters(total);
  const ReplayArrays arrays = replay.Storage();
  const std::int64_t held = replay.size();
  const std::int64_t obs = replay.obs_size();
  ReadInto(archive, "obs", "replay.obs", HeldRows(arrays.obs, held, obs, torch::kFloat), path);
  ReadInto(archive, "next_obs", "replay.next_obs",
           HeldRows(arrays.next_obs, held, obs, torch::kFloat), path);
  ReadInto(archive, "actions", "replay.actions", HeldRows(arrays.actions, held, 1, torch::kLong),
           path);
  ReadInto(archive, "rewards", "replay.rewards", HeldRows(arrays.rewards, held, 1, torch::kFloat),
           path);
  ReadInto(archive, "dones", "replay.dones", HeldRows(arrays.dones, held, 1, torch::kFloat), path);
}

CarriedState ReadResumeParts(InputArchive& root, Learner& learner, const std::string& path) {
  ReadReplay(root, learner.replay(), path);
  InputArchive streams = Child(root, "streams", "streams", path);
  learner.exploration_rng().set_state(ReadRng(streams, "exploration", "streams.exploration", path));
  learner.replay().rng().set_state(ReadRng(streams, "replay", "streams.replay", path));
  InputArchive archive = Child(root, "carried", "carried", path);
  CarriedState carried;
  for (const std::string& name : archive.keys()) {
    carried[name] = ReadWords(archive, name, "carried." + name, path);
  }
  return carried;
}

void CheckIntegrity(InputArchive& root, std::uint64_t expected, const std::string& path) {
  InputArchive integrity = Child(root, "integrity", "integrity", path);
  const auto stored =
      static_cast<std::uint64_t>(ReadScalar(integrity, "checksum", "integrity.checksum", path));
  if (stored != expected) Bad(path, "checksum mismatch: the file is corrupted");
}

std::uint64_t LittleEndian(const std::string& bytes, std::size_t at, int width) {
  std::uint64_t value = 0;
  for (int i = width - 1; i >= 0; --i) {
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  }
  return value;
}

// The zip directory's sizes and offsets lie within the file: LibTorch allocates what a record's
// size field says before reading it, so a damaged field would ask for gigabytes.
void CheckZipDirectory(const std::string& bytes, const std::string& path) {
  constexpr std::size_t kEndRecord = 22;  // end of central directory record, without comment
  const std::size_t size = bytes.size();
  std::size_t end = std::string::npos;
  for (std::size_t at = size >= kEndRecord ? size - kEndRecord + 1 : 0; at-- > 0;) {
    if (LittleEndian(bytes, at, 4) == 0x06054b50) {
      end = at;
      break;
    }
    if (size - at > kEndRecord + 0xFFFF) break;
  }
  if (end == std::string::npos) {
    Bad(path,
        "cannot read the checkpoint (truncated or not a FullCycle checkpoint): no zip "
        "directory");
  }
  std::size_t at = LittleEndian(bytes, end + 16, 4);  // start of the central directory
  const std::uint64_t entries = LittleEndian(bytes, end + 10, 2);
  for (std::uint64_t i = 0; i < entries; ++i) {
    if (at + 46 > end || LittleEndian(bytes, at, 4) != 0x02014b50) {
      Bad(path, "damaged zip directory: the checkpoint file is corrupted");
    }
    const std::uint64_t compressed = LittleEndian(bytes, at + 20, 4);
    const std::uint64_t uncompressed = LittleEndian(bytes, at + 24, 4);
    const std::uint64_t offset = LittleEndian(bytes, at + 42, 4);
    // 0xFFFFFFFF: the value is in the zip64 extra field; the record's bounds are checked there.
    for (const std::uint64_t value : {compressed, uncompressed, offset}) {
      if (value != 0xFFFFFFFFu && value > size) {
        Bad(path, "damaged zip directory: the checkpoint file is corrupted");
      }
    }
    at += 46 + LittleEndian(bytes, at + 28, 2) + LittleEndian(bytes, at + 30, 2) +
          LittleEndian(bytes, at + 32, 2);
  }
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in.good() && !in.eof()) Bad(path, "cannot read the checkpoint file");
  return bytes;
}

// Runs `load` on the opened archive, turning LibTorch's errors into one-line CheckpointErrors.
template <typename Load>
auto WithArchive(const std::string& path, Load load) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) Bad(path, "no such checkpoint file");
  const std::string bytes = ReadFile(path);
  CheckZipDirectory(bytes, path);
  try {
    InputArchive root;
    root.load_from(bytes.data(), bytes.size());
    return load(root);
  } catch (const CheckpointError&) {
    throw;
  } catch (const c10::Error& e) {
    Bad(path, "cannot read the checkpoint (truncated or not a FullCycle checkpoint): " +
                  FirstLine(e.what_without_backtrace()));
  } catch (const std::exception& e) {  // LibTorch's reader also throws standard exceptions
    Bad(path, "cannot read the checkpoint (truncated or not a FullCycle checkpoint): " +
                  FirstLine(e.what()));
  }
}

}  // namespace

void SaveCheckpoint(const Learner& learner, const std::string& path) {
  OutputArchive root;
  WriteLearner(root, learner);
  WriteArchive(root, StateChecksum(learner, nullptr), path);
}

void SaveResumeCheckpoint(const Learner& learner, const CarriedState& carried,
                          const std::string& path) {
  OutputArchive root;
  WriteLearner(root, learner);
  WriteResumeParts(root, learner, carried);
  WriteArchive(root, StateChecksum(learner, &carried), path);
}

void LoadCheckpoint(Learner& learner, const std::string& path) {
  torch::NoGradGuard no_grad;
  WithArchive(path, [&](InputArchive& root) {
    const std::int64_t version = ReadLearner(root, learner, path);
    if (version == 1) return;  // written before checksums
    InputArchive replay;
    const bool resumable = root.try_read("replay", replay);
    if (!resumable) {
      CheckIntegrity(root, StateChecksum(learner, nullptr), path);
      return;
    }
    // A resumable checkpoint's checksum covers its other parts too: read them into a copy.
    Learner scratch(learner.config(), learner.obs_size(), learner.num_actions(), 0);
    ReadLearner(root, scratch, path);
    const CarriedState carried = ReadResumeParts(root, scratch, path);
    CheckIntegrity(root, StateChecksum(scratch, &carried), path);
  });
}

CarriedState LoadResumeCheckpoint(Learner& learner, const std::string& path) {
  torch::NoGradGuard no_grad;
  return WithArchive(path, [&](InputArchive& root) {
    if (ReadLearner(root, learner, path) < 2) Bad(path, "not a resumable checkpoint");
    CarriedState carried = ReadResumeParts(root, learner, path);
    CheckIntegrity(root, StateChecksum(learner, &carried), path);
    return carried;
  });
}

}  // namespace fullcycle::agents
