// Certified vector pow (see certified_pow.h): x^y = exp(y log x) in double-double arithmetic on
// 8 (AVX-512) or 4 (AVX2) arguments at a time, within 0.01 ULP, which decides glibc's result
// where it lies close enough to a double (docs/simulator.md, "Why the shortcuts are exact": The
// certified pow kernel).
#include "env/certified_pow.h"

// The vector kernels need GCC on x86-64 (its target regions, vector types and intrinsics). Any
// other toolchain, or FULLCYCLE_FORCE_PORTABLE, builds only the `none` path (glibc's pow).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(FULLCYCLE_FORCE_PORTABLE)
#define FULLCYCLE_POW_KERNELS 1
#include <immintrin.h>
#else
#define FULLCYCLE_POW_KERNELS 0
#endif

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fullcycle::env {

namespace detail {

const PowTables& GetPowTables() {
  static const PowTables tables = [] {
    PowTables t{};
    for (int j = 0; j < PowTables::kSize; ++j) {
      // c near 1 / m for the mantissas m in [1 + j/16, 1 + (j+1)/16), so |m c - 1| <= 1/33;
      // long double log and exp2 give the entries within 2^-64 (the test checks each).
      t.inv_c[j] = 32.0 / (33 + 2 * j);
      const long double log_inv_c = -std::log(static_cast<long double>(t.inv_c[j]));
      t.log_inv_c_hi[j] = static_cast<double>(log_inv_c);
      t.log_inv_c_lo[j] = static_cast<double>(log_inv_c - t.log_inv_c_hi[j]);
      const long double exp2 = std::exp2(static_cast<long double>(j) / PowTables::kSize);
      t.exp2_hi[j] = static_cast<double>(exp2);
      t.exp2_lo[j] = static_cast<double>(exp2 - t.exp2_hi[j]);
    }
    return t;
  }();
  return tables;
}

}  // namespace detail

namespace {

using detail::PowTables;

constexpr double kUndecided = std::numeric_limits<double>::quiet_NaN();

#if FULLCYCLE_POW_KERNELS
constexpr std::uint64_t kMantissaBits = (std::uint64_t{1} << 52) - 1;
constexpr std::uint64_t kExponentBits = std::uint64_t{0x7ff} << 52;

// q(r) of log1p(r) = r - r^2/2 + r^3 q(r), highest power first: -1/12, 1/11, ..., 1/3.
constexpr int kLog1pTerms = 10;
constexpr double kLog1pSeries[kLog1pTerms] = {-1.0 / 12, 1.0 / 11, -1.0 / 10, 1.0 / 9,  -1.0 / 8,
                                              1.0 / 7,   -1.0 / 6, 1.0 / 5,   -1.0 / 4, 1.0 / 3};
// w(r) of exp(r) = 1 + r + r^2 w(r), highest power first: 1/8!, 1/7!, ..., 1/2!.
constexpr int kExpTerms = 7;
constexpr double kExpSeries[kExpTerms] = {1.0 / 40320, 1.0 / 5040, 1.0 / 720, 1.0 / 120,
                                          1.0 / 24,    1.0 / 6,    1.0 / 2};

// The kernel, once per instruction set: certified_pow_kernel.inc over each set's vectors (they
// differ in the table lookups: a permute on AVX-512, four loads on AVX2). Nothing with external
// linkage may be defined in these regions, no header first included there either: an inline
// function emitted there would carry AVX code, which the linker could pick for every caller.
#define FULLCYCLE_CERTIFIED_POW_KERNEL_REGION
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,avx512bw,avx2,fma")
namespace avx512 {

constexpr int kWidth = 8;
using Vec [[gnu::vector_size(64)]] = double;
using Bits [[gnu::vector_size(64)]] = std::uint64_t;
using Ints [[gnu::vector_size(64)]] = std::int64_t;

inline Vec Fma(Vec a, Vec b, Vec c) {
  return (Vec)_mm512_fmadd_pd((__m512d)a, (__m512d)b, (__m512d)c);
}

inline Vec Lookup(const double* table, Bits j) {
  return (Vec)_mm512_permutex2var_pd(_mm512_loadu_pd(table), (__m512i)j,
                                     _mm512_loadu_pd(table + 8));
}

#include "env/certified_pow_kernel.inc"

}  // namespace avx512
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {

constexpr int kWidth = 4;
using Vec [[gnu::vector_size(32)]] = double;
using Bits [[gnu::vector_size(32)]] = std::uint64_t;
using Ints [[gnu::vector_size(32)]] = std::int64_t;

inline Vec Fma(Vec a, Vec b, Vec c) {
  return (Vec)_mm256_fmadd_pd((__m256d)a, (__m256d)b, (__m256d)c);
}

inline Vec Lookup(const double* table, Bits j) {
  return Vec{table[j[0]], table[j[1]], table[j[2]], table[j[3]]};
}

#include "env/certified_pow_kernel.inc"

}  // namespace avx2
#pragma GCC pop_options
#undef FULLCYCLE_CERTIFIED_POW_KERNEL_REGION
#endif  // FULLCYCLE_POW_KERNELS

// CertifiedPowSize rounds to whole vectors of the widest kernel (AVX-512's 8 doubles, which
// every kernel's width divides), in every build: the same sizes with or without the kernels.
constexpr int kLanes = 8;
#if FULLCYCLE_POW_KERNELS
static_assert(kLanes == avx512::kWidth && kLanes % avx2::kWidth == 0);
#endif

PowPath Checked(PowPath path) {
  if (!PowPathAvailable(path)) {
    throw std::invalid_argument(
        std::string("CertifiedPow: ") + PowPathName(path) +
        (FULLCYCLE_POW_KERNELS ? ": this CPU lacks its instructions"
                               : ": not in this build (the kernels are built by GCC for x86-64)"));
  }
  return path;
}

PowPath Resolve(PowPath path) {
  if (path != PowPath::kAuto) return Checked(path);
  static const PowPath selected = AutoPowPath();
  return selected;
}

}  // namespace

const char* PowPathName(PowPath path) {
  switch (path) {
    case PowPath::kAuto:
      return "auto";
    case PowPath::kAvx512:
      return "avx512";
    case PowPath::kAvx2:
      return "avx2";
    case PowPath::kNone:
      return "none";
  }
  return "?";
}

PowPath AutoPowPath() {
  const char* chosen = std::getenv("FULLCYCLE_POW_KERNEL");
  if (chosen != nullptr && *chosen != '\0') {
    for (PowPath path : {PowPath::kAvx512, PowPath::kAvx2, PowPath::kNone}) {
      if (std::string_view(chosen) == PowPathName(path)) return Checked(path);
    }
    throw std::invalid_argument(std::string("FULLCYCLE_POW_KERNEL=") + chosen +
                                ": expected avx512, avx2 or none (or unset: the best available)");
  }
  return PowPathAvailable(PowPath::kAvx512) ? PowPath::kAvx512
         : PowPathAvailable(PowPath::kAvx2) ? PowPath::kAvx2
                                            : PowPath::kNone;
}

bool PowPathAvailable(PowPath path) {
  switch (path) {
#if FULLCYCLE_POW_KERNELS
    case PowPath::kAvx512:
      return __builtin_cpu_supports("x86-64-v4");
    case PowPath::kAvx2:
      return __builtin_cpu_supports("x86-64-v3");
#else
    case PowPath::kAvx512:
    case PowPath::kAvx2:
      return false;
#endif
    case PowPath::kAuto:
    case PowPath::kNone:
      return true;
  }
  return false;
}

int CertifiedPowSize(int n) { return (n + kLanes - 1) / kLanes * kLanes; }

// (x and y are read by the kernels only.)
void CertifiedPow([[maybe_unused]] const double* x, [[maybe_unused]] const double* y, double* out,
                  int n, PowPath path) {
  switch (Resolve(path)) {
#if FULLCYCLE_POW_KERNELS
    case PowPath::kAvx512:
      avx512::Kernel(x, y, out, CertifiedPowSize(n));
      return;
    case PowPath::kAvx2:
      avx2::Kernel(x, y, out, CertifiedPowSize(n));
      return;
#else
    case PowPath::kAvx512:  // unavailable: Resolve threw
    case PowPath::kAvx2:
#endif
    case PowPath::kAuto:
    case PowPath::kNone:
      break;
  }
  for (int i = 0; i < CertifiedPowSize(n); ++i) out[i] = kUndecided;
}

void CertifiedSquares(const double* x, double* out, int n, PowPath path) {
  switch (Resolve(path)) {
#if FULLCYCLE_POW_KERNELS
    case PowPath::kAvx512:
      avx512::SquareKernel(x, out, CertifiedPowSize(n));
      return;
    case PowPath::kAvx2:
      avx2::SquareKernel(x, out, CertifiedPowSize(n));
      return;
#else
    case PowPath::kAvx512:  // unavailable: Resolve threw
    case PowPath::kAvx2:
#endif
    case PowPath::kAuto:
    case PowPath::kNone:
      break;
  }
  for (int i = 0; i < n; ++i) out[i] = Pow2(x[i]);
  for (int i = n; i < CertifiedPowSize(n); ++i) out[i] = kUndecided;  // padding: no glibc calls
}

}  // namespace fullcycle::env
