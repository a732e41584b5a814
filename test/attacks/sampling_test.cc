// Poisson and truncated-normal draws against their closed-form moments.
#include "attacks/sampling.h"

#include <catch2/catch.hpp>
#include <cmath>

namespace fullcycle::attacks {
namespace {

TEST_CASE("the normal quantile inverts the CDF", "[attacks][sampling]") {
  for (double p : {1e-10, 1e-4, 0.01, 0.02425, 0.2, 0.5, 0.8, 0.97575, 0.999, 1 - 1e-9}) {
    INFO(p);
    CHECK(NormalCdf(NormalQuantile(p)) == Approx(p).epsilon(1e-12));
  }
  CHECK(NormalQuantile(0.5) == Approx(0.0).margin(1e-15));
  CHECK(NormalQuantile(0.975) == Approx(1.959963984540054).epsilon(1e-13));
}

TEST_CASE("Poisson draws have mean and variance lambda", "[attacks][sampling]") {
  for (double lambda : {0.5, 2.0, 6.0}) {
    env::NumpyRng rng(11);
    constexpr int kDraws = 40000;
    double sum = 0.0;
    double sum_sq = 0.0;
    for (int i = 0; i < kDraws; ++i) {
      const auto n = static_cast<double>(SamplePoisson(rng, lambda));
      sum += n;
      sum_sq += n * n;
    }
    const double mean = sum / kDraws;
    const double variance = sum_sq / kDraws - mean * mean;
    INFO(lambda);
    CHECK(std::abs(mean - lambda) < 4.0 * std::sqrt(lambda / kDraws));
    CHECK(variance == Approx(lambda).epsilon(0.05));
  }
  env::NumpyRng rng(1);
  CHECK(SamplePoisson(rng, 0.0) == 0);
}

TEST_CASE("truncated normal draws stay in range and match the closed-form moments",
          "[attacks][sampling]") {
  const TruncatedNormal cases[] = {
      {150.0, 60.0, 40.0, 300.0}, {0.0, 1.0, 0.5, 3.0}, {100.0, 200.0, 50.0, 120.0}};
  for (const TruncatedNormal& tn : cases) {
    env::NumpyRng rng(5);
    constexpr int kDraws = 40000;
    double sum = 0.0;
    double sum_sq = 0.0;
    for (int i = 0; i < kDraws; ++i) {
      const double x = SampleTruncatedNormal(rng, tn);
      REQUIRE(x >= tn.low);
      REQUIRE(x <= tn.high);
      sum += x;
      sum_sq += x * x;
    }
    const double mean = sum / kDraws;
    const double variance = sum_sq / kDraws - mean * mean;
    const double expected_var = TruncatedNormalVariance(tn);
    INFO(tn.mu << " " << tn.sigma << " [" << tn.low << ", " << tn.high << "]");
    CHECK(std::abs(mean - TruncatedNormalMean(tn)) < 4.0 * std::sqrt(expected_var / kDraws));
    CHECK(variance == Approx(expected_var).epsilon(0.04));
    // The truncation matters: the untruncated moments would fail these checks.
    CHECK(expected_var < 0.9 * tn.sigma * tn.sigma);
  }
  // Closed form against a known value: the standard normal on [0, inf) has mean sqrt(2 / pi).
  CHECK(TruncatedNormalMean({0.0, 1.0, 0.0, 1e9}) == Approx(std::sqrt(2.0 / M_PI)));
  CHECK(TruncatedNormalVariance({0.0, 1.0, 0.0, 1e9}) == Approx(1.0 - 2.0 / M_PI));
}

}  // namespace
}  // namespace fullcycle::attacks
