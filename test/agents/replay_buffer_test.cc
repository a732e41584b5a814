// Replay buffer: ring overwrite, sampling without replacement, uniformity, determinism.
#include "agents/replay_buffer.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <set>
#include <stdexcept>
#include <vector>

namespace fullcycle::agents {
namespace {

constexpr std::int64_t kObs = 3;

// Adds transition number `i`: obs all i, next obs all i + 0.5, action i % 5, reward i, done i % 2.
void AddNumbered(ReplayBuffer& buffer, int i) {
  const std::vector<float> obs(kObs, static_cast<float>(i));
  const std::vector<float> next_obs(kObs, static_cast<float>(i) + 0.5f);
  buffer.Add({obs.data(), i % 5, static_cast<float>(i), next_obs.data(), i % 2 == 1});
}

struct Batch {
  explicit Batch(std::int64_t n)
      : obs(n * kObs), next_obs(n * kObs), actions(n), rewards(n), dones(n) {}
  BatchOut Out() {
    return {obs.data(), next_obs.data(), actions.data(), rewards.data(), dones.data()};
  }
  std::vector<float> obs, next_obs;
  std::vector<std::int64_t> actions;
  std::vector<float> rewards, dones;
};

TEST_CASE("the ring overwrites the oldest transition once full", "[replay]") {
  ReplayBuffer buffer(4, kObs, 1);
  for (int i = 0; i < 6; ++i) AddNumbered(buffer, i);
  CHECK(buffer.size() == 4);
  CHECK(buffer.total_added() == 6);
  Batch batch(4);
  buffer.Sample(4, batch.Out());
  std::multiset<float> rewards(batch.rewards.begin(), batch.rewards.end());
  CHECK(rewards == std::multiset<float>{2.0f, 3.0f, 4.0f, 5.0f});
  // Rows stay consistent: every field of a row comes from the same transition.
  for (std::int64_t row = 0; row < 4; ++row) {
    const float id = batch.rewards[row];
    CHECK(batch.obs[row * kObs + 2] == id);
    CHECK(batch.next_obs[row * kObs] == id + 0.5f);
    CHECK(batch.actions[row] == static_cast<std::int64_t>(id) % 5);
    CHECK(batch.dones[row] == (static_cast<int>(id) % 2 == 1 ? 1.0f : 0.0f));
  }
  // Slot = count % capacity: transitions 4 and 5 replaced 0 and 1.
  const auto& slots = buffer.last_slots();
  for (std::int64_t row = 0; row < 4; ++row) {
    CHECK(slots[row] == static_cast<std::int64_t>(batch.rewards[row]) % 4);
  }
}

TEST_CASE("sampling never repeats a transition within a batch", "[replay]") {
  ReplayBuffer buffer(50, kObs, 7);
  for (int i = 0; i < 30; ++i) AddNumbered(buffer, i);
  Batch batch(20);
  for (int draw = 0; draw < 200; ++draw) {
    buffer.Sample(20, batch.Out());
    const std::set<float> distinct(batch.rewards.begin(), batch.rewards.end());
    REQUIRE(distinct.size() == 20);
    REQUIRE(*distinct.rbegin() <= 29.0f);
  }
  CHECK_THROWS_AS(buffer.Sample(31, batch.Out()), std::logic_error);
}

TEST_CASE("sampling is uniform over the held transitions", "[replay]") {
  constexpr int kHeld = 10;
  constexpr int kDraws = 20000;
  ReplayBuffer buffer(kHeld, kObs, 3);
  for (int i = 0; i < kHeld; ++i) AddNumbered(buffer, i);
  Batch batch(3);
  std::vector<int> counts(kHeld, 0);
  for (int draw = 0; draw < kDraws; ++draw) {
    buffer.Sample(3, batch.Out());
    for (const float r : batch.rewards) ++counts[static_cast<int>(r)];
  }
  // Each transition is in a batch with probability 3/10: 6000 expected, sd ~ 65.
  for (const int count : counts) CHECK(std::abs(count - 6000) < 400);
}

TEST_CASE("the same seed draws the same batches, another seed others", "[replay][determinism]") {
  auto draw = [](std::uint64_t seed) {
    ReplayBuffer buffer(100, kObs, seed);
    for (int i = 0; i < 100; ++i) AddNumbered(buffer, i);
    std::vector<float> out;
    Batch batch(20);
    for (int k = 0; k < 5; ++k) {
      buffer.Sample(20, batch.Out());
      out.insert(out.end(), batch.rewards.begin(), batch.rewards.end());
    }
    return out;
  };
  CHECK(draw(11) == draw(11));
  CHECK(draw(11) != draw(12));
}

TEST_CASE("the buffer does not allocate after construction", "[replay]") {
  ReplayBuffer buffer(64, kObs, 5);
  for (int i = 0; i < 64; ++i) AddNumbered(buffer, i);
  Batch batch(32);
  buffer.Sample(32, batch.Out());
  const std::int64_t* slots = buffer.last_slots().data();
  for (int i = 0; i < 200; ++i) AddNumbered(buffer, i);
  buffer.Sample(32, batch.Out());
  CHECK(buffer.last_slots().data() == slots);
}

}  // namespace
}  // namespace fullcycle::agents
