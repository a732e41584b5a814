// Learner checkpoints in one LibTorch archive: both networks, Adam's moments and the counters
// (model.pt); a resumable checkpoint adds the replay buffer, the learner's random streams and
// the carried state of the environment, the attacks and the run loop.
//
// Format: a torch::serialize::OutputArchive, i.e. a zip file holding a TorchScript module
// whose parameters are the tensors below (<stem>/data.pkl, <stem>/data/<n> raw storage,
// <stem>/code/__torch__/*.py, <stem>/constants.pkl, <stem>/version). Keys:
//   online.<module parameter names>, target.<module parameter names>   e.g. online.q.0.weight
//   adam.exp_avg, adam.exp_avg_sq (flat float, in online.parameters() order)
//   counters.updates_done, counters.env_steps, counters.format_version (int64 scalars)
//   integrity.checksum (int64): a 64-bit hash of every value above and below, in this order
// Resumable checkpoints also hold:
//   replay.obs, replay.next_obs [held, obs_size] float; replay.actions [held] int64;
//   replay.rewards, replay.dones [held] float; replay.total_added (int64 scalar)
//   streams.exploration, streams.replay: a NumPy PCG64 state as 6 int64 words
//   carried.<name>: the word lists of CarriedState, as int64
// Files are written atomically (agents/atomic_file.h): a crash leaves the previous file.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "agents/learner.h"

namespace fullcycle::agents {

// 2: integrity checksum, resumable contents. Version 1 files (no checksum) still load as models.
inline constexpr std::int64_t kCheckpointFormatVersion = 2;

// Named word lists (env::StateWriter) that a resumable checkpoint carries besides the learner.
using CarriedState = std::map<std::string, std::vector<std::uint64_t>>;

// A checkpoint that cannot be used: unreadable, truncated, corrupted, or of another network.
// The message is one line that starts with the file's path.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes the learner's networks, Adam state and counters to `path` (throws std::runtime_error
// naming the file on an I/O error such as a full disk; the previous file is then kept).
void SaveCheckpoint(const Learner& learner, const std::string& path);
// The same plus the replay buffer, the learner's streams and `carried`.
void SaveResumeCheckpoint(const Learner& learner, const CarriedState& carried,
                          const std::string& path);

// Restores the networks, Adam moments and counters into a learner of the same network shape
// (either kind of checkpoint). Throws CheckpointError.
void LoadCheckpoint(Learner& learner, const std::string& path);
// Restores all that SaveResumeCheckpoint wrote and returns the carried state; throws
// CheckpointError (then the learner may be partly overwritten: load another or start over).
CarriedState LoadResumeCheckpoint(Learner& learner, const std::string& path);

}  // namespace fullcycle::agents
