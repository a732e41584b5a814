// Scalar helpers with highway-env / NumPy semantics (utils.lmap, not_zero, wrap_to_pi, np.clip),
// and trigonometry that skips the libm call where the result is exact (argument +-0).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace fullcycle::env {

inline constexpr double kPi = std::numbers::pi;

// np.clip(x, lo, hi) for finite values: min(max(x, lo), hi) with NumPy's comparison order.
inline double Clip(double x, double lo, double hi) {
  const double t = x > lo ? x : lo;
  return t < hi ? t : hi;
}

// Python's min(a, b) / max(a, b): the first argument wins ties.
inline double PyMin(double a, double b) { return b < a ? b : a; }
inline double PyMax(double a, double b) { return b > a ? b : a; }

// utils.lmap: y0 + (v - x0) * (y1 - y0) / (x1 - x0), evaluated left to right.
inline double Lmap(double v, double x0, double x1, double y0, double y1) {
  return y0 + ((v - x0) * (y1 - y0)) / (x1 - x0);
}

// utils.not_zero with eps = 0.01.
inline double NotZero(double x) {
  constexpr double kEps = 1e-2;
  if (std::fabs(x) > kEps) return x;
  return x >= 0 ? kEps : -kEps;
}

// Python float modulo: the result has the sign of the divisor, zero is +0 for b > 0.
inline double PyMod(double a, double b) {
  double m = std::fmod(a, b);
  if (m != 0.0) {
    if ((b < 0) != (m < 0)) m += b;
  } else {
    m = std::copysign(0.0, b);
  }
  return m;
}

// utils.wrap_to_pi: ((x + pi) mod 2 pi) - pi. When 0 < x + pi < 2 pi the modulo returns its
// argument exactly, so only other values need fmod.
inline double WrapToPi(double x) {
  const double shifted = x + kPi;
  if (shifted > 0.0 && shifted < 2.0 * kPi) return shifted - kPi;
  return PyMod(shifted, 2.0 * kPi) - kPi;
}

// Below these magnitudes x (cos: 1) is the correctly rounded value, and glibc returns it (its
// small-argument paths start there or above; math_util_test checks them). The distance to the
// neighbouring double on the side of the error is at least |x| 2^-53, so x is the rounding
// while the error is below |x| 2^-54: asin x differs from x by under |x|^3 / 6 < |x| 2^-52 / 6
// for |x| < 2^-26, sin x, tan x and atan x by under |x|^3 / 3 < |x| 2^-54 / 3 for |x| < 2^-27.
// And 1 - cos x < x^2 / 2 < 2^-55 is below half the gap under 1 (2^-54). (sin and cos share a
// bound so that the compiler can fuse a Sin and Cos of one angle into one sincos call.)
inline constexpr double kTinyAsin = 0x1p-26;
inline constexpr double kTinyAngle = 0x1p-27;

// The libm functions the simulator calls every frame, and a hook that sees every call. Only the
// build of env/ for fullcycle-libm-floor (FULLCYCLE_LIBM_TRACE defined, env_libm_trace) calls
// TraceLibm, which that tool defines; in every other build the hook compiles away.
enum class LibmFunction : std::uint8_t { kSin, kCos, kTan, kAtan, kAsin, kPow };
void TraceLibm(LibmFunction function, double x, double y);
#ifdef FULLCYCLE_LIBM_TRACE
inline constexpr bool kTraceLibm = true;
#else
inline constexpr bool kTraceLibm = false;
#endif

// The glibc call itself (y is pow's exponent).
inline double CallLibm(LibmFunction function, double x, double y = 0.0) {
  if constexpr (kTraceLibm) TraceLibm(function, x, y);
  switch (function) {
    case LibmFunction::kSin:
      return std::sin(x);
    case LibmFunction::kCos:
      return std::cos(x);
    case LibmFunction::kTan:
      return std::tan(x);
    case LibmFunction::kAtan:
      return std::atan(x);
    case LibmFunction::kAsin:
      return std::asin(x);
    case LibmFunction::kPow:
      return std::pow(x, y);
  }
  return x;
}

// libm functions with their exact value for tiny arguments (signed zero included) returned
// without the call. Headings decay towards zero after lane changes, so these are common.
inline double Sin(double x) {
  return std::fabs(x) < kTinyAngle ? x : CallLibm(LibmFunction::kSin, x);
}
inline double Cos(double x) {
  return std::fabs(x) < kTinyAngle ? 1.0 : CallLibm(LibmFunction::kCos, x);
}
inline double Tan(double x) {
  return std::fabs(x) < kTinyAngle ? x : CallLibm(LibmFunction::kTan, x);
}
inline double Atan(double x) {
  return std::fabs(x) < kTinyAngle ? x : CallLibm(LibmFunction::kAtan, x);
}
inline double Asin(double x) {
  return std::fabs(x) < kTinyAsin ? x : CallLibm(LibmFunction::kAsin, x);
}

namespace detail {

// Whether the exact square of x lies within 0.48 ULP of p = x * x, for p in [2^-40, 2^40] and no
// power of two (where the ULP changes), from integer arithmetic alone. x's 53-bit significand m
// squared is an integer of 106 bits (m >= 2^52.5) or 105, and p keeps its top 53 bits, rounded
// (without carrying into the next binade: p is no power of two). The 53 or 52 dropped bits are
// the low bits of m * m (wrapping), and as a fraction f of p's ULP they put the exact square
// f ULP above the double below it and 1 - f below the one above, one of which is p.
inline bool SquareNearRounding(double x) {
  constexpr std::uint64_t kMantissa = (std::uint64_t{1} << 52) - 1;
  const std::uint64_t m = (std::bit_cast<std::uint64_t>(x) & kMantissa) | (kMantissa + 1);
  constexpr std::uint64_t kWide = 0x16a09e667f3bcd;  // ceil(2^52.5): m * m >= 2^105 from here
  const std::uint64_t fraction = (m * m) << (m >= kWide ? 11 : 12);  // f 2^64
  constexpr std::uint64_t kBelow = 0x7ae147ae147ae000;               // <= 0.48 2^64
  constexpr std::uint64_t kAbove = 0x851eb851eb852000;               // >= 0.52 2^64
  return fraction <= kBelow || fraction >= kAbove;
}

}  // namespace detail

// glibc's pow(x, 2.0), bit for bit, mostly without calling it. x * x is the correctly rounded
// square. glibc's pow is within ulperr_exp + |y ln x| relerr_log 2^53 ULP of the exact value
// (its e_pow.c error analysis: ulperr_exp <= 0.511, relerr_log <= 1.5 2^-68, without FMA), so
// for 2^-20 <= |x| <= 2^20 (|2 ln x| <= 27.8) within 0.5123 ULP. Where the exact square lies
// within 0.48 ULP of x * x (and x * x is no power of two, where the ULP changes), every other
// double is over 0.52 ULP away and pow cannot return anything but x * x. Elsewhere (about one
// square in 25) pow itself is called. No FMA instruction is needed to tell (SquareNearRounding).
inline double Pow2(double x) {
  const double p = x * x;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(p);
  const int exponent = static_cast<int>((bits >> 52) & 0x7ff);
  constexpr std::uint64_t kMantissa = (std::uint64_t{1} << 52) - 1;
  // p within [2^-40, 2^40] (so |x| within [2^-20, 2^20]), not a power of two.
  constexpr int kBias = 1023;
  if (exponent < kBias - 40 || exponent > kBias + 40 || (bits & kMantissa) == 0) {
    return CallLibm(LibmFunction::kPow, x, 2.0);
  }
  if (detail::SquareNearRounding(x)) return p;
  return CallLibm(LibmFunction::kPow, x, 2.0);
}

// std::pow(x, y), without the call for x == 1 and a y that is no NaN: C's Annex F (and glibc)
// defines pow(+1, y) as 1 for every such y (and a quiet NaN y; glibc returns a quiet NaN for a
// signalling one, so NaNs go to the call). IDM's (v / v0)^delta hits it whenever a vehicle drives
// exactly at its target speed (traffic starts there and keeps it while nothing is ahead).
inline double Pow(double x, double y) {
  return x == 1.0 && y == y ? 1.0 : CallLibm(LibmFunction::kPow, x, y);
}

// sqrt(dx*dx + dy*dy): what np.linalg.norm gives for a 2-vector.
inline double Norm2(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

}  // namespace fullcycle::env
