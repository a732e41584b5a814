// Experience replay: a preallocated ring buffer of (s, a, r, s', done) with uniform sampling
// without replacement (the authors' `random.sample(memory, batch)`), from its own seeded stream.
#pragma once

#include <cstdint>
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
