// Experience replay: a preallocated ring buffer of (s, a, r, s', done) with uniform sampling
// without replacement (the authors' `random.sample(memory, batch)`), from its own seeded stream.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "env/numpy_rng.h"

namespace fullcycle::agents {

// One transition; the observations are flattened row-major, obs_size floats each.
struct Transition {
  const float* obs = nullptr;
  std::int64_t action = 0;
  float reward = 0.0f;
  const float* next_obs = nullptr;
  bool done = false;  // the episode ended at this step (terminated or truncated)
};

// Where Sample writes a batch: caller-owned contiguous arrays of `batch` rows.
struct BatchOut {
  float* obs = nullptr;       // batch x obs_size
  float* next_obs = nullptr;  // batch x obs_size
  std::int64_t* actions = nullptr;
  float* rewards = nullptr;
  float* dones = nullptr;  // 1 for done, else 0
};

// The buffer's arrays, capacity rows each (rows [0, size()) are held), for checkpoints.
template <typename Float, typename Int>
struct ReplayArraysOf {
  std::span<Float> obs;       // capacity x obs_size
  std::span<Float> next_obs;  // capacity x obs_size
  std::span<Int> actions;
  std::span<Float> rewards;
  std::span<Float> dones;
};
using ReplayArrays = ReplayArraysOf<float, std::int64_t>;
using ConstReplayArrays = ReplayArraysOf<const float, const std::int64_t>;

class ReplayBuffer {
 public:
  // All storage is allocated here; Add and Sample never allocate.
  ReplayBuffer(std::int64_t capacity, std::int64_t obs_size, std::uint64_t seed);

  // Stores a transition, overwriting the oldest once full (slot = count % capacity).
  void Add(const Transition& transition);

  // Copies `batch` distinct held transitions, chosen uniformly (Robert Floyd's algorithm on
  // the held slots), into `out`. Requires 1 <= batch <= size().
  void Sample(std::int64_t batch, const BatchOut& out);

  std::int64_t size() const { return size_; }
  std::int64_t capacity() const { return capacity_; }
  std::int64_t obs_size() const { return obs_size_; }
  // Transitions added since construction (including overwritten ones).
  std::int64_t total_added() const { return total_added_; }
  // The storage slots chosen by the last Sample, in batch order.
  const std::vector<std::int64_t>& last_slots() const { return slots_; }

  ReplayArrays Storage();
  ConstReplayArrays Storage() const;
  // Sets the counters of a buffer whose Storage() was filled from a checkpoint that had added
  // `total_added` transitions (the held count follows). Throws std::invalid_argument if < 0.
  void RestoreCounters(std::int64_t total_added);

  const env::NumpyRng& rng() const { return rng_; }
  env::NumpyRng& rng() { return rng_; }

 private:
  void ChooseSlots(std::int64_t batch);

  std::int64_t capacity_;
  std::int64_t obs_size_;
  std::int64_t size_ = 0;
  std::int64_t total_added_ = 0;
  std::vector<float> obs_;       // capacity x obs_size
  std::vector<float> next_obs_;  // capacity x obs_size
  std::vector<std::int64_t> actions_;
  std::vector<float> rewards_;
  std::vector<float> dones_;
  std::vector<std::int64_t> slots_;  // scratch for Sample, reserved to capacity
  env::NumpyRng rng_;
};

}  // namespace fullcycle::agents
