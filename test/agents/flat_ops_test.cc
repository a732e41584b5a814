// Fused flat passes: Adam against a double-precision reference, soft update, squared norm.
#include "agents/flat_ops.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

namespace fullcycle::agents {
namespace {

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
