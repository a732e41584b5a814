// highway-env / NumPy scalar semantics and the exactness of the libm shortcuts.
#include "env/math_util.h"

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "env/numpy_rng.h"
#include "env/road.h"

namespace fullcycle::env {
namespace {

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// glibc through pointers, so that no sin and cos pair is fused into a sincos call here.
double (*volatile sin_fn)(double) = std::sin;
double (*volatile cos_fn)(double) = std::cos;
double (*volatile tan_fn)(double) = std::tan;
double (*volatile atan_fn)(double) = std::atan;
double (*volatile asin_fn)(double) = std::asin;

TEST_CASE("Pow2 equals glibc pow(x, 2.0) bit for bit", "[math]") {
  // This file is compiled with -fno-builtin-pow, so std::pow below is glibc's.
  NumpyRng rng(42);
  int mismatches = 0;
  int pow_differs_from_square = 0;
  for (int i = 0; i < 2000000; ++i) {
    const double magnitude = std::ldexp(1.0, static_cast<int>(rng.Integers(80)) - 40);
    const double x = (rng.NextDouble() * 2 - 1) * magnitude;
    const double expected = std::pow(x, 2.0);
    if (Pow2(x) != expected) ++mismatches;
    if (x * x != expected) ++pow_differs_from_square;
  }
  CHECK(mismatches == 0);
  // The shortcut matters: plain x * x would be wrong somewhere in this sample.
  CHECK(pow_differs_from_square > 0);
  CHECK(Pow2(0.0) == 0.0);
  CHECK(Pow2(-3.0) == 9.0);
  CHECK(Pow2(1e200) == std::pow(1e200, 2.0));
}

TEST_CASE("Pow2's integer test of the square's rounding error equals the exact error's", "[math]") {
  // Reference: x^2 - p exactly from Dekker's product, against 0.48 of p's ULP.
  auto near_rounding = [](double x, double p) {
    constexpr double kSplit = 134217729.0;  // 2^27 + 1
    const double c = kSplit * x;
    const double hi = c - (c - x);
    const double lo = x - hi;
    const double error = ((hi * hi - p) + 2.0 * hi * lo) + lo * lo;
    const int exponent = std::ilogb(p);
    return std::fabs(error) <= std::ldexp(0.48, exponent - 52);
  };
  NumpyRng rng(7);
  int mismatches = 0;
  int near = 0;
  int wide = 0;
  int checked = 0;
  for (int i = 0; i < 4000000; ++i) {
    const double magnitude = std::ldexp(1.0, static_cast<int>(rng.Integers(40)) - 20);
    double x = (rng.NextDouble() * 2 - 1) * magnitude;
    // Every 8th x sits a few ULPs from a square root of a power of two, where m * m is just
    // below or above 2^105 and the number of dropped bits changes.
    if (i % 8 == 0) {
      x = std::sqrt(std::ldexp(1.0, static_cast<int>(rng.Integers(80)) - 40));
      for (int k = static_cast<int>(rng.Integers(7)) - 3; k != 0; k += k > 0 ? -1 : 1) {
        x = std::nextafter(x, k > 0 ? 2 * x : 0.0);
      }
    }
    const double p = x * x;
    const int exponent = std::ilogb(p);
    if (exponent < -40 || exponent > 40 || std::ldexp(1.0, exponent) == p) continue;
    ++checked;
    const bool reference = near_rounding(x, p);
    if (detail::SquareNearRounding(x) != reference) ++mismatches;
    near += reference;
    wide += std::ilogb(p) == 2 * std::ilogb(x) + 1;
  }
  CHECK(mismatches == 0);
  // Both outcomes and both widths of the significand's square occur.
  CHECK(near > checked / 2);
  CHECK(near < checked);
  CHECK(wide > checked / 4);
  CHECK(wide < checked * 3 / 4);
}

TEST_CASE("small angles: the series where certain, glibc elsewhere, equal glibc bit for bit",
          "[math]") {
  NumpyRng rng(11);
  constexpr int kSamples = 1000000;
  int mismatches = 0;
  int certain = 0;
  int uncertain = 0;
  double sum_value = 0.0;  // unused results of the certainty tests
  for (int i = 0; i < kSamples; ++i) {
    // Magnitudes uniform in log over [2^-27, 2^-10), and the doubles next to both ends.
    double x = std::exp2(rng.Uniform(-27.0, -10.0));
    if (i % 64 == 0) x = std::nextafter(kSmallAngle, 0.0);
    if (i % 64 == 1) x = kSmallAngle;
    if (i % 64 == 2) x = kTinyAngle;
    if (i % 64 == 3) x = std::nextafter(kTinyAsin, 1.0);
    if (rng.Integers(2) == 0) x = -x;
    double s = 0.0;
    double c = 0.0;
    SinCos(x, s, c);
    mismatches += !SameBits(Sin(x), sin_fn(x)) + !SameBits(s, sin_fn(x));
    mismatches += !SameBits(Cos(x), cos_fn(x)) + !SameBits(c, cos_fn(x));
    mismatches += !SameBits(Tan(x), tan_fn(x)) + !SameBits(Atan(x), atan_fn(x));
    mismatches += !SameBits(Asin(x), asin_fn(x));
    if (std::fabs(x) < kSmallAngle && std::fabs(x) >= kTinyAsin) {
      double value = 0.0;
      const bool series[] = {SinSeries(x, value), CosSeries(x, value), TanSeries(x, value),
                             AtanSeries(x, value), AsinSeries(x, value)};
      for (const bool is_certain : series) (is_certain ? certain : uncertain) += 1;
      sum_value += value;
    }
  }
  // Beyond the series, SinCos's sincos call gives sin's and cos's values too.
  for (int i = 0; i < 200000; ++i) {
    const double x = rng.Uniform(-4.0, 4.0);
    double s = 0.0;
    double c = 0.0;
    SinCos(x, s, c);
    mismatches += !SameBits(s, sin_fn(x)) + !SameBits(c, cos_fn(x));
  }
  CHECK(mismatches == 0);
  // The series decide nearly every call, and some are left to glibc.
  INFO("certain " << certain << ", uncertain " << uncertain << " (" << sum_value << ")");
  CHECK(uncertain > 0);
  CHECK(uncertain < certain / 1000);
}

TEST_CASE("small angles: sums that round to a power of two are certified and equal glibc",
          "[math]") {
  // Where the rounded sum is a power of two, the ULP below it is half the one above: the
  // certification must hold there too. Arguments around those whose exact value is 2^-k (sin and
  // atan from above, tan and asin from below: the inverse function's value at 2^-k, in long
  // double), and cos's 1.0 below 2^-26.5.
  struct Case {
    bool (*series)(double, double&);
    double (*volatile* glibc)(double);
    long double (*inverse)(long double);
  };
  const Case cases[] = {{SinSeries, &sin_fn, asinl},
                        {TanSeries, &tan_fn, atanl},
                        {AtanSeries, &atan_fn, tanl},
                        {AsinSeries, &asin_fn, sinl}};
  int mismatches = 0;
  int powers_of_two = 0;  // about one per function and k (none for atan: its steps skip 2^-k)
  for (const Case& c : cases) {
    for (int k = 11; k <= 25; ++k) {
      const double target = std::ldexp(1.0, -k);
      auto x = static_cast<double>(c.inverse(target));  // the function's value is ~target
      for (int step = 0; step < 64; ++step) x = std::nextafter(x, 0.0);
      for (int step = 0; step < 128; ++step, x = std::nextafter(x, 1.0)) {
        double value = 0.0;
        if (!c.series(x, value)) continue;
        mismatches += !SameBits(value, (*c.glibc)(x));
        powers_of_two += value == target;
      }
    }
  }
  CHECK(powers_of_two >= 40);
  int ones = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = std::exp2(-27.0 + 0.5 * i / 10000);
    double value = 0.0;
    if (!CosSeries(x, value)) continue;
    mismatches += !SameBits(value, cos_fn(x));
    ones += value == 1.0;
  }
  CHECK(mismatches == 0);
  CHECK(ones > 9900);
}

TEST_CASE("small angles: each series' t is within 0.45 2^-40 |t| of the exact one", "[math]") {
  // The certification's margin (2^-40 |t|) must cover the series' own error and glibc's (1.1 2^-46
  // at most): the truncated series against their Taylor terms to x^11 in long double (64-bit
  // significand; the terms omitted there are below 2^-70 |t| for |x| < 2^-10).
  using Term = double (*)(double);
  struct Case {
    const char* name;
    Term term;
    long double c[5];  // the Taylor coefficients of x^3 .. x^11 (cos: x^2 .. x^10)
    bool even;
  };
  const Case cases[] = {
      {"sin",
       detail::SinTerm,
       {-1.0L / 6, 1.0L / 120, -1.0L / 5040, 1.0L / 362880, -1.0L / 39916800},
       false},
      {"tan",
       detail::TanTerm,
       {1.0L / 3, 2.0L / 15, 17.0L / 315, 62.0L / 2835, 1382.0L / 155925},
       false},
      {"atan", detail::AtanTerm, {-1.0L / 3, 1.0L / 5, -1.0L / 7, 1.0L / 9, -1.0L / 11}, false},
      {"asin",
       detail::AsinTerm,
       {1.0L / 6, 3.0L / 40, 5.0L / 112, 35.0L / 1152, 63.0L / 2816},
       false},
      {"cos",
       detail::CosTerm,
       {-1.0L / 2, 1.0L / 24, -1.0L / 720, 1.0L / 40320, -1.0L / 3628800},
       true},
  };
  NumpyRng rng(23);
  for (const Case& c : cases) {
    double worst = 0.0;  // the largest |t - exact| / (2^-40 |exact|)
    for (int i = 0; i < 200000; ++i) {
      double x = std::exp2(rng.Uniform(-27.0, -10.0));
      if (i == 0) x = std::nextafter(kSmallAngle, 0.0);
      if (rng.Integers(2) == 0) x = -x;
      const long double lx = x;
      const long double x2 = lx * lx;
      long double exact = 0.0L;
      for (int k = 4; k >= 0; --k) exact = exact * x2 + c.c[k];
      exact *= c.even ? x2 : lx * x2;
      const long double error = std::fabs(static_cast<long double>(c.term(x)) - exact);
      worst = std::max(worst, static_cast<double>(error / (0x1p-40L * std::fabs(exact))));
    }
    INFO(c.name << ": worst error " << worst << " 2^-40 |t|");
    CHECK(worst < 0.45);
    CHECK(worst > 0.0);
  }
}

TEST_CASE("wrap_to_pi uses a floor modulo", "[math]") {
  CHECK(WrapToPi(0.0) == 0.0);
  CHECK(WrapToPi(-0.5) == -0.5);
  CHECK(WrapToPi(kPi) == -kPi);
  CHECK(WrapToPi(3 * kPi / 2) == Approx(-kPi / 2));
  CHECK(PyMod(-1.0, 3.0) == 2.0);
  CHECK(std::signbit(PyMod(-3.0, 3.0)) == false);
}

TEST_CASE("Python's float modulo by 1 without fmod equals the fmod one bit for bit", "[math]") {
  // Python's a % b written with fmod, as PyMod is for every other divisor.
  auto reference = [](double a, double b) {
    double m = std::fmod(a, b);
    if (m != 0.0) {
      if ((b < 0) != (m < 0)) m += b;
    } else {
      m = std::copysign(0.0, b);
    }
    return m;
  };
  NumpyRng rng(29);
  const double specials[] = {0.0,           -0.0,
                             1.0,           -1.0,
                             -3.0,          0.5,
                             -0.5,          0x1p52,
                             -0x1p52,       0x1p52 - 1,
                             -(0x1p52 - 1), 0x1.fffffffffffffp51,
                             1e300,         -std::numeric_limits<double>::denorm_min(),
                             std::nan("")};
  int mismatches = 0;
  for (const double a : specials) mismatches += !SameBits(PyMod(a, 1.0), reference(a, 1.0));
  for (int i = 0; i < 300000; ++i) {
    // Spawn timers ((x + y) pi), small and large magnitudes of both signs, and integers.
    double a = 0.0;
    switch (i % 4) {
      case 0:
        a = (rng.Uniform(0.0, 3000.0) + 4.0 * static_cast<double>(rng.Integers(6))) * kPi;
        break;
      case 1:
        a = rng.Uniform(-4.0, 4.0);
        break;
      case 2:
        a = std::ldexp(rng.Uniform(-1.0, 1.0), static_cast<int>(rng.Integers(70)) - 10);
        break;
      default:
        a = static_cast<double>(static_cast<std::int64_t>(rng.Integers(2001)) - 1000);
    }
    mismatches += !SameBits(PyMod(a, 1.0), reference(a, 1.0));
  }
  CHECK(mismatches == 0);
}

TEST_CASE("not_zero, clip, lmap and Python min/max", "[math]") {
  CHECK(NotZero(0.005) == 0.01);
  CHECK(NotZero(-0.005) == -0.01);
  CHECK(NotZero(0.0) == 0.01);
  CHECK(NotZero(2.0) == 2.0);
  CHECK(Clip(-0.0, -1.0, 1.0) == 0.0);
  CHECK(std::signbit(Clip(-0.0, -1.0, 1.0)));
  CHECK(Clip(5.0, -1.0, 1.0) == 1.0);
  CHECK(Lmap(26.0, 20.0, 32.0, 0.0, 1.0) == 0.5);
  CHECK(std::signbit(PyMax(-0.0, 0.0)));  // the first argument wins ties
}

TEST_CASE("glibc returns the argument (cos: 1) below the tiny-angle thresholds", "[math]") {
  // The shortcuts in math_util.h rely on this; checked on random magnitudes up to each
  // threshold and on the last million doubles below it.
  auto mismatch = [](double x) {
    int count = 0;
    if (std::fabs(x) < kTinyAsin) count += std::asin(x) != x;
    if (std::fabs(x) < kTinyAngle) {
      count += (std::sin(x) != x) + (std::tan(x) != x) + (std::atan(x) != x) + (std::cos(x) != 1.0);
    }
    return count;
  };
  NumpyRng rng(9);
  int mismatches = 0;
  for (int i = 0; i < 400000; ++i) {
    // Mostly the binades just under the thresholds, where the error terms are largest.
    const int exponent = i % 2 == 0 ? -1074 + static_cast<int>(rng.Integers(1074 - 26))
                                    : -32 + static_cast<int>(rng.Integers(6));
    double x = std::ldexp(1.0 + rng.NextDouble(), exponent);
    if (rng.Integers(2) == 1) x = -x;
    mismatches += mismatch(x);
    CHECK(Sin(x) == std::sin(x));
    CHECK(Asin(x) == std::asin(x));
  }
  for (const double threshold : {kTinyAsin, kTinyAngle}) {
    double x = std::nextafter(threshold, 0.0);
    for (int i = 0; i < 1000000; ++i, x = std::nextafter(x, 0.0)) {
      mismatches += mismatch(x) + mismatch(-x);
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("wrap_to_pi's shortcut equals the modulo form", "[math]") {
  NumpyRng rng(10);
  for (int i = 0; i < 100000; ++i) {
    const double x = (rng.NextDouble() * 2 - 1) * 10.0;
    const double shifted = x + kPi;
    CHECK(WrapToPi(x) == PyMod(shifted, 2.0 * kPi) - kPi);
  }
}

TEST_CASE("libm shortcuts keep the sign of zero", "[math]") {
  CHECK(std::signbit(Sin(-0.0)));
  CHECK(std::signbit(Atan(-0.0)));
  CHECK(Cos(-0.0) == 1.0);
  CHECK(Sin(0.3) == std::sin(0.3));
}

TEST_CASE("Pow skips only pow(1, y), which is exactly 1", "[math]") {
  NumpyRng rng(11);
  for (int i = 0; i < 100000; ++i) {
    const double y = (rng.NextDouble() * 2 - 1) * 100.0;
    CHECK(Pow(1.0, y) == std::pow(1.0, y));
    const double x = rng.NextDouble() * 2;
    CHECK(Pow(x, y) == std::pow(x, y));
  }
  CHECK(Pow(1.0, std::nan("")) == 1.0);
  CHECK(std::pow(1.0, std::nan("")) == 1.0);
}

TEST_CASE("BracketingLanes is floor(y / w) and its successor, clipped to the road", "[math]") {
  NumpyRng rng(12);
  auto expected = [](double y, int lanes_count) {
    const double below = std::floor(y / kLaneWidth);
    return LanePair{static_cast<int>(Clip(below, 0.0, lanes_count - 1.0)),
                    static_cast<int>(Clip(below + 1.0, 0.0, lanes_count - 1.0))};
  };
  for (int i = 0; i < 200000; ++i) {
    const int lanes_count = 1 + static_cast<int>(rng.Integers(8));
    double y = (rng.NextDouble() * 1.5 - 0.25) * kLaneWidth * lanes_count;
    if (i % 4 == 0) y = kLaneWidth * static_cast<double>(rng.Integers(10) - 1);  // centres
    if (i % 8 == 1) y = std::nextafter(y, 0.0);
    const LanePair got = Road::BracketingLanes(y, lanes_count);
    const LanePair want = expected(y, lanes_count);
    CHECK(got.first == want.first);
    CHECK(got.second == want.second);
  }
  CHECK(Road::BracketingLanes(std::nan(""), 4).first == 0);
  CHECK(Road::BracketingLanes(std::nan(""), 4).second == 0);
  CHECK(Road::BracketingLanes(1e300, 4).first == 3);
  CHECK(Road::BracketingLanes(-1e300, 4).second == 0);
  CHECK(Road::BracketingLanes(-0.0, 4).second == 1);
}

}  // namespace
}  // namespace fullcycle::env
