// The small-batch products: one kernel source (small_gemm_kernel.inc) compiled for AVX-512,
// AVX2 and portable C++, the path picked at run time.
#include "agents/small_gemm.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#if defined(__x86_64__) && defined(__GNUC__)
#define FULLCYCLE_GEMM_X86 1
#include <immintrin.h>
#else
#define FULLCYCLE_GEMM_X86 0
#endif

namespace fullcycle::agents {
namespace {

// Portable: 16 lanes in an array, std::fma per lane (the hardware instruction where the target
// has one, glibc's exact fmaf otherwise).
namespace portable {

struct V {
  float lane[16];
};

inline V Zero() { return V{}; }
inline V Load(const float* p) {
  V v;
  std::copy_n(p, 16, v.lane);
  return v;
}
inline V LoadFirst(const float* p, int count) {
  V v{};
  std::copy_n(p, count, v.lane);
  return v;
}
inline void Store(float* p, const V& v) { std::copy_n(v.lane, 16, p); }
inline void StoreFirst(float* p, const V& v, int count) { std::copy_n(v.lane, count, p); }
inline V Fma(const V& a, const V& b, const V& c) {
  V out;
  for (int l = 0; l < 16; ++l) out.lane[l] = std::fma(a.lane[l], b.lane[l], c.lane[l]);
  return out;
}
inline V FmaScalar(float a, const V& b, const V& c) {
  V out;
  for (int l = 0; l < 16; ++l) out.lane[l] = std::fma(a, b.lane[l], c.lane[l]);
  return out;
}
inline V Add(const V& a, const V& b) {
  V out;
  for (int l = 0; l < 16; ++l) out.lane[l] = a.lane[l] + b.lane[l];
  return out;
}
inline float Sum(const V& v) {
  float s[16];
  std::copy_n(v.lane, 16, s);
  for (int width = 8; width >= 1; width /= 2) {
    for (int l = 0; l < width; ++l) s[l] = s[l] + s[l + width];
  }
  return s[0];
}

constexpr int kFwdRows = 1, kFwdCols = 1, kDxRows = 1, kDxAccumulators = 1, kDwRows = 1,
              kDwVecs = 1;

#include "agents/small_gemm_kernel.inc"

}  // namespace portable

#if FULLCYCLE_GEMM_X86
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx2,fma")
// GCC 12's own AVX-512 casts and extracts read an "undefined" vector (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace avx512 {

using V = __m512;

inline V Zero() { return _mm512_setzero_ps(); }
inline V Load(const float* p) { return _mm512_loadu_ps(p); }
inline __mmask16 FirstLanes(int count) { return static_cast<__mmask16>((1u << count) - 1u); }
inline V LoadFirst(const float* p, int count) {
  return _mm512_maskz_loadu_ps(FirstLanes(count), p);
}
inline void Store(float* p, V v) { _mm512_storeu_ps(p, v); }
inline void StoreFirst(float* p, V v, int count) { _mm512_mask_storeu_ps(p, FirstLanes(count), v); }
inline V Fma(V a, V b, V c) { return _mm512_fmadd_ps(a, b, c); }
inline V FmaScalar(float a, V b, V c) { return _mm512_fmadd_ps(_mm512_set1_ps(a), b, c); }
inline V Add(V a, V b) { return _mm512_add_ps(a, b); }

inline float Sum(V v) {
  const __m256 s8 = _mm256_add_ps(_mm512_castps512_ps256(v),
                                  _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1)));
  const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(s8), _mm256_extractf128_ps(s8, 1));
  const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
  return _mm_cvtss_f32(_mm_add_ss(s2, _mm_shuffle_ps(s2, s2, 1)));
}

constexpr int kFwdRows = 4, kFwdCols = 6, kDxRows = 12, kDxAccumulators = 24, kDwRows = 8,
              kDwVecs = 3;

#include "agents/small_gemm_kernel.inc"

}  // namespace avx512
#pragma GCC diagnostic pop
#pragma GCC pop_options

// AVX2 and FMA only: this path runs on CPUs without AVX-512, so it must not use its registers
// or instructions (scripts/check-isa.sh checks the object code).
#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {

// 16 lanes as two 8-lane halves: lo holds lanes 0-7.
struct V {
  __m256 lo;
  __m256 hi;
};

inline V Zero() { return {_mm256_setzero_ps(), _mm256_setzero_ps()}; }
inline V Load(const float* p) { return {_mm256_loadu_ps(p), _mm256_loadu_ps(p + 8)}; }
inline __m256i FirstLanes(int count) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}
inline V LoadFirst(const float* p, int count) {
  return {_mm256_maskload_ps(p, FirstLanes(count)),
          _mm256_maskload_ps(p + 8, FirstLanes(count - 8))};
}
inline void Store(float* p, const V& v) {
  _mm256_storeu_ps(p, v.lo);
  _mm256_storeu_ps(p + 8, v.hi);
}
inline void StoreFirst(float* p, const V& v, int count) {
  _mm256_maskstore_ps(p, FirstLanes(count), v.lo);
  _mm256_maskstore_ps(p + 8, FirstLanes(count - 8), v.hi);
}
inline V Fma(const V& a, const V& b, const V& c) {
  return {_mm256_fmadd_ps(a.lo, b.lo, c.lo), _mm256_fmadd_ps(a.hi, b.hi, c.hi)};
}
inline V FmaScalar(float a, const V& b, const V& c) {
  const __m256 s = _mm256_set1_ps(a);
  return {_mm256_fmadd_ps(s, b.lo, c.lo), _mm256_fmadd_ps(s, b.hi, c.hi)};
}
inline V Add(const V& a, const V& b) {
  return {_mm256_add_ps(a.lo, b.lo), _mm256_add_ps(a.hi, b.hi)};
}

inline float Sum(const V& v) {
  const __m256 s8 = _mm256_add_ps(v.lo, v.hi);
  const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(s8), _mm256_extractf128_ps(s8, 1));
  const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
  return _mm_cvtss_f32(_mm_add_ss(s2, _mm_shuffle_ps(s2, s2, 1)));
}

// Sized for AVX2's 16 registers (a V is two): 12 accumulators each.
constexpr int kFwdRows = 1, kFwdCols = 6, kDxRows = 6, kDxAccumulators = 6, kDwRows = 3,
              kDwVecs = 2;

#include "agents/small_gemm_kernel.inc"

}  // namespace avx2
#pragma GCC pop_options
#endif  // FULLCYCLE_GEMM_X86

GemmPath Checked(GemmPath path) {
  if (!GemmPathAvailable(path)) {
    throw std::invalid_argument(std::string("small GEMM: this CPU lacks the instructions of ") +
                                GemmPathName(path));
  }
  return path;
}

GemmPath AutoPath() {
  const char* chosen = std::getenv("FULLCYCLE_GEMM_KERNEL");
  if (chosen != nullptr && *chosen != '\0') {
    for (GemmPath path : {GemmPath::kAvx512, GemmPath::kAvx2, GemmPath::kPortable}) {
      if (std::string_view(chosen) == GemmPathName(path)) return Checked(path);
    }
    throw std::invalid_argument(
        std::string("FULLCYCLE_GEMM_KERNEL=") + chosen +
        ": expected avx512, avx2 or portable (or unset: the best available)");
  }
  return GemmPathAvailable(GemmPath::kAvx512) ? GemmPath::kAvx512
         : GemmPathAvailable(GemmPath::kAvx2) ? GemmPath::kAvx2
                                              : GemmPath::kPortable;
}

GemmPath Resolve(GemmPath path) {
  if (path != GemmPath::kAuto) return Checked(path);
  static const GemmPath selected = AutoPath();
  return selected;
}

}  // namespace

const char* GemmPathName(GemmPath path) {
  switch (path) {
    case GemmPath::kAuto:
      return "auto";
    case GemmPath::kAvx512:
      return "avx512";
    case GemmPath::kAvx2:
      return "avx2";
    case GemmPath::kPortable:
      return "portable";
  }
  return "?";
}

bool GemmPathAvailable(GemmPath path) {
  switch (path) {
    case GemmPath::kAvx512:
#if FULLCYCLE_GEMM_X86
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#else
      return false;
#endif
    case GemmPath::kAvx2:
#if FULLCYCLE_GEMM_X86
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
      return false;
#endif
    case GemmPath::kAuto:
    case GemmPath::kPortable:
      return true;
  }
  return false;
}

GemmPath ActiveGemmPath() { return Resolve(GemmPath::kAuto); }

GemmPath ResolveGemmPath(GemmPath path) { return Resolve(path); }

// One dispatch for every product: the path's function with the same arguments.
#if FULLCYCLE_GEMM_X86
#define FULLCYCLE_GEMM_DISPATCH(path, function, ...) \
  switch (Resolve(path)) {                           \
    case GemmPath::kAvx512:                          \
      return avx512::function(__VA_ARGS__);          \
    case GemmPath::kAvx2:                            \
      return avx2::function(__VA_ARGS__);            \
    default:                                         \
      return portable::function(__VA_ARGS__);        \
  }
#else
#define FULLCYCLE_GEMM_DISPATCH(path, function, ...) \
  (void)Resolve(path);                               \
  return portable::function(__VA_ARGS__);
#endif

void GemmForward(const float* x, std::int64_t m, std::int64_t k, const float* w, const float* bias,
                 std::int64_t n, float* y, GemmPath path) {
  FULLCYCLE_GEMM_DISPATCH(path, Forward, x, m, k, w, bias, n, y)
}

void GemmInputGrad(const float* dy, std::int64_t m, std::int64_t n, const float* w, std::int64_t k,
                   float* dx, bool accumulate, GemmPath path) {
  FULLCYCLE_GEMM_DISPATCH(path, InputGrad, dy, m, n, w, k, dx, accumulate)
}

void GemmWeightGrad(const float* dy, std::int64_t m, std::int64_t n, std::int64_t row0,
                    std::int64_t rows, const float* x, std::int64_t k, float* dw, GemmPath path) {
  FULLCYCLE_GEMM_DISPATCH(path, WeightGrad, dy, m, n, row0, rows, x, k, dw)
}

void BiasGrad(const float* dy, std::int64_t m, std::int64_t n, float* db) {
  std::copy_n(dy, n, db);
  for (std::int64_t i = 1; i < m; ++i) {
    for (std::int64_t j = 0; j < n; ++j) db[j] = db[j] + dy[i * n + j];
  }
}

}  // namespace fullcycle::agents
