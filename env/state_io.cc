// The carried-state word list.
#include "env/state_io.h"

#include <bit>

namespace fullcycle::env {

void StateWriter::PutDouble(double value) { Put(std::bit_cast<std::uint64_t>(value)); }

void StateWriter::PutRng(const NumpyRngState& state) {
  Put(static_cast<std::uint64_t>(state.state >> 64));
  Put(static_cast<std::uint64_t>(state.state));
  Put(static_cast<std::uint64_t>(state.inc >> 64));
  Put(static_cast<std::uint64_t>(state.inc));
  Put(state.has_uint32 ? 1 : 0);
  Put(state.uinteger);
}

std::uint64_t StateReader::Get() {
  if (next_ >= words_.size()) {
    throw StateFormatError(what_ + ": state ends after " + std::to_string(words_.size()) +
                           " words, more expected");
  }
  return words_[next_++];
}

std::int64_t StateReader::GetInt(std::int64_t low, std::int64_t high) {
  const std::int64_t value = GetInt();
  if (value < low || value > high) {
    throw StateFormatError(what_ + ": state word " + std::to_string(next_ - 1) + " is " +
                           std::to_string(value) + ", expected " + std::to_string(low) + ".." +
                           std::to_string(high));
  }
  return value;
}

Uint128 StateReader::GetUint128() {
  const Uint128 high = Get();  // two statements: the order of the reads matters
  return (high << 64) | Get();
}

double StateReader::GetDouble() { return std::bit_cast<double>(Get()); }

NumpyRngState StateReader::GetRng() {
  NumpyRngState state;
  state.state = GetUint128();
  state.inc = GetUint128();
  state.has_uint32 = GetBool();
  state.uinteger = static_cast<std::uint32_t>(GetInt(0, 0xFFFFFFFF));
  return state;
}

void StateReader::Finish() const {
  if (next_ != words_.size()) {
    throw StateFormatError(what_ + ": state has " + std::to_string(words_.size()) +
                           " words, expected " + std::to_string(next_));
  }
}

}  // namespace fullcycle::env
