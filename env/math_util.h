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

// Below these magnitudes glibc returns x (cos: 1), the correctly rounded value (docs/simulator.md,
// "Why the shortcuts are exact": Tiny angles).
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

// From the tiny magnitudes up to this one glibc computes x + t (cos: 1 + t), t from a polynomial,
// rounded once; a short series for t gives the same double wherever CertainSum certifies it
// (docs/simulator.md, "Why the shortcuts are exact": Small angles).
inline constexpr double kSmallAngle = 0x1p-10;

// base + t rounded, into `sum`; whether glibc's base + t certainly rounds to it (Small angles).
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

// Pow2's test (CertifiedSquares applies it lane by lane): x * x is glibc's pow(x, 2.0) where its
// biased exponent is within these bounds (p in [2^-40, 2^41)), it is no power of two and
// SquareNearRounding holds.
inline constexpr std::uint64_t kSquareMinExponent = 1023 - 40;
inline constexpr std::uint64_t kSquareMaxExponent = 1023 + 40;
inline constexpr std::uint64_t kSignificandBits = (std::uint64_t{1} << 52) - 1;
// ceil(2^52.5): from here a 53-bit significand's square has 106 bits (m * m >= 2^105).
inline constexpr std::uint64_t kSquareWide = 0x16a09e667f3bcd;
inline constexpr std::uint64_t kSquareBelow = 0x7ae147ae147ae000;  // <= 0.48 2^64
inline constexpr std::uint64_t kSquareAbove = 0x851eb851eb852000;  // >= 0.52 2^64

// Whether the exact square of x lies within 0.48 ULP of p = x * x, for p in [2^-40, 2^41) and no
// power of two, from the low bits of the significand's integer square (docs/simulator.md, "Why the
// shortcuts are exact": glibc's pow(x, 2)).
inline bool SquareNearRounding(double x) {
  const std::uint64_t m =
      (std::bit_cast<std::uint64_t>(x) & kSignificandBits) | (kSignificandBits + 1);
  const std::uint64_t fraction = (m * m) << (m >= kSquareWide ? 11 : 12);  // f 2^64
  return fraction <= kSquareBelow || fraction >= kSquareAbove;
}

}  // namespace detail

// glibc's pow(x, 2.0), bit for bit: x * x where the exact square is within 0.48 ULP of it (then
// glibc's pow, within 0.5123 ULP, has no other double to return), else the call itself
// (docs/simulator.md, "Why the shortcuts are exact": glibc's pow(x, 2)).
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

// std::pow(x, y), without the call for x == 1 and a y that is no NaN (C's Annex F: pow(+1, y) is
// 1; glibc turns a signalling NaN y into a NaN, so NaNs go to the call). IDM hits it for every
// vehicle driving exactly at its target speed.
inline double Pow(double x, double y) {
  return x == 1.0 && y == y ? 1.0 : CallLibm(LibmFunction::kPow, x, y);
}

// sqrt(dx*dx + dy*dy): what np.linalg.norm gives for a 2-vector.
inline double Norm2(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

}  // namespace fullcycle::env
