// The register-resident FMA loop: independent accumulators hide the FMA latency on two pipes
// (16 of AVX-512's 32 registers; 12 of AVX2's 16, which also hold the two constants).
#include "apps/bench/fma_peak.h"

#include <algorithm>
#include <cstdint>
#include <ctime>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define FULLCYCLE_FMA_PEAK_X86 1
#endif

namespace fullcycle::apps {
namespace {

constexpr int kAccumulators = 16;
constexpr int kAvx2Accumulators = 12;
constexpr std::int64_t kIterations = 4'000'000;
constexpr int kRuns = 5;

[[maybe_unused]] double ThreadSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) * 1e-9;
}

#ifdef FULLCYCLE_FMA_PEAK_X86
// Returns a value that depends on every accumulator, so that no FMA is optimised away.
__attribute__((target("avx512f"))) float Avx512Loop(std::int64_t iterations) {
  __m512 acc[kAccumulators];
#pragma GCC unroll 16
  for (int j = 0; j < kAccumulators; ++j) acc[j] = _mm512_set1_ps(1e-3f * static_cast<float>(j));
  const __m512 scale = _mm512_set1_ps(0.999999f);
  const __m512 shift = _mm512_set1_ps(1e-7f);
  for (std::int64_t i = 0; i < iterations; ++i) {
#pragma GCC unroll 16
    for (int j = 0; j < kAccumulators; ++j) acc[j] = _mm512_fmadd_ps(acc[j], scale, shift);
  }
  __m512 sum = acc[0];
  for (int j = 1; j < kAccumulators; ++j) sum = _mm512_add_ps(sum, acc[j]);
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, sum);
  float total = 0.0f;
  for (float lane : lanes) total += lane;
  return total;
}

__attribute__((target("avx2,fma"))) float Avx2Loop(std::int64_t iterations) {
  __m256 acc[kAvx2Accumulators];
#pragma GCC unroll 12
  for (int j = 0; j < kAvx2Accumulators; ++j)
    acc[j] = _mm256_set1_ps(1e-3f * static_cast<float>(j));
  const __m256 scale = _mm256_set1_ps(0.999999f);
  const __m256 shift = _mm256_set1_ps(1e-7f);
  for (std::int64_t i = 0; i < iterations; ++i) {
#pragma GCC unroll 12
    for (int j = 0; j < kAvx2Accumulators; ++j) acc[j] = _mm256_fmadd_ps(acc[j], scale, shift);
  }
  __m256 sum = acc[0];
  for (int j = 1; j < kAvx2Accumulators; ++j) sum = _mm256_add_ps(sum, acc[j]);
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, sum);
  float total = 0.0f;
  for (float lane : lanes) total += lane;
  return total;
}

#endif  // FULLCYCLE_FMA_PEAK_X86

template <typename Loop>
double BestGflops(Loop loop, int lanes, int accumulators) {
  volatile float sink = 0.0f;
  double best = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    const double start = ThreadSeconds();
    sink = sink + loop(kIterations);
    const double seconds = ThreadSeconds() - start;
    const double flops = 2.0 * lanes * accumulators * static_cast<double>(kIterations);
    best = std::max(best, flops / seconds * 1e-9);
  }
  return best;
}

}  // namespace

FmaPeak MeasureFmaPeak(bool with_avx512) {
#ifdef FULLCYCLE_FMA_PEAK_X86
  __builtin_cpu_init();
  if (with_avx512 && __builtin_cpu_supports("avx512f")) {
    return {BestGflops(Avx512Loop, 16, kAccumulators), "avx512"};
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return {BestGflops(Avx2Loop, 8, kAvx2Accumulators), "avx2"};
  }
#else
  (void)with_avx512;
#endif
  return {0.0, "none"};
}

}  // namespace fullcycle::apps
