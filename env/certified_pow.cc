// Certified vector pow: see certified_pow.h. The kernel evaluates x^y = exp(y log x) in
// double-double arithmetic (FMA products, exact two-sums, 16-entry tables), which a compiler
// vectorises, and decides from that estimate which double glibc's pow returns.
//
// Accuracy of the estimate D (for 2^-8 <= x <= 2^8, 1 <= y <= 8, so |y ln x| <= 44.4):
// - log x = e ln2 - log c + log1p(r) with r = m c - 1 exact, |r| <= 1/33. The table's log c is
//   within 2^-64 (certified_pow_test checks every entry against quad precision), the series'
//   truncation after r^12 below 2^-69, the rounding of its evaluation and of the low-part sum
//   below 2^-66: log x within 2^-63.4 absolute, so y log x within 2^-60.4 (y <= 8).
// - exp: y log x = k ln2 / 16 + r' with |r'| <= ln2 / 32 + 2^-13.5 (k rounds z_hi alone), the
//   reduction z_hi - k hi exact (fma, see below), the roundings of z_lo and z_lo - k lo below
//   2^-66; exp(r') by its series to r'^8 (truncation below 2^-68) within 2^-62.9; the table's
//   2^(j/16) within 2^-64; the final product's roundings within 2^-62.4.
// Together |D - x^y| <= 2^-59.8 x^y, at most 0.01 ULP of the result.
//
// glibc's pow (sysdeps/ieee754/dbl-64/e_pow.c) documents its error as ulperr_exp + |y ln x|
// relerr_log 2^53 ULP with ulperr_exp <= 0.511 ULP and relerr_log <= 1.5 2^-68 (the bounds
// without FMA, the larger ones): within 0.513 ULP here, and within 0.5112 ULP where |y ln x|
// <= 4.01 (where |z_hi| <= 4, z_hi the estimate of y log x below; IDM's powers are there, with
// |y ln x| <= 4.5 ln 2). Let c be the double nearest D. When c is no power of two (so both its
// neighbours are one ULP away) and |D - c| <= 0.46 ULP (0.475 ULP where |z_hi| <= 4), x^y is
// within 0.47 (0.484) ULP of c and every other double is over 0.53 (0.516) ULP from x^y, more
// than glibc's error: glibc returns c. About 92% of arguments pass (95% where |z_hi| <= 4); the
// others (and every argument outside the ranges above) are left NaN, for std::pow itself.
//
// All of it assumes round-to-nearest, the default mode, which nothing in this project changes.
#include "env/certified_pow.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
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
      // c near 1 / m for the mantissas m in [1 + j/16, 1 + (j+1)/16): r = m c - 1 stays within
      // 1/33. long double log and exp2 give them within 2^-64 (the test checks each entry).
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

constexpr int kLanes = 8;  // the widest vector (AVX-512: 8 doubles)
constexpr double kUndecided = std::numeric_limits<double>::quiet_NaN();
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

// s + e = a + b exactly (Knuth's two-sum: any magnitudes).
inline void TwoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double b_part = s - a;
  e = (a - (s - b_part)) + (b - b_part);
}

// The kernel: out[i] is glibc's pow(x[i], y[i]) or, where the estimate does not decide it, NaN.
// Branch-free (selects, no nested conditional expressions), so that GCC vectorises it; flattened
// into one function per instruction set below. (Not always_inline: built with a -march above
// x86-64-v3 it cannot inline into the v3 function, which then calls it: the binary needs that
// -march's CPU anyway.)
inline void Kernel(const double* __restrict x, const double* __restrict y, double* __restrict out,
                   int n) {
  const PowTables& t = detail::GetPowTables();
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1;  // ln 2 = hi + lo, hi with 42 bits: e hi exact
  constexpr double kLn2Lo = 0x1.ef35793c76730p-45;
  constexpr double kInvStep = 0x1.71547652b82fep+4;  // 16 / ln 2
  constexpr double kStepHi = 0x1.62e42fefa39efp-5;   // ln 2 / 16 = hi + lo
  constexpr double kStepLo = 0x1.abc9e3b39803fp-60;
  constexpr double kRoundShift = 0x1.8p52;  // adding it rounds to an integer in the low bits
  constexpr double kCertifiedUlps = 0.46;      // the window for |D - c|
  constexpr double kCertifiedUlpsNear = 0.475;  // the window where |z_hi| <= 4
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    const double yi = y[i];
    // log x: x = 2^e m, m in [1, 2); table row j from m's leading 4 fraction bits.
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(xi);
    const std::uint64_t j = (bits >> 48) & 15;
    const double m = std::bit_cast<double>((bits & kMantissaBits) | std::uint64_t{0x3ff} << 52);
    const double e =  // the biased exponent through a double's low bits, minus the bias
        std::bit_cast<double>((std::uint64_t{0x433} << 52) | (bits >> 52)) - (0x1p52 + 1023.0);
    const double c = t.inv_c[j];
    const double p_hi = m * c;  // m c = p_hi + p_lo exactly
    const double p_lo = std::fma(m, c, -p_hi);
    const double r = p_hi - 1.0;  // exact (Sterbenz), |r| <= 1/33
    const double r2_hi = r * r;
    const double r2_lo = std::fma(r, r, -r2_hi);
    // log1p(r) = r - r^2/2 + r^3 q(r).
    double q = kLog1pSeries[0];
#pragma GCC unroll 16
    for (int term = 1; term < kLog1pTerms; ++term) q = std::fma(q, r, kLog1pSeries[term]);
    double s1, e1, s2, e2, s3, e3;
    TwoSum(e * kLn2Hi, t.log_inv_c_hi[j], s1, e1);
    TwoSum(s1, r, s2, e2);
    TwoSum(s2, -0.5 * r2_hi, s3, e3);
    // log(p_hi + p_lo) = log p_hi + p_lo / p_hi up to 2^-106.
    const double log_lo =
        e1 + e2 + e3 + e * kLn2Lo + t.log_inv_c_lo[j] - 0.5 * r2_lo + p_lo / p_hi + r2_hi * r * q;
    // z = y log x = z_hi + z_lo.
    const double z_hi = yi * s3;
    const double z_lo = std::fma(yi, s3, -z_hi) + yi * log_lo;
    // z = k ln2/16 + r', k rounded to nearest. z_hi - k hi is exact: for k != 0, |z_hi| >= 2^-6
    // is a multiple of 2^-58, k hi of 2^-57, and the difference is below 2^-5.
    const double k_shifted = z_hi * kInvStep + kRoundShift;
    const double kd = k_shifted - kRoundShift;
    const auto k = static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(k_shifted) -
                                             std::bit_cast<std::uint64_t>(kRoundShift));
    double r_hi, r_lo;
    TwoSum(std::fma(-kd, kStepHi, z_hi), z_lo - kd * kStepLo, r_hi, r_lo);
    // exp(r') = 1 + r_hi + r_lo (1 + r_hi) + r_hi^2 w(r_hi).
    double w = kExpSeries[0];
#pragma GCC unroll 16
    for (int term = 1; term < kExpTerms; ++term) w = std::fma(w, r_hi, kExpSeries[term]);
    const double exp_hi = 1.0 + r_hi;
    const double exp_lo = (r_hi - (exp_hi - 1.0)) + r_lo * (1.0 + r_hi) + (r_hi * r_hi) * w;
    // x^y = 2^(k div 16) 2^((k mod 16)/16) exp(r').
    const std::uint64_t row = static_cast<std::uint64_t>(k) & 15;
    const double scale_hi = t.exp2_hi[row];
    const double scale_lo = t.exp2_lo[row];
    const double product_hi = scale_hi * exp_hi;
    const double product_lo = std::fma(scale_hi, exp_hi, -product_hi) + scale_hi * exp_lo +
                              scale_lo * exp_hi + scale_lo * exp_lo;
    const double nearest = product_hi + product_lo;               // c, in [0.978, 1.96]
    const double residual = product_lo - (nearest - product_hi);  // D - c, exactly
    const std::uint64_t nearest_bits = std::bit_cast<std::uint64_t>(nearest);
    const double ulp =
        std::bit_cast<double>((nearest_bits & kExponentBits) - (std::uint64_t{52} << 52));
    const bool in_range = (xi >= 0x1p-8) & (xi <= 0x1p8) & (yi >= 1.0) & (yi <= 8.0);
    const double window = std::fabs(z_hi) <= 4.0 ? kCertifiedUlpsNear : kCertifiedUlps;
    const bool decided =
        ((nearest_bits & kMantissaBits) != 0) & (std::fabs(residual) <= window * ulp);
    // The scaling by 2^(k div 16) is exact: the result is a normal double in [2^-65, 2^65].
    const double value =
        std::bit_cast<double>(nearest_bits + (static_cast<std::uint64_t>(k >> 4) << 52));
    const bool one = (xi == 1.0) & (yi == yi);  // pow(1, y) is 1 for every y but a NaN (Pow)
    const double certified = in_range & decided ? value : kUndecided;
    out[i] = one ? 1.0 : certified;
  }
}

[[gnu::target("arch=x86-64-v4"), gnu::flatten]] void KernelAvx512(const double* x, const double* y,
                                                                  double* out, int n) {
  Kernel(x, y, out, n);
}

[[gnu::target("arch=x86-64-v3"), gnu::flatten]] void KernelAvx2(const double* x, const double* y,
                                                                double* out, int n) {
  Kernel(x, y, out, n);
}

PowPath Checked(PowPath path) {
  if (!PowPathAvailable(path)) {
    throw std::invalid_argument(std::string("CertifiedPow: this CPU lacks the instructions of ") +
                                PowPathName(path));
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
    case PowPath::kAvx512:
      return __builtin_cpu_supports("x86-64-v4");
    case PowPath::kAvx2:
      return __builtin_cpu_supports("x86-64-v3");
    case PowPath::kAuto:
    case PowPath::kNone:
      return true;
  }
  return false;
}

int CertifiedPowSize(int n) { return (n + kLanes - 1) / kLanes * kLanes; }

void CertifiedPow(const double* x, const double* y, double* out, int n, PowPath path) {
  switch (Resolve(path)) {
    case PowPath::kAvx512:
      KernelAvx512(x, y, out, CertifiedPowSize(n));
      return;
    case PowPath::kAvx2:
      KernelAvx2(x, y, out, CertifiedPowSize(n));
      return;
    case PowPath::kAuto:
    case PowPath::kNone:
      break;
  }
  for (int i = 0; i < CertifiedPowSize(n); ++i) out[i] = kUndecided;
}

}  // namespace fullcycle::env
