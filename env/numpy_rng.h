// NumPy's default generator, bit for bit: SeedSequence -> PCG64 -> Generator.uniform/integers
// (NumPy 1.24 algorithms as described in highway/SPEC.md section 10).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace fullcycle::env {

__extension__ typedef unsigned __int128 Uint128;  // PCG64 state words

// NumPy SeedSequence(entropy).generate_state(n_words) for a non-negative integer entropy.
std::array<std::uint32_t, 8> SeedSequenceState(std::uint64_t entropy);

// The complete state of a NumPy Generator(PCG64): engine state plus the buffered 32-bit half.
struct NumpyRngState {
  Uint128 state = 0;
  Uint128 inc = 0;
  bool has_uint32 = false;
  std::uint32_t uinteger = 0;
  bool operator==(const NumpyRngState&) const = default;
};

// Generator(PCG64(SeedSequence(seed))) with the draws highway-env makes.
class NumpyRng {
 public:
  NumpyRng() { Seed(0); }
  explicit NumpyRng(std::uint64_t seed) { Seed(seed); }

  void Seed(std::uint64_t seed);

  std::uint64_t NextUint64();
  // 32-bit draw with NumPy's buffering: one 64-bit output serves two requests, low half first.
  std::uint32_t NextUint32();
  // Generator.random(): (u64 >> 11) * 2^-53.
  double NextDouble();
  // Generator.uniform(low, high).
  double Uniform(double low, double high);
  // Generator.integers(0, n) (and choice(n)) for 1 <= n <= 2^32: Lemire on 32-bit draws.
  std::int64_t Integers(std::int64_t n);

  const NumpyRngState& state() const { return state_; }
  void set_state(const NumpyRngState& state) { state_ = state; }

 private:
  void Step();
  NumpyRngState state_;
};

// A child seed for stream `stream` of a run seed (SplitMix64 finaliser of seed and stream),
// so that the env, init, replay, exploration and each attack draw from independent generators.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

// Decimal text of a 128-bit value (NumPy prints PCG64 words as Python ints).
std::string Uint128ToString(Uint128 value);
// Parses decimal text; throws std::invalid_argument on anything else.
Uint128 Uint128FromString(const std::string& text);

}  // namespace fullcycle::env
