// Checkpoints: a round trip reproduces Q-values, the target, Adam state and counters exactly,
// and training continues identically; bad files are reported.
#include "agents/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "agents/learner.h"
#include "agents/single_thread.h"
#include "test/agents/torch_catch.h"

namespace fullcycle::agents {
namespace {

constexpr std::int64_t kObs = 6;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fullcycle_" + name)).string();
}

AgentConfig SmallConfig(Algorithm algorithm) {
  AgentConfig config;
  config.algorithm = algorithm;
  config.network.hidden = {32, 16};
  config.network.stream_hidden = {8};
  config.batch_size = 8;
  config.replay_capacity = 32;
  config.warmup = 32;
  config.target_update_every = 2;
  return config;
}

void Train(Learner& learner, int updates) {
  env::NumpyRng rng(4);
  std::vector<float> obs(kObs), next_obs(kObs);
  while (learner.replay().size() < learner.config().warmup) {
    for (auto& x : obs) x = static_cast<float>(rng.Uniform(-1, 1));
    for (auto& x : next_obs) x = static_cast<float>(rng.Uniform(-1, 1));
    learner.Observe({obs.data(), rng.Integers(5), 0.3f, next_obs.data(), false});
  }
  for (int i = 0; i < updates; ++i) learner.Update();
}

TEST_CASE("a checkpoint round trip restores the learner exactly", "[checkpoint]") {
  UseSingleThread();
  for (const Algorithm algorithm : {Algorithm::kDqn, Algorithm::kDuelingDqn}) {
    const AgentConfig config = SmallConfig(algorithm);
    Learner trained(config, kObs, 5, 1);
    Train(trained, 7);
    const std::string path = TempPath("checkpoint_test.pt");
    SaveCheckpoint(trained, path);

    Learner restored(config, kObs, 5, 2);  // another seed: other initial weights
    LoadCheckpoint(restored, path);
    CHECK(torch::equal(restored.online_values(), trained.online_values()));
    CHECK(torch::equal(restored.target_values(), trained.target_values()));
    CHECK(torch::equal(restored.exp_avg(), trained.exp_avg()));
    CHECK(torch::equal(restored.exp_avg_sq(), trained.exp_avg_sq()));
    CHECK(restored.updates_done() == 7);
    CHECK(restored.env_steps() == trained.env_steps());
    const torch::Tensor x = torch::randn({4, kObs});
    CHECK(torch::equal(restored.QValues(x), trained.QValues(x)));

    // The parameters are still views into the flat buffers: training goes on identically.
    TensorBatch batch = TensorBatch::Allocate(config.batch_size, kObs);
    trained.replay().Sample(config.batch_size, batch.Out());
    trained.UpdateOn(batch);
    restored.UpdateOn(batch);
    CHECK(torch::equal(restored.online_values(), trained.online_values()));
    CHECK(torch::equal(restored.QValues(x), trained.QValues(x)));

    // A zip archive (TorchScript container).
    std::ifstream file(path, std::ios::binary);
    char magic[2] = {0, 0};
    file.read(magic, 2);
    CHECK(std::string(magic, 2) == "PK");
    std::remove(path.c_str());
  }
}

TEST_CASE("loading into another shape or a missing file fails clearly", "[checkpoint]") {
  Learner small(SmallConfig(Algorithm::kDqn), kObs, 5, 1);
  const std::string path = TempPath("checkpoint_shape_test.pt");
  SaveCheckpoint(small, path);
  AgentConfig wider = SmallConfig(Algorithm::kDqn);
  wider.network.hidden = {64, 16};
  Learner other(wider, kObs, 5, 1);
  CHECK_THROWS_WITH(LoadCheckpoint(other, path),
                    Catch::Contains("online.q.0.weight") && Catch::Contains("shape"));
  Learner dueling(SmallConfig(Algorithm::kDuelingDqn), kObs, 5, 1);
  CHECK_THROWS_WITH(LoadCheckpoint(dueling, path), Catch::Contains("missing entry online.value"));
  std::remove(path.c_str());
  CHECK_THROWS(LoadCheckpoint(small, TempPath("no_such_checkpoint.pt")));
}

}  // namespace
}  // namespace fullcycle::agents
