// NumPy SeedSequence, PCG64 (XSL-RR 128/64) and the Generator draws used by highway-env.
#include "env/numpy_rng.h"

#include <stdexcept>

namespace fullcycle::env {
namespace {

// SeedSequence hash constants (NumPy bit_generator.pyx).
constexpr std::uint32_t kInitA = 0x43b0d7e5;
constexpr std::uint32_t kMultA = 0x931e8875;
constexpr std::uint32_t kInitB = 0x8b51f9dd;
constexpr std::uint32_t kMultB = 0x58f38ded;
constexpr std::uint32_t kMixMultL = 0xca01f9dd;
constexpr std::uint32_t kMixMultR = 0x4973f715;
constexpr int kXShift = 16;
constexpr int kPoolSize = 4;

// PCG64 multiplier 0x2360ED051FC65DA44385DF649FCCF645.
constexpr Uint128 kPcgMultiplier =
    (static_cast<Uint128>(0x2360ED051FC65DA4ULL) << 64) | 0x4385DF649FCCF645ULL;

class HashMix {
 public:
  std::uint32_t Hash(std::uint32_t value) {
    value ^= hash_const_;
    hash_const_ *= kMultA;
    value *= hash_const_;
    value ^= value >> kXShift;
    return value;
  }

 private:
  std::uint32_t hash_const_ = kInitA;
};

std::uint32_t Mix(std::uint32_t x, std::uint32_t y) {
  std::uint32_t result = kMixMultL * x - kMixMultR * y;
  result ^= result >> kXShift;
  return result;
}

}  // namespace

std::array<std::uint32_t, 8> SeedSequenceState(std::uint64_t entropy) {
  // Entropy as little-endian 32-bit words (at least one word, zero for entropy 0).
  std::uint32_t words[2] = {static_cast<std::uint32_t>(entropy),
                            static_cast<std::uint32_t>(entropy >> 32)};
  const int n_words = (entropy >> 32) != 0 ? 2 : 1;

  std::array<std::uint32_t, kPoolSize> pool{};
  HashMix hasher;
  for (int i = 0; i < kPoolSize; ++i) pool[i] = hasher.Hash(i < n_words ? words[i] : 0u);
  for (int i_src = 0; i_src < kPoolSize; ++i_src) {
    for (int i_dst = 0; i_dst < kPoolSize; ++i_dst) {
      if (i_src != i_dst) pool[i_dst] = Mix(pool[i_dst], hasher.Hash(pool[i_src]));
    }
  }
  // Entropy words beyond the pool size are mixed in too (never for a 64-bit seed).

  std::array<std::uint32_t, 8> state{};
  std::uint32_t hash_const = kInitB;
  for (int i = 0; i < 8; ++i) {
    std::uint32_t value = pool[i % kPoolSize];
    value ^= hash_const;
    hash_const *= kMultB;
    value *= hash_const;
    value ^= value >> kXShift;
    state[i] = value;
  }
  return state;
}

void NumpyRng::Seed(std::uint64_t seed) {
  const std::array<std::uint32_t, 8> words = SeedSequenceState(seed);
  std::uint64_t w[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = static_cast<std::uint64_t>(words[2 * i]) |
           (static_cast<std::uint64_t>(words[2 * i + 1]) << 32);
  }
  const Uint128 initstate = (static_cast<Uint128>(w[0]) << 64) | w[1];
  const Uint128 initseq = (static_cast<Uint128>(w[2]) << 64) | w[3];
  state_ = NumpyRngState{};
  state_.inc = (initseq << 1) | 1u;
  Step();
  state_.state += initstate;
  Step();
}

void NumpyRng::Step() { state_.state = state_.state * kPcgMultiplier + state_.inc; }

std::uint64_t NumpyRng::NextUint64() {
  Step();
  const auto hi = static_cast<std::uint64_t>(state_.state >> 64);
  const auto lo = static_cast<std::uint64_t>(state_.state);
  const unsigned rot = static_cast<unsigned>(state_.state >> 122);
  const std::uint64_t x = hi ^ lo;
  return (x >> rot) | (x << ((64u - rot) & 63u));
}

std::uint32_t NumpyRng::NextUint32() {
  if (state_.has_uint32) {
    state_.has_uint32 = false;
    return state_.uinteger;
  }
  const std::uint64_t next = NextUint64();
  state_.has_uint32 = true;
  state_.uinteger = static_cast<std::uint32_t>(next >> 32);
  return static_cast<std::uint32_t>(next);
}

double NumpyRng::NextDouble() {
  return static_cast<double>(NextUint64() >> 11) * (1.0 / 9007199254740992.0);
}

double NumpyRng::Uniform(double low, double high) { return low + (high - low) * NextDouble(); }

std::int64_t NumpyRng::Integers(std::int64_t n) {
  if (n < 1 || n > (std::int64_t{1} << 32)) throw std::invalid_argument("Integers: n out of range");
  if (n == 1) return 0;
  const std::uint64_t rng = static_cast<std::uint64_t>(n) - 1;
  if (rng == 0xFFFFFFFFULL) return NextUint32();
  const std::uint64_t rng_excl = rng + 1;
  std::uint64_t m = static_cast<std::uint64_t>(NextUint32()) * rng_excl;
  auto leftover = static_cast<std::uint32_t>(m);
  if (leftover < rng_excl) {
    const auto threshold = static_cast<std::uint32_t>((0xFFFFFFFFULL - rng) % rng_excl);
    while (leftover < threshold) {
      m = static_cast<std::uint64_t>(NextUint32()) * rng_excl;
      leftover = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::int64_t>(m >> 32);
}

std::string Uint128ToString(Uint128 value) {
  if (value == 0) return "0";
  std::string digits;
  while (value != 0) {
    digits.insert(digits.begin(), static_cast<char>('0' + static_cast<int>(value % 10)));
    value /= 10;
  }
  return digits;
}

Uint128 Uint128FromString(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("empty 128-bit integer");
  constexpr Uint128 kMax = ~Uint128{0};
  Uint128 value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') throw std::invalid_argument("not a decimal integer: " + text);
    const auto digit = static_cast<unsigned>(c - '0');
    if (value > (kMax - digit) / 10) throw std::invalid_argument("exceeds 128 bits: " + text);
    value = value * 10 + digit;
  }
  return value;
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;  // SplitMix64 increment
  std::uint64_t z = seed + kGolden * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace fullcycle::env
