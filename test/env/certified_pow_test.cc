// The certified pow kernel: what it decides is glibc's pow bit for bit on every path, it
// decides most realistic arguments, and its tables are as accurate as its error bound assumes.
#include "env/certified_pow.h"

#include <quadmath.h>

#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include "env/numpy_rng.h"

namespace fullcycle::env {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// The path kAuto stands for (FULLCYCLE_POW_KERNEL may name kNone).
PowPath Resolved(PowPath path) { return path == PowPath::kAuto ? AutoPowPath() : path; }

struct Arguments {
  std::vector<double> x, y;
};

// Arguments like IDM's (speed ratios around 1, exponents in [3.5, 4.5]), the kernel's whole
// range and beyond it, and the special values.
Arguments SampleArguments(int count) {
  NumpyRng rng(7);
  Arguments a;
  for (int i = 0; i < count; ++i) {
    double x = rng.Uniform(0.0, 1.6);
    double y = rng.Uniform(3.5, 4.5);
    if (i % 3 == 1) x = std::ldexp(rng.Uniform(1.0, 2.0), static_cast<int>(rng.Integers(20)) - 10);
    if (i % 5 == 2) y = rng.Uniform(0.5, 9.0);
    if (i % 7 == 3) y = static_cast<double>(rng.Integers(10));
    a.x.push_back(x);
    a.y.push_back(y);
  }
  const double specials[] = {0.0,  -0.0,  1.0,  -1.0, 2.0,    0.5,       0x1p-8, 0x1p8,
                             kInf, -kInf, kNaN, -2.5, 1e-310, 0x1p-1074, 1e300,  1.0 + 0x1p-52};
  for (double x : specials) {
    for (double y : {1.0, 8.0, 3.7, 0.0, -2.0, 0.5, kNaN, kInf, 1e10, 4.0 + 0x1p-50}) {
      a.x.push_back(x);
      a.y.push_back(y);
    }
  }
  return a;
}

TEST_CASE("CertifiedPow decides only glibc's pow, on every path", "[pow]") {
  // This file is compiled with -fno-builtin-pow, so std::pow below is glibc's.
  const Arguments a = SampleArguments(1000000);
  const int n = static_cast<int>(a.x.size());
  const auto size = static_cast<std::size_t>(CertifiedPowSize(n));
  REQUIRE(size >= a.x.size());
  REQUIRE(size % 8 == 0);
  std::vector<double> x = a.x;
  std::vector<double> y = a.y;
  x.resize(size, kNaN);  // padding: any value
  y.resize(size, 2.0);
  for (PowPath path : {PowPath::kAuto, PowPath::kAvx512, PowPath::kAvx2, PowPath::kNone}) {
    if (!PowPathAvailable(path)) {
      CHECK_THROWS_AS(CertifiedPow(x.data(), y.data(), std::vector<double>(size).data(), n, path),
                      std::invalid_argument);
      continue;
    }
    CAPTURE(static_cast<int>(path));
    std::vector<double> out(size);
    CertifiedPow(x.data(), y.data(), out.data(), n, path);
    int wrong = 0;
    int decided = 0;
    int realistic = 0;
    int realistic_decided = 0;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double expected = std::pow(x[k], y[k]);
      if (Bits(PowFromCertified(out[k], x[k], y[k])) != Bits(expected)) ++wrong;
      if (!std::isnan(out[k])) {
        ++decided;
        if (Bits(out[k]) != Bits(expected)) ++wrong;
      }
      if (x[k] >= 0.5 && x[k] <= 1.5 && x[k] != 1.0 && y[k] >= 3.5 && y[k] <= 4.5) {
        ++realistic;
        realistic_decided += std::isnan(out[k]) ? 0 : 1;
      }
    }
    CHECK(wrong == 0);
    REQUIRE(realistic > 100000);
    if (Resolved(path) == PowPath::kNone) {
      CHECK(decided == 0);
    } else {
      // The certificate's 0.47 ULP window for these (|y ln x| <= 3.2) passes 94% of them in
      // theory (its 0.46 ULP window elsewhere 92%).
      CHECK(realistic_decided > 0.925 * realistic);
      CHECK(realistic_decided < 0.955 * realistic);
    }
  }
}

TEST_CASE("CertifiedPow decides pow(1, y) but for a NaN y, and a signalling NaN is not 1",
          "[pow]") {
  const double signalling = std::numeric_limits<double>::signaling_NaN();
  std::vector<double> y = {kInf, -kInf, 0.0, 1e300, -3.5, 4.2, 1e-300, -0.0, kNaN, signalling};
  const int n = static_cast<int>(y.size());
  y.resize(static_cast<std::size_t>(CertifiedPowSize(n)), 1.0);
  std::vector<double> x(y.size(), 1.0);
  std::vector<double> out(y.size());
  for (PowPath path : {PowPath::kAvx512, PowPath::kAvx2}) {
    if (!PowPathAvailable(path)) continue;
    CAPTURE(static_cast<int>(path));
    CertifiedPow(x.data(), y.data(), out.data(), n, path);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      CAPTURE(y[k]);
      CHECK(Bits(PowFromCertified(out[k], 1.0, y[k])) == Bits(std::pow(1.0, y[k])));
      CHECK(std::isnan(out[k]) == std::isnan(y[k]));  // decided exactly for the non-NaN y
    }
  }
  // glibc: a quiet NaN for a signalling one (which Pow's shortcut must therefore not take).
  CHECK(std::isnan(std::pow(1.0, signalling)));
  CHECK(Bits(Pow(1.0, signalling)) == Bits(std::pow(1.0, signalling)));
  CHECK(Pow(1.0, kNaN) == 1.0);
}

TEST_CASE("CertifiedSquares decides only glibc's pow(x, 2), as Pow2's test does, on every path",
          "[pow]") {
  NumpyRng rng(17);
  std::vector<double> x;
  for (int i = 0; i < 1000000; ++i) {
    const double magnitude = std::ldexp(1.0, static_cast<int>(rng.Integers(50)) - 25);
    x.push_back((rng.NextDouble() * 2 - 1) * magnitude);
  }
  // Powers of two, square roots of powers of two (where m * m crosses 2^105) and the ends of
  // the range, with their neighbours; the special values.
  for (int e = -45; e <= 45; ++e) {
    for (double edge : {std::ldexp(1.0, e), std::sqrt(std::ldexp(1.0, e))}) {
      double v = edge;
      for (int k = 0; k < 3; ++k) v = std::nextafter(v, 0.0);
      for (int k = 0; k < 7; ++k, v = std::nextafter(v, 2 * v)) {
        x.push_back(v);
        x.push_back(-v);
      }
    }
  }
  for (double v : {0.0, -0.0, kInf, -kInf, kNaN, -kNaN, 1e-310, 0x1p-1074, 1e200, 1.5, -3.0}) {
    x.push_back(v);
  }
  const int n = static_cast<int>(x.size());
  const auto size = static_cast<std::size_t>(CertifiedPowSize(n));
  x.resize(size, kNaN);  // padding: any value
  for (PowPath path : {PowPath::kAuto, PowPath::kAvx512, PowPath::kAvx2, PowPath::kNone}) {
    if (!PowPathAvailable(path)) {
      CHECK_THROWS_AS(CertifiedSquares(x.data(), std::vector<double>(size).data(), n, path),
                      std::invalid_argument);
      continue;
    }
    CAPTURE(static_cast<int>(path));
    std::vector<double> out(size);
    CertifiedSquares(x.data(), out.data(), n, path);
    int wrong = 0;
    int undecided = 0;
    int in_range = 0;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double expected = std::pow(x[k], 2.0);
      if (Bits(SquareFromCertified(out[k], x[k])) != Bits(expected)) ++wrong;
      if (!std::isnan(out[k]) && Bits(out[k]) != Bits(expected)) ++wrong;
      const double magnitude = std::fabs(x[k]);
      if (magnitude >= 0x1p-19 && magnitude < 0x1p19) {
        ++in_range;
        undecided += std::isnan(out[k]) ? 1 : 0;
      }
      // Outside Pow2's range, and for powers of two, the kernels leave glibc's pow to call.
      const double square = x[k] * x[k];
      const bool outside =
          !(square >= 0x1p-40 && square < 0x1p41) || std::ldexp(1.0, std::ilogb(square)) == square;
      if (Resolved(path) != PowPath::kNone && outside && !std::isnan(out[k])) ++wrong;
    }
    CHECK(wrong == 0);
    REQUIRE(in_range > 700000);
    if (Resolved(path) == PowPath::kNone) {
      CHECK(undecided == 0);  // Pow2 itself
    } else {
      // Pow2's window (squares within 0.02 ULP of a midpoint go to glibc): about 4%.
      CHECK(undecided > 0.035 * in_range);
      CHECK(undecided < 0.045 * in_range);
    }
  }
}

TEST_CASE("FULLCYCLE_POW_KERNEL selects the automatic path", "[pow]") {
  setenv("FULLCYCLE_POW_KERNEL", "none", 1);
  CHECK(AutoPowPath() == PowPath::kNone);
  setenv("FULLCYCLE_POW_KERNEL", "avx2", 1);
  if (PowPathAvailable(PowPath::kAvx2)) CHECK(AutoPowPath() == PowPath::kAvx2);
  setenv("FULLCYCLE_POW_KERNEL", "fast", 1);
  CHECK_THROWS_WITH(AutoPowPath(), Catch::Contains("expected avx512, avx2 or none"));
  unsetenv("FULLCYCLE_POW_KERNEL");
  const PowPath best = PowPathAvailable(PowPath::kAvx512) ? PowPath::kAvx512
                       : PowPathAvailable(PowPath::kAvx2) ? PowPath::kAvx2
                                                          : PowPath::kNone;
  CHECK(AutoPowPath() == best);
}

TEST_CASE("CertifiedPow's tables are within 2^-64 of log and exp2", "[pow]") {
  const detail::PowTables& t = detail::GetPowTables();
  for (int j = 0; j < detail::PowTables::kSize; ++j) {
    CAPTURE(j);
    const __float128 log_inv_c = -logq(static_cast<__float128>(t.inv_c[j]));
    const __float128 log_table =
        static_cast<__float128>(t.log_inv_c_hi[j]) + static_cast<__float128>(t.log_inv_c_lo[j]);
    CHECK(std::fabs(static_cast<double>(log_table - log_inv_c)) <= 0x1p-64);
    const __float128 exp2 = exp2q(static_cast<__float128>(j) / detail::PowTables::kSize);
    const __float128 exp2_table =
        static_cast<__float128>(t.exp2_hi[j]) + static_cast<__float128>(t.exp2_lo[j]);
    CHECK(std::fabs(static_cast<double>((exp2_table - exp2) / exp2)) <= 0x1p-64);
    // r = m c - 1 within 1/33 over the row's mantissas [1 + j/16, 1 + (j+1)/16).
    for (const double m : {1.0 + j / 16.0, 1.0 + (j + 1) / 16.0}) {
      CHECK(std::fabs(m * t.inv_c[j] - 1.0) <= 1.0 / 33 + 1e-15);
    }
  }
}

}  // namespace
}  // namespace fullcycle::env
