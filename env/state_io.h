// The state that an unseeded Reset carries over from one episode to the next (random streams,
// run-wide values), as a flat list of 64-bit words: what a resumable checkpoint stores of the
// environment and its decorators, without the environment knowing the checkpoint's format.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "env/numpy_rng.h"

namespace fullcycle::env {

// A word list that does not match what reads it: wrong length or an out-of-range value.
class StateFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  void Put(std::uint64_t word) { words_.push_back(word); }
  void PutInt(std::int64_t value) { Put(static_cast<std::uint64_t>(value)); }
  void PutDouble(double value);  // the bits, so the value comes back exactly
  void PutRng(const NumpyRngState& state);

  const std::vector<std::uint64_t>& words() const { return words_; }

 private:
  std::vector<std::uint64_t> words_;
};

// Reads back what a StateWriter wrote, in the same order. Throws StateFormatError naming
// `what` when the list runs out; Finish() throws when words are left over.
class StateReader {
 public:
  StateReader(const std::vector<std::uint64_t>& words, std::string what)
      : words_(words), what_(std::move(what)) {}

  std::uint64_t Get();
  std::int64_t GetInt() { return static_cast<std::int64_t>(Get()); }
  // An integer that must lie in [low, high].
  std::int64_t GetInt(std::int64_t low, std::int64_t high);
  double GetDouble();
  bool GetBool() { return GetInt(0, 1) != 0; }
  NumpyRngState GetRng();
  void Finish() const;

 private:
  Uint128 GetUint128();

  const std::vector<std::uint64_t>& words_;
  std::string what_;
  std::size_t next_ = 0;
};

}  // namespace fullcycle::env
