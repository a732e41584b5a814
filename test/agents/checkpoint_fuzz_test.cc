// Damaged checkpoints: truncated at many lengths, bytes flipped at many offsets, another
// network. Each load either throws CheckpointError with one line that names the file, or, when
// the damage missed everything the checksum covers (zip padding, names), restores the exact
// state; it never crashes and never throws anything else.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "agents/checkpoint.h"
#include "agents/single_thread.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::agents {
namespace {

constexpr std::int64_t kObs = 6;

AgentConfig SmallConfig() {
  AgentConfig config;
  config.network.hidden = {16, 8};
  config.batch_size = 4;
  config.replay_capacity = 16;
  config.warmup = 16;
  return config;
}

// A learner with a full buffer and a few updates.
void Train(Learner& learner) {
  env::NumpyRng rng(3);
  std::vector<float> obs(kObs), next_obs(kObs);
  for (int i = 0; i < 20; ++i) {
    for (auto& x : obs) x = static_cast<float>(rng.Uniform(-1, 1));
    for (auto& x : next_obs) x = static_cast<float>(rng.Uniform(-1, 1));
    learner.Observe({obs.data(), rng.Integers(5), 0.5f, next_obs.data(), i % 7 == 0});
  }
  for (int i = 0; i < 3; ++i) learner.Update();
}

std::vector<char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool SameState(const Learner& a, const Learner& b) {
  return torch::equal(a.online_values(), b.online_values()) &&
         torch::equal(a.target_values(), b.target_values()) &&
         torch::equal(a.exp_avg(), b.exp_avg()) && torch::equal(a.exp_avg_sq(), b.exp_avg_sq()) &&
         a.updates_done() == b.updates_done() && a.env_steps() == b.env_steps();
}

struct Tally {
  int cases = 0;
  int rejected = 0;
};

// Loads the damaged file; a success must give back the original state.
void CheckLoad(const Learner& original, const std::string& path, bool resume, Tally& tally) {
  Learner target(original.config(), kObs, 5, 99);
  ++tally.cases;
  try {
    if (resume) {
      (void)LoadResumeCheckpoint(target, path);
    } else {
      LoadCheckpoint(target, path);
    }
    CHECK(SameState(original, target));
  } catch (const CheckpointError& error) {
    const std::string message = error.what();
    INFO(message);
    CHECK(message.rfind(path + ": ", 0) == 0);
    CHECK(message.find('\n') == std::string::npos);
    ++tally.rejected;
  }
}

TEST_CASE("damaged checkpoints are rejected with one line, never loaded wrongly", "[checkpoint]") {
  UseSingleThread();
  Learner original(SmallConfig(), kObs, 5, 1);
  Train(original);
  const auto dir = std::filesystem::temp_directory_path() / "fullcycle_checkpoint_fuzz";
  std::filesystem::create_directories(dir);
  Tally tally;
  for (const bool resume : {false, true}) {
    const std::string good = (dir / (resume ? "resume.pt" : "model.pt")).string();
    if (resume) {
      SaveResumeCheckpoint(original, {{"loop", {1, 2, 3}}}, good);
    } else {
      SaveCheckpoint(original, good);
    }
    const std::vector<char> bytes = ReadBytes(good);
    const std::string bad = (dir / "damaged.pt").string();
    env::NumpyRng rng(resume ? 2 : 1);
    for (int i = 0; i < 150; ++i) {  // truncations, the first ones at the very start
      const auto size = static_cast<std::size_t>(i < 10 ? i : rng.Integers(bytes.size()));
      WriteBytes(bad, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size)});
      CheckLoad(original, bad, resume, tally);
    }
    for (int i = 0; i < 400; ++i) {  // one flipped byte, or 50 bytes overwritten
      std::vector<char> damaged = bytes;
      const std::size_t at = static_cast<std::size_t>(rng.Integers(damaged.size()));
      const std::size_t run = i % 2 == 0 ? 1 : std::min<std::size_t>(50, damaged.size() - at);
      for (std::size_t k = 0; k < run; ++k) damaged[at + k] ^= static_cast<char>(0x5A);
      WriteBytes(bad, damaged);
      CheckLoad(original, bad, resume, tally);
    }
  }
  // Binary garbage and an empty file.
  const std::string junk = (dir / "junk.pt").string();
  WriteBytes(junk, std::vector<char>(3000, '\x7f'));
  CheckLoad(original, junk, false, tally);
  WriteBytes(junk, {});
  CheckLoad(original, junk, true, tally);
  // Most damage is caught (a success is allowed only where it changed nothing that counts).
  INFO(tally.rejected << " of " << tally.cases << " rejected");
  CHECK(tally.cases == 1102);
  CHECK(tally.rejected > tally.cases * 3 / 4);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a model checkpoint is not resumable; another network is named", "[checkpoint]") {
  UseSingleThread();
  Learner original(SmallConfig(), kObs, 5, 1);
  const auto path = (std::filesystem::temp_directory_path() / "fullcycle_model_only.pt").string();
  SaveCheckpoint(original, path);
  Learner copy(SmallConfig(), kObs, 5, 2);
  CHECK_THROWS_AS(LoadResumeCheckpoint(copy, path), CheckpointError);
  CHECK_THROWS_WITH(LoadResumeCheckpoint(copy, path),
                    Catch::StartsWith(path + ": missing entry replay (a checkpoint"));
  AgentConfig wider = SmallConfig();
  wider.network.hidden = {32, 8};
  Learner other(wider, kObs, 5, 1);
  CHECK_THROWS_WITH(LoadCheckpoint(other, path),
                    Catch::Contains("online.q.0.weight has shape [16, 6], expected [32, 6]") &&
                        Catch::Contains("another network"));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace fullcycle::agents
