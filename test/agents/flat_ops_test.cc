// Fused flat passes: Adam against a double-precision reference and across kernel paths, its
// divide-free quotient against the divide, soft update, squared norm.
#include "agents/flat_ops.h"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace fullcycle::agents {
namespace {

std::vector<GemmPath> AvailablePaths() {
  std::vector<GemmPath> paths;
  for (GemmPath p : {GemmPath::kPortable, GemmPath::kAvx2, GemmPath::kAvx512}) {
    if (GemmPathAvailable(p)) paths.push_back(p);
  }
  return paths;
}

TEST_CASE("FusedAdamStep follows Adam with bias corrections", "[flat_ops]") {
  constexpr std::int64_t kN = 1037;  // not a multiple of the vector width
  constexpr double kLr = 1e-3, kB1 = 0.9, kB2 = 0.999, kEps = 1e-8;
  std::vector<float> p(kN), m(kN, 0.0f), v(kN, 0.0f), g(kN);
  std::vector<double> rp(kN), rm(kN, 0.0), rv(kN, 0.0);
  for (std::int64_t i = 0; i < kN; ++i) {
    p[i] = static_cast<float>(std::sin(0.1 * static_cast<double>(i)));
    rp[i] = p[i];
  }
  for (std::int64_t step = 1; step <= 5; ++step) {
    double expected_norm = 0.0;
    for (std::int64_t i = 0; i < kN; ++i) {
      g[i] = static_cast<float>(std::cos(0.37 * static_cast<double>(i * step)) * 1e-2);
      expected_norm += static_cast<double>(g[i]) * g[i];
    }
    const double norm = FusedAdamStep(MakeAdamStepScalars(kLr, kB1, kB2, kEps, step, 1.0f), kN,
                                      p.data(), g.data(), m.data(), v.data());
    CHECK(norm == Approx(expected_norm).epsilon(1e-6));
    const double bc1 = 1.0 - std::pow(kB1, step), bc2 = 1.0 - std::pow(kB2, step);
    for (std::int64_t i = 0; i < kN; ++i) {
      rm[i] = kB1 * rm[i] + (1.0 - kB1) * g[i];
      rv[i] = kB2 * rv[i] + (1.0 - kB2) * g[i] * g[i];
      rp[i] -= kLr / bc1 * rm[i] / (std::sqrt(rv[i]) / std::sqrt(bc2) + kEps);
    }
  }
  for (std::int64_t i = 0; i < kN; ++i) REQUIRE(p[i] == Approx(rp[i]).margin(1e-6));
}

TEST_CASE("FusedAdamStep applies the clipping scale to the gradient", "[flat_ops]") {
  std::vector<float> p1 = {1.0f, -2.0f}, m1(2, 0.0f), v1(2, 0.0f), g1 = {0.5f, -4.0f};
  std::vector<float> p2 = p1, m2(2, 0.0f), v2(2, 0.0f), g2 = {0.25f, -2.0f};
  (void)FusedAdamStep(MakeAdamStepScalars(0.1, 0.9, 0.999, 1e-8, 1, 0.5f), 2, p1.data(), g1.data(),
                      m1.data(), v1.data());
  (void)FusedAdamStep(MakeAdamStepScalars(0.1, 0.9, 0.999, 1e-8, 1, 1.0f), 2, p2.data(), g2.data(),
                      m2.data(), v2.data());
  CHECK(p1 == p2);
  CHECK(m1 == m2);
  CHECK(v1 == v2);
}

TEST_CASE("FusedAdamStep gives the same bits on every kernel path", "[flat_ops]") {
  constexpr std::int64_t kN = 4099;
  std::vector<float> p0(kN), g(kN);
  for (std::int64_t i = 0; i < kN; ++i)
    p0[i] = static_cast<float>(std::sin(0.3 * static_cast<double>(i)));
  std::vector<std::vector<float>> results;
  for (const GemmPath path : AvailablePaths()) {
    std::vector<float> p = p0, m(kN, 0.0f), v(kN, 0.0f);
    for (std::int64_t step = 1; step <= 20; ++step) {
      for (std::int64_t i = 0; i < kN; ++i) {
        const auto t = static_cast<double>(i);
        g[i] = static_cast<float>(std::cos(0.71 * t + static_cast<double>(step)) *
                                  std::pow(10.0, static_cast<double>(i % 13) - 9.0));
      }
      g[17] = 0.0f;
      g[99] = 1e30f;  // v overflows to inf: the step of that parameter is 0, as with a divide
      (void)FusedAdamStep(MakeAdamStepScalars(3e-4, 0.9, 0.999, 1e-8, step, 0.75f), kN, p.data(),
                          g.data(), m.data(), v.data(), path);
    }
    CHECK(std::isinf(v[99]));
    CHECK(p[99] == p0[99]);
    p.insert(p.end(), m.begin(), m.end());
    p.insert(p.end(), v.begin(), v.end());
    results.push_back(p);
  }
  for (const auto& r : results) CHECK(r == results.front());  // bit for bit (no NaN inside)
}

#if defined(__x86_64__)
TEST_CASE("FusedAdamStep flushes subnormals and restores the caller's mode", "[flat_ops]") {
  const float tiny = std::numeric_limits<float>::denorm_min();
  const float small = std::numeric_limits<float>::min() / 4.0f;  // subnormal
  for (const GemmPath path : AvailablePaths()) {
    // A moment at the smallest subnormal is a fixed point of RN(m b1) without the flush; a
    // subnormal gradient is read as 0.
    std::vector<float> p = {0.5f, -0.25f, 1.0f}, m = {tiny, -tiny, 0.0f}, v = {0.0f, small, small};
    const std::vector<float> g = {0.0f, 0.0f, small};
    const double norm = FusedAdamStep(MakeAdamStepScalars(5e-4, 0.9, 0.999, 1e-8, 7, 1.0f), 3,
                                      p.data(), g.data(), m.data(), v.data(), path);
    CHECK(norm == 0.0);
    CHECK(m == std::vector<float>{0.0f, 0.0f, 0.0f});
    CHECK(v == std::vector<float>{0.0f, 0.0f, 0.0f});
    CHECK(p == std::vector<float>{0.5f, -0.25f, 1.0f});
  }
  volatile float x = small;  // the caller's arithmetic keeps its subnormals
  CHECK(x * 0.5f == small / 2.0f);
  CHECK(x * 0.5f != 0.0f);
}
#endif

// The quotient sqrt(v) / sqrt(1 - beta2^step) that Adam computes without a divide on the FMA
// paths: every significand of x in [1, 2) for the divisors of early, middle and late steps of
// two beta2 values and for arbitrary divisors <= 1 (correct rounding depends on the significands
// only).
TEST_CASE("Adam's divide-free quotient is the correctly rounded one", "[flat_ops]") {
  std::vector<float> x(std::size_t{1} << 23), out(x.size());
  for (std::uint32_t i = 0; i < x.size(); ++i) x[i] = std::bit_cast<float>(0x3f800000u | i);
  std::vector<AdamStepScalars> divisors;
  for (const std::int64_t step : {1, 2, 3, 10, 100, 1000, 4000, 12000}) {
    divisors.push_back(MakeAdamStepScalars(1e-3, 0.9, 0.999, 1e-8, step, 1.0f));
  }
  for (const std::int64_t step : {1, 5, 60}) {
    divisors.push_back(MakeAdamStepScalars(1e-3, 0.9, 0.99, 1e-8, step, 1.0f));
  }
  // Any significand of c in (0, 1], the range of sqrt(1 - beta2^step).
  for (const float c : {0.99999994f, 0.50000006f, 0.75f, 0.61728394f, 0.0316f, 1.0f}) {
    AdamStepScalars s;
    s.sqrt_bias_correction2 = c;
    s.inv_sqrt_bias_correction2 = 1.0f / c;
    divisors.push_back(s);
  }
  for (const GemmPath path : AvailablePaths()) {
    for (const AdamStepScalars& s : divisors) {
      DivideBySqrtBiasCorrection(s, static_cast<std::int64_t>(x.size()), x.data(), out.data(),
                                 path);
      std::int64_t wrong = 0;
      for (std::size_t i = 0; i < x.size(); ++i) wrong += out[i] != x[i] / s.sqrt_bias_correction2;
      INFO("path " << GemmPathName(path) << ", divisor " << s.sqrt_bias_correction2);
      CHECK(wrong == 0);
    }
    const float special[] = {0.0f, std::numeric_limits<float>::infinity(), 3.0e-23f, 1.8e19f};
    float quotient[4];
    DivideBySqrtBiasCorrection(divisors[0], 4, special, quotient, path);
    for (int i = 0; i < 4; ++i)
      CHECK(quotient[i] == special[i] / divisors[0].sqrt_bias_correction2);
  }
}

TEST_CASE("SoftUpdate is the Polyak average and SquaredNorm sums squares", "[flat_ops]") {
  const std::vector<float> online = {1.0f, 2.0f, -3.0f};
  std::vector<float> target = {0.0f, 2.0f, 1.0f};
  SoftUpdate(0.25, 3, online.data(), target.data());
  CHECK(target[0] == 0.25f);
  CHECK(target[1] == 2.0f);
  CHECK(target[2] == 0.25f * -3.0f + 0.75f * 1.0f);
  SoftUpdate(1.0, 3, online.data(), target.data());
  CHECK(target == online);
  std::vector<float> x(3001, 0.5f);
  CHECK(SquaredNorm(3001, x.data()) == Approx(3001 * 0.25).epsilon(1e-12));
}

}  // namespace
}  // namespace fullcycle::agents
