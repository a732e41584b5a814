// The small-batch products: each path computes exactly the documented sequence of roundings
// (checked against a scalar transcription of it), hence every path gives the same bits, and the
// results are the matrix products (checked against double precision).
#include "agents/small_gemm.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "env/numpy_rng.h"

namespace fullcycle::agents {
namespace {

using Matrix = std::vector<float>;

Matrix Random(std::int64_t size, env::NumpyRng& rng) {
  Matrix out(static_cast<std::size_t>(size));
  for (float& x : out) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  return out;
}

std::vector<GemmPath> Paths() {
  std::vector<GemmPath> paths;
  for (GemmPath p : {GemmPath::kAvx512, GemmPath::kAvx2, GemmPath::kPortable}) {
    if (GemmPathAvailable(p)) paths.push_back(p);
  }
  return paths;
}

// The documented dot product: 16 lanes of fmaf, then the pairwise tree.
float DocumentedDot(const float* a, const float* b, std::int64_t k) {
  float lanes[16] = {};
  for (std::int64_t p = 0; p < k; ++p) lanes[p % 16] = std::fma(a[p], b[p], lanes[p % 16]);
  for (int width = 8; width >= 1; width /= 2) {
    for (int l = 0; l < width; ++l) lanes[l] += lanes[l + width];
  }
  return lanes[0];
}

struct Shape {
  std::int64_t m, k, n;
};

const std::vector<Shape> kShapes = {{1, 20, 1024}, {20, 20, 64},  {20, 1024, 5}, {40, 33, 7},
                                    {3, 1, 1},     {13, 47, 130}, {1, 1024, 9},  {20, 160, 96},
                                    {11, 16, 17},  {21, 200, 33}, {20, 70, 300}};

TEST_CASE("GemmForward is the documented dot product on every path", "[small_gemm]") {
  env::NumpyRng rng(3);
  for (const Shape& s : kShapes) {
    CAPTURE(s.m, s.k, s.n);
    const Matrix x = Random(s.m * s.k, rng), w = Random(s.n * s.k, rng), b = Random(s.n, rng);
    for (GemmPath path : Paths()) {
      CAPTURE(std::string(GemmPathName(path)));
      Matrix y(static_cast<std::size_t>(s.m * s.n), -7.0f);
      GemmForward(x.data(), s.m, s.k, w.data(), b.data(), s.n, y.data(), path);
      for (std::int64_t i = 0; i < s.m; ++i) {
        for (std::int64_t j = 0; j < s.n; ++j) {
          const float expected = DocumentedDot(&x[i * s.k], &w[j * s.k], s.k) + b[j];
          double exact = b[j];
          for (std::int64_t p = 0; p < s.k; ++p) exact += double{x[i * s.k + p]} * w[j * s.k + p];
          REQUIRE(y[i * s.n + j] == expected);  // bit for bit
          REQUIRE(y[i * s.n + j] == Approx(exact).margin(1e-5 * std::sqrt(s.k)));
        }
      }
    }
  }
}

TEST_CASE("GemmInputGrad sums in order and accumulates on request", "[small_gemm]") {
  env::NumpyRng rng(5);
  for (const Shape& s : kShapes) {
    CAPTURE(s.m, s.k, s.n);
    const Matrix dy = Random(s.m * s.n, rng), w = Random(s.n * s.k, rng);
    const Matrix start = Random(s.m * s.k, rng);
    for (GemmPath path : Paths()) {
      CAPTURE(std::string(GemmPathName(path)));
      Matrix dx(start.size(), 9.0f);
      Matrix dx_acc = start;
      GemmInputGrad(dy.data(), s.m, s.n, w.data(), s.k, dx.data(), false, path);
      GemmInputGrad(dy.data(), s.m, s.n, w.data(), s.k, dx_acc.data(), true, path);
      for (std::int64_t i = 0; i < s.m; ++i) {
        for (std::int64_t p = 0; p < s.k; ++p) {
          float sum = 0.0f;
          double exact = 0.0;
          for (std::int64_t j = 0; j < s.n; ++j) {
            sum = std::fma(dy[i * s.n + j], w[j * s.k + p], sum);
            exact += double{dy[i * s.n + j]} * w[j * s.k + p];
          }
          const std::size_t at = static_cast<std::size_t>(i * s.k + p);
          REQUIRE(dx[at] == sum);
          REQUIRE(dx_acc[at] == start[at] + sum);
          REQUIRE(sum == Approx(exact).margin(1e-5 * std::sqrt(s.n)));
        }
      }
    }
  }
}

TEST_CASE("GemmWeightGrad gives any block of rows of dy^T x", "[small_gemm]") {
  env::NumpyRng rng(7);
  for (const Shape& s : kShapes) {
    CAPTURE(s.m, s.k, s.n);
    const Matrix dy = Random(s.m * s.n, rng), x = Random(s.m * s.k, rng);
    const std::int64_t row0 = s.n / 3;
    const std::int64_t rows = s.n - row0;
    for (GemmPath path : Paths()) {
      CAPTURE(std::string(GemmPathName(path)));
      Matrix dw(static_cast<std::size_t>(rows * s.k) + 1, -3.0f);
      GemmWeightGrad(dy.data(), s.m, s.n, row0, rows, x.data(), s.k, dw.data(), path);
      REQUIRE(dw.back() == -3.0f);  // nothing written past the block
      for (std::int64_t r = 0; r < rows; ++r) {
        for (std::int64_t p = 0; p < s.k; ++p) {
          float sum = 0.0f;
          for (std::int64_t i = 0; i < s.m; ++i) {
            sum = std::fma(dy[i * s.n + row0 + r], x[i * s.k + p], sum);
          }
          REQUIRE(dw[static_cast<std::size_t>(r * s.k + p)] == sum);
        }
      }
    }
  }
}

TEST_CASE("BiasGrad sums the rows", "[small_gemm]") {
  const Matrix dy = {1.0f, 2.0f, 3.0f, 10.0f, 20.0f, 30.0f};
  std::vector<float> db(3);
  BiasGrad(dy.data(), 2, 3, db.data());
  CHECK(db == std::vector<float>{11.0f, 22.0f, 33.0f});
}

TEST_CASE("the kernel path is named and checked", "[small_gemm]") {
  CHECK(std::string(GemmPathName(ActiveGemmPath())) != "auto");
  CHECK(GemmPathAvailable(GemmPath::kPortable));
}

}  // namespace
}  // namespace fullcycle::agents
