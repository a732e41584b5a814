// glibc's pow for a batch of arguments without calling it: a vectorised double-double
// evaluation certifies, for most arguments, which double glibc's pow returns (IDM's free-road
// terms (v / v0)^delta, one per vehicle and frame, all known before any vehicle acts).
#pragma once

#include <cmath>

#include "env/math_util.h"

namespace fullcycle::env {

// The code paths of CertifiedPow (all give the same bits, or NaN where they do not decide).
enum class PowPath {
  kAuto,    // AutoPowPath()
  kAvx512,  // the kernel built for AVX-512 (8 lanes; run on x86-64-v4 CPUs)
  kAvx2,    // the same kernel built for AVX2 and FMA (4 lanes; x86-64-v3 CPUs)
  kNone,    // no kernel: every element undecided
};

// Whether this CPU has the instructions of `path` (kAuto and kNone: always). Builds other than
// GCC's for x86-64 have no kernels: there only kAuto and kNone are available.
bool PowPathAvailable(PowPath path);

// "auto", "avx512", "avx2" or "none".
const char* PowPathName(PowPath path);

// What kAuto means: the path named by the environment variable FULLCYCLE_POW_KERNEL (avx512,
// avx2 or none; for benchmarks, the results are the same) or, unset, the best this CPU runs:
// kAvx512, else kAvx2, else kNone. Throws std::invalid_argument for another value or a path the
// CPU lacks. CertifiedPow reads it once per process.
PowPath AutoPowPath();

// The elements CertifiedPow reads and writes for n arguments: n rounded up to whole vectors.
int CertifiedPowSize(int n);

// out[i] = std::pow(x[i], y[i]), bit for bit, where the kernel decides it (most arguments with
// 2^-8 <= x <= 2^8 and 1 <= y <= 8, and x == 1 with y no NaN), NaN where it does not (every
// argument on the none path): finish with PowFromCertified. x, y and out hold
// CertifiedPowSize(n) elements; those past n are read (any value) and out's overwritten. out may
// not overlap x or y. Throws std::invalid_argument for a path the CPU does not have.
void CertifiedPow(const double* x, const double* y, double* out, int n,
                  PowPath path = PowPath::kAuto);

// std::pow(x, y) given CertifiedPow's out for it (NaN means undecided: glibc's pow is called,
// and may itself return NaN).
inline double PowFromCertified(double certified, double x, double y) {
  return std::isnan(certified) ? Pow(x, y) : certified;
}

// out[i] = std::pow(x[i], 2.0), bit for bit, where Pow2's test decides it (most arguments with
// 2^-20 <= |x| < 2^20), NaN where it does not: finish with SquareFromCertified.
// The kernels apply Pow2's test to a vector at a time; the path without one calls Pow2 (which
// decides every element). Sizes and paths as for CertifiedPow.
void CertifiedSquares(const double* x, double* out, int n, PowPath path = PowPath::kAuto);

// std::pow(x, 2.0) given CertifiedSquares' out for it (NaN: glibc's pow is called).
inline double SquareFromCertified(double certified, double x) {
  return std::isnan(certified) ? CallLibm(LibmFunction::kPow, x, 2.0) : certified;
}

namespace detail {

// The kernel's tables, exposed for certified_pow_test (which checks them in quad precision).
struct PowTables {
  static constexpr int kSize = 16;
  double inv_c[kSize];         // c_j = 32 / (33 + 2 j) rounded, about 1 / (1 + (j + 1/2) / 16)
  double log_inv_c_hi[kSize];  // -log c_j = hi + lo
  double log_inv_c_lo[kSize];
  double exp2_hi[kSize];  // 2^(j / 16) = hi + lo
  double exp2_lo[kSize];
};
const PowTables& GetPowTables();

}  // namespace detail

}  // namespace fullcycle::env
