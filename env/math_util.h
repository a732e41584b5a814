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

// Python float modulo: the result has the sign of the divisor, zero is +0 for b > 0. fmod(a, 1)
// is a's fractional part, a minus its truncation: exact, so without the call for |a| < 2^52 (the
// lane-change timers of every spawn; fmod's -0 for a negative integer a becomes +0 below anyway).
inline double PyMod(double a, double b) {
  double m = b == 1.0 && std::fabs(a) < 0x1p52
                 ? a - static_cast<double>(static_cast<std::int64_t>(a))
                 : std::fmod(a, b);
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
// bound, which SinCos tests once.)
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

// Small arguments, 2^-27 (asin: 2^-26) <= |x| < 2^-10. There glibc evaluates sin, tan, atan and
// asin as x + t and cos as 1 + t, t from a fixed polynomial in double precision (sin: its Taylor
// terms to x^11 for |x| < 0.126; tan for |x| <= 0.0608, atan for |x| < 1/16, asin for |x| < 1/8;
// cos: 1 - x^2 (1/2 - ...) from its table's entry for 0, which serves |x| < 2^-8), and rounds the
// sum once (glibc 2.36 source; below about 2^-26 its sin, tan and atan return x, which the sum
// then rounds to as well). Such a t is within a few units in its last place of the exact sin x - x
// (etc.), about 2^-51 |t| (asin's 1.1 2^-46: its leading coefficient is a fitted one, not 1/6; an
// independent review re-derived these bounds from glibc's formulas). Here t comes from the Taylor
// series to x^5 (cos: x^4), rounded within 2^-51 |t| and truncated within 3/7 x^4 |t| < 0.43
// 2^-40 |t| (atan's first omitted term, x^7 / 7, against its x^3 / 3; asin: 0.27 2^-40, tan: 0.17
// 2^-40, sin and cos below 2^-48): one term fewer than to x^7, to shorten the chain of dependent
// operations, as the 2^-40 margin allows (ours and glibc's errors add up to under 0.45 of it).
// Where base + t (1 - 2^-40) and base + t (1 + 2^-40) round to the same double, so does every
// sum in between, as rounding is monotonic: ours, the exact one and glibc's (CertainSum). About 1
// in 10,000 calls over this range fail that test (sin and asin; tan and atan 2) and go to glibc.
// (glibc's documented maximum errors, 0.501 to 0.513 ULP, do not give this bound by themselves:
// it is the structure of its evaluation.) math_util_test compares 4.5 million of them with glibc.
inline constexpr double kSmallAngle = 0x1p-10;

// base + t rounded, into `sum`; whether it is the double glibc's base + t rounds to (above).
// t (1 -+ 2^-40) rounded lie strictly on either side of t (their roundings are 2^-53 relative)
// and beyond the other two t's. Where the sum is a power of two, the test needs no special case.
[[gnu::always_inline]] inline bool CertainSum(double base, double t, double& sum) {
  constexpr double kWiden = 0x1p-40;
  const double low = base + t * (1 - kWiden);
  const double high = base + t * (1 + kWiden);
  sum = base + t;  // between the two (not `low`: one multiplication fewer on the chain)
  return low == high;
}

namespace detail {

// The t of the small-angle sums: x^3 (c3 + x^2 c5) of x + t for sin (x - x^3 / 6 + x^5 / 120),
// tan (x + x^3 / 3 + 2 x^5 / 15), atan (x - x^3 / 3 + x^5 / 5) and asin (x + x^3 / 6 +
// 3 x^5 / 40); x^2 (-1/2 + x^2 / 24) of 1 + t for cos.
[[gnu::always_inline]] inline double OddTerm(double x, double c3, double c5) {
  const double x2 = x * x;
  return (x * x2) * (c3 + x2 * c5);
}
[[gnu::always_inline]] inline double SinTerm(double x) { return OddTerm(x, -1.0 / 6, 1.0 / 120); }
[[gnu::always_inline]] inline double TanTerm(double x) { return OddTerm(x, 1.0 / 3, 2.0 / 15); }
[[gnu::always_inline]] inline double AtanTerm(double x) { return OddTerm(x, -1.0 / 3, 1.0 / 5); }
[[gnu::always_inline]] inline double AsinTerm(double x) { return OddTerm(x, 1.0 / 6, 3.0 / 40); }
[[gnu::always_inline]] inline double CosTerm(double x) {
  const double x2 = x * x;
  return x2 * (-1.0 / 2 + x2 * (1.0 / 24));
}

}  // namespace detail

// The small-angle sums, rounded, and whether CertainSum certifies them.
[[gnu::always_inline]] inline bool SinSeries(double x, double& value) {
  return CertainSum(x, detail::SinTerm(x), value);
}
[[gnu::always_inline]] inline bool TanSeries(double x, double& value) {
  return CertainSum(x, detail::TanTerm(x), value);
}
[[gnu::always_inline]] inline bool AtanSeries(double x, double& value) {
  return CertainSum(x, detail::AtanTerm(x), value);
}
[[gnu::always_inline]] inline bool AsinSeries(double x, double& value) {
  return CertainSum(x, detail::AsinTerm(x), value);
}
[[gnu::always_inline]] inline bool CosSeries(double x, double& value) {
  return CertainSum(1.0, detail::CosTerm(x), value);
}

namespace detail {

// A libm function with its exact value `tiny_value` for |x| below `tiny` returned without the
// call, and `Series`'s value where it is certain (small x); glibc's elsewhere.
template <bool (*Series)(double, double&)>
[[gnu::always_inline]] inline double WithShortcuts(double x, double tiny, double tiny_value,
                                                   LibmFunction function) {
  const double magnitude = std::fabs(x);
  if (magnitude < tiny) return tiny_value;
  double value;
  if (magnitude < kSmallAngle && Series(x, value)) return value;
  return CallLibm(function, x);
}

}  // namespace detail

// libm functions with their exact value for tiny arguments (signed zero included) returned
// without the call, and small ones computed where that is certain to give glibc's result.
// Headings decay towards zero after lane changes, so both are common.
inline double Sin(double x) {
  return detail::WithShortcuts<SinSeries>(x, kTinyAngle, x, LibmFunction::kSin);
}
inline double Cos(double x) {
  return detail::WithShortcuts<CosSeries>(x, kTinyAngle, 1.0, LibmFunction::kCos);
}
inline double Tan(double x) {
  return detail::WithShortcuts<TanSeries>(x, kTinyAngle, x, LibmFunction::kTan);
}
inline double Atan(double x) {
  return detail::WithShortcuts<AtanSeries>(x, kTinyAngle, x, LibmFunction::kAtan);
}
inline double Asin(double x) {
  return detail::WithShortcuts<AsinSeries>(x, kTinyAsin, x, LibmFunction::kAsin);
}

// Sin(x) and Cos(x), with one glibc sincos call where either needs glibc (its sine and cosine
// are those of sin and cos: the same code).
inline void SinCos(double x, double& sin_x, double& cos_x) {
  const double magnitude = std::fabs(x);
  if (magnitude < kTinyAngle) {
    sin_x = x;
    cos_x = 1.0;
    return;
  }
  if (magnitude < kSmallAngle) {
    const bool sin_certain = SinSeries(x, sin_x);
    const bool cos_certain = CosSeries(x, cos_x);
    if (sin_certain && cos_certain) return;
  }
  if constexpr (kTraceLibm) {
    TraceLibm(LibmFunction::kSin, x, 0.0);
    TraceLibm(LibmFunction::kCos, x, 0.0);
  }
  ::sincos(x, &sin_x, &cos_x);
}

namespace detail {

// Pow2's test (and CertifiedSquares' vector one, which applies it lane by lane): x * x is
// glibc's pow(x, 2.0) where its biased exponent is within these bounds (p in [2^-40, 2^41)), its
// stored significand bits are not all zero (no power of two), and SquareNearRounding holds.
inline constexpr std::uint64_t kSquareMinExponent = 1023 - 40;
inline constexpr std::uint64_t kSquareMaxExponent = 1023 + 40;
inline constexpr std::uint64_t kSignificandBits = (std::uint64_t{1} << 52) - 1;
// ceil(2^52.5): from here a 53-bit significand's square has 106 bits (m * m >= 2^105).
inline constexpr std::uint64_t kSquareWide = 0x16a09e667f3bcd;
inline constexpr std::uint64_t kSquareBelow = 0x7ae147ae147ae000;  // <= 0.48 2^64
inline constexpr std::uint64_t kSquareAbove = 0x851eb851eb852000;  // >= 0.52 2^64

// Whether the exact square of x lies within 0.48 ULP of p = x * x, for p in [2^-40, 2^41) and no
// power of two (where the ULP changes), from integer arithmetic alone. x's 53-bit significand m
// squared is an integer of 106 bits (m >= 2^52.5) or 105, and p keeps its top 53 bits, rounded
// (without carrying into the next binade: p is no power of two). The 53 or 52 dropped bits are
// the low bits of m * m (wrapping), and as a fraction f of p's ULP they put the exact square
// f ULP above the double below it and 1 - f below the one above, one of which is p.
inline bool SquareNearRounding(double x) {
  const std::uint64_t m =
      (std::bit_cast<std::uint64_t>(x) & kSignificandBits) | (kSignificandBits + 1);
  const std::uint64_t fraction = (m * m) << (m >= kSquareWide ? 11 : 12);  // f 2^64
  return fraction <= kSquareBelow || fraction >= kSquareAbove;
}

}  // namespace detail

// glibc's pow(x, 2.0), bit for bit, mostly without calling it. x * x is the correctly rounded
// square. glibc's pow is within ulperr_exp + |y ln x| relerr_log 2^53 ULP of the exact value
// (its e_pow.c error analysis: ulperr_exp <= 0.511, relerr_log <= 1.5 2^-68, without FMA), so
// for 2^-20 <= |x| < 2^20.5 (|2 ln x| < 28.4) within 0.5123 ULP. Where the exact square lies
// within 0.48 ULP of x * x (and x * x is no power of two, where the ULP changes), every other
// double is over 0.52 ULP away and pow cannot return anything but x * x. Elsewhere (about one
// square in 25) pow itself is called. No FMA instruction is needed to tell (SquareNearRounding).
inline double Pow2(double x) {
  const double p = x * x;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(p);
  const std::uint64_t exponent = (bits >> 52) & 0x7ff;
  if (exponent < detail::kSquareMinExponent || exponent > detail::kSquareMaxExponent ||
      (bits & detail::kSignificandBits) == 0) {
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
