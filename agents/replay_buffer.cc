// Experience replay: preallocated ring buffer, uniform sampling without replacement.
#include "agents/replay_buffer.h"

#include <algorithm>
#include <stdexcept>

namespace fullcycle::agents {

ReplayBuffer::ReplayBuffer(std::int64_t capacity, std::int64_t obs_size, std::uint64_t seed)
    : capacity_(capacity), obs_size_(obs_size), rng_(seed) {
  if (capacity < 1) throw std::invalid_argument("ReplayBuffer: capacity must be >= 1");
  if (obs_size < 1) throw std::invalid_argument("ReplayBuffer: obs_size must be >= 1");
  const auto n = static_cast<std::size_t>(capacity);
  obs_.assign(n * static_cast<std::size_t>(obs_size), 0.0f);
  next_obs_.assign(n * static_cast<std::size_t>(obs_size), 0.0f);
  actions_.assign(n, 0);
  rewards_.assign(n, 0.0f);
  dones_.assign(n, 0.0f);
  slots_.reserve(n);
}

void ReplayBuffer::Add(const Transition& transition) {
  const std::int64_t slot = total_added_ % capacity_;
  const std::int64_t offset = slot * obs_size_;
  std::copy_n(transition.obs, obs_size_, obs_.data() + offset);
  std::copy_n(transition.next_obs, obs_size_, next_obs_.data() + offset);
  actions_[slot] = transition.action;
  rewards_[slot] = transition.reward;
  dones_[slot] = transition.done ? 1.0f : 0.0f;
  ++total_added_;
  size_ = std::min(size_ + 1, capacity_);
}

// Floyd: for j = n-k .. n-1 draw t in [0, j]; take t unless already taken, then take j.
// Every k-subset is equally likely; the linear membership scan is cheap for batch-sized k.
void ReplayBuffer::ChooseSlots(std::int64_t batch) {
  slots_.clear();
  for (std::int64_t j = size_ - batch; j < size_; ++j) {
    const std::int64_t t = rng_.Integers(j + 1);
    const bool taken = std::find(slots_.begin(), slots_.end(), t) != slots_.end();
    slots_.push_back(taken ? j : t);
  }
}

void ReplayBuffer::Sample(std::int64_t batch, const BatchOut& out) {
  if (batch < 1 || batch > size_) {
    throw std::logic_error("ReplayBuffer::Sample: batch must be in [1, size]");
  }
  ChooseSlots(batch);
  for (std::int64_t row = 0; row < batch; ++row) {
    const std::int64_t slot = slots_[row];
    std::copy_n(obs_.data() + slot * obs_size_, obs_size_, out.obs + row * obs_size_);
    std::copy_n(next_obs_.data() + slot * obs_size_, obs_size_, out.next_obs + row * obs_size_);
    out.actions[row] = actions_[slot];
    out.rewards[row] = rewards_[slot];
    out.dones[row] = dones_[slot];
  }
}

ReplayArrays ReplayBuffer::Storage() { return {obs_, next_obs_, actions_, rewards_, dones_}; }

ConstReplayArrays ReplayBuffer::Storage() const {
  return {obs_, next_obs_, actions_, rewards_, dones_};
}

void ReplayBuffer::RestoreCounters(std::int64_t total_added) {
  if (total_added < 0) throw std::invalid_argument("ReplayBuffer: total_added must be >= 0");
  total_added_ = total_added;
  size_ = std::min(total_added, capacity_);
}

}  // namespace fullcycle::agents
