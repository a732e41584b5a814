// The small-batch products of small_gemm.h, written once over a 16-lane vector type and included
// once per instruction-set path (small_gemm.cc). The including namespace defines V (16 floats),
// Zero, Load, LoadFirst (lanes >= count are 0), Store, StoreFirst, Fma (a b + c, one rounding),
// FmaScalar (splat(a) b + c), Add, Sum (the fixed pairwise tree) and the tile sizes kFwdRows,
// kFwdCols, kDxRows, kDxAccumulators, kDwRows, kDwVecs. Each output's roundings do not depend on
// the tile it is computed in, so the tile sizes are free per path.

constexpr int kLanes = 16;

// Calls body.template operator()<R>() for R = rows (1 <= rows <= kMax).
template <int kMax, typename Body>
inline void WithRows(int rows, Body&& body) {
  if constexpr (kMax > 1) {
    if (rows < kMax) {
      WithRows<kMax - 1>(rows, body);
      return;
    }
  }
  body.template operator()<kMax>();
}

// Rows of w per block of the input gradient: 128 rows of 1024 columns (512 KiB) stay in L2 while
// every tile of the batch passes over them.
constexpr std::int64_t kDxBlock = 128;

inline V LoadPart(const float* p, int count) {
  return count >= kLanes ? Load(p) : LoadFirst(p, count);
}

// Load or LoadPart, fixed at compile time for the tiles whose columns fill whole vectors.
template <bool kFull>
inline V LoadCols(const float* p, int count) {
  if constexpr (kFull) {
    return Load(p);
  } else {
    return LoadPart(p, count);
  }
}

// Calls body.template operator()<kFull>() with kFull = (width fills `vecs` whole vectors).
template <typename Body>
inline void WithFullness(int width, int vecs, Body&& body) {
  if (width == vecs * kLanes) {
    body.template operator()<true>();
  } else {
    body.template operator()<false>();
  }
}

// y[r, c] = bias[c] + dot(x[r, :], w[c, :]) for an R x C tile.
template <int R, int C>
void ForwardTile(const float* x, const float* w, std::int64_t k, const float* bias, float* y,
                 std::int64_t ldy) {
  V acc[R][C];
#pragma GCC unroll 32
  for (auto& row : acc)
#pragma GCC unroll 32
    for (V& a : row) a = Zero();
  auto step = [&](std::int64_t p, int count) {
    V xv[R];
#pragma GCC unroll 32
    for (int r = 0; r < R; ++r) xv[r] = LoadPart(x + r * k + p, count);
#pragma GCC unroll 32
    for (int c = 0; c < C; ++c) {
      const V wv = LoadPart(w + c * k + p, count);
#pragma GCC unroll 32
      for (int r = 0; r < R; ++r) acc[r][c] = Fma(xv[r], wv, acc[r][c]);
    }
  };
  std::int64_t p = 0;
  for (; p + kLanes <= k; p += kLanes) step(p, kLanes);
  if (p < k) step(p, static_cast<int>(k - p));
#pragma GCC unroll 32
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 32
    for (int c = 0; c < C; ++c) y[r * ldy + c] = Sum(acc[r][c]) + bias[c];
}

// Column tiles outside, row tiles inside: a tile of weight rows stays in L1 for every row tile.
void Forward(const float* x, std::int64_t m, std::int64_t k, const float* w, const float* bias,
             std::int64_t n, float* y) {
  for (std::int64_t c = 0; c < n; c += kFwdCols) {
    const int cols = static_cast<int>(std::min<std::int64_t>(kFwdCols, n - c));
    for (std::int64_t r = 0; r < m; r += kFwdRows) {
      const int rows = static_cast<int>(std::min<std::int64_t>(kFwdRows, m - r));
      WithRows<kFwdRows>(rows, [&]<int R>() {
        WithRows<kFwdCols>(cols, [&]<int C>() {
          ForwardTile<R, C>(x + r * k, w + c * k, k, bias + c, y + r * n + c, n);
        });
      });
    }
  }
}

// dx[r, p0 + l] for R rows and VECS vectors of columns starting at p0 (width columns in all),
// over the jn rows of one block of w (dy and w offset to the block).
enum class DxStart {
  kFirst,     // the first block: sums from 0, stored in dx
  kContinue,  // a later block: continues the sums stored in dx (a float stored is exact)
  kAddTo,     // the only block: sums from 0, added to dx
};

template <int R, int VECS, bool kFull>
void InputGradTile(const float* dy, std::int64_t n, const float* w, std::int64_t jn, std::int64_t k,
                   int width, float* dx, DxStart start) {
  V acc[R][VECS];
#pragma GCC unroll 32
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 32
    for (int v = 0; v < VECS; ++v) {
      acc[r][v] = start == DxStart::kContinue
                      ? LoadCols<kFull>(dx + r * k + v * kLanes, width - v * kLanes)
                      : Zero();
    }
  }
  for (std::int64_t j = 0; j < jn; ++j) {
    const float* w_row = w + j * k;
    V wv[VECS];
#pragma GCC unroll 32
    for (int v = 0; v < VECS; ++v) wv[v] = LoadCols<kFull>(w_row + v * kLanes, width - v * kLanes);
#pragma GCC unroll 32
    for (int r = 0; r < R; ++r) {
      const float d = dy[r * n + j];
#pragma GCC unroll 32
      for (int v = 0; v < VECS; ++v) acc[r][v] = FmaScalar(d, wv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 32
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 32
    for (int v = 0; v < VECS; ++v) {
      float* out = dx + r * k + v * kLanes;
      const int count = width - v * kLanes;
      const V value = start == DxStart::kAddTo ? Add(LoadPart(out, count), acc[r][v]) : acc[r][v];
      if (count >= kLanes) {
        Store(out, value);
      } else {
        StoreFirst(out, value, count);
      }
    }
  }
}

// Every tile of the batch over rows [j0, j0 + jn) of w. A tile of R rows keeps
// R x (kDxAccumulators / R) vectors of dx in registers while it streams a strip of the block's
// columns, so fewer rows make wider strips.
void InputGradBlock(const float* dy, std::int64_t m, std::int64_t n, const float* w, std::int64_t k,
                    std::int64_t j0, std::int64_t jn, float* dx, DxStart start) {
  for (std::int64_t r = 0; r < m; r += kDxRows) {
    const int rows = static_cast<int>(std::min<std::int64_t>(kDxRows, m - r));
    WithRows<kDxRows>(rows, [&]<int R>() {
      constexpr int kVecs = kDxAccumulators / R;
      constexpr std::int64_t kTileWidth = std::int64_t{kVecs} * kLanes;
      for (std::int64_t p = 0; p < k; p += kTileWidth) {
        const int width = static_cast<int>(std::min(kTileWidth, k - p));
        WithRows<kVecs>((width + kLanes - 1) / kLanes, [&]<int VECS>() {
          WithFullness(width, VECS, [&]<bool kFull>() {
            InputGradTile<R, VECS, kFull>(dy + r * n + j0, n, w + j0 * k + p, jn, k, width,
                                          dx + r * k + p, start);
          });
        });
      }
    });
  }
}

// Blocks of kDxBlock rows of w, so that a block is read from memory once and from L2 by the
// batch's other row tiles (a strip of W's columns alone, 4 KiB apart, would not stay in any
// cache). Accumulating into dx takes one block: dx holds what the sums are added to.
void InputGrad(const float* dy, std::int64_t m, std::int64_t n, const float* w, std::int64_t k,
               float* dx, bool accumulate) {
  if (accumulate) return InputGradBlock(dy, m, n, w, k, 0, n, dx, DxStart::kAddTo);
  for (std::int64_t j0 = 0; j0 < n; j0 += kDxBlock) {
    const std::int64_t jn = std::min(kDxBlock, n - j0);
    InputGradBlock(dy, m, n, w, k, j0, jn, dx, j0 == 0 ? DxStart::kFirst : DxStart::kContinue);
  }
}

// dw[r, p0 + l] = sum_i dy[i, r] x[i, p0 + l] for R rows (dy offset to the first row's column).
template <int R, int VECS, bool kFull>
void WeightGradTile(const float* dy, std::int64_t m, std::int64_t n, const float* x, std::int64_t k,
                    int width, float* dw) {
  V acc[R][VECS];
#pragma GCC unroll 32
  for (auto& row : acc)
#pragma GCC unroll 32
    for (V& a : row) a = Zero();
  for (std::int64_t i = 0; i < m; ++i) {
    const float* x_row = x + i * k;
    V xv[VECS];
#pragma GCC unroll 32
    for (int v = 0; v < VECS; ++v) xv[v] = LoadCols<kFull>(x_row + v * kLanes, width - v * kLanes);
#pragma GCC unroll 32
    for (int r = 0; r < R; ++r) {
      const float d = dy[i * n + r];
#pragma GCC unroll 32
      for (int v = 0; v < VECS; ++v) acc[r][v] = FmaScalar(d, xv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 32
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 32
    for (int v = 0; v < VECS; ++v) {
      const int count = width - v * kLanes;
      if (count >= kLanes) {
        Store(dw + r * k + v * kLanes, acc[r][v]);
      } else {
        StoreFirst(dw + r * k + v * kLanes, acc[r][v], count);
      }
    }
  }
}

void WeightGrad(const float* dy, std::int64_t m, std::int64_t n, std::int64_t row0,
                std::int64_t rows, const float* x, std::int64_t k, float* dw) {
  constexpr std::int64_t kTileWidth = std::int64_t{kDwVecs} * kLanes;
  for (std::int64_t r = 0; r < rows; r += kDwRows) {
    const int tile_rows = static_cast<int>(std::min<std::int64_t>(kDwRows, rows - r));
    for (std::int64_t p = 0; p < k; p += kTileWidth) {
      const int width = static_cast<int>(std::min(kTileWidth, k - p));
      const int vecs = (width + kLanes - 1) / kLanes;
      WithRows<kDwRows>(tile_rows, [&]<int R>() {
        WithRows<kDwVecs>(vecs, [&]<int VECS>() {
          WithFullness(width, VECS, [&]<bool kFull>() {
            WeightGradTile<R, VECS, kFull>(dy + row0 + r, m, n, x + p, k, width, dw + r * k + p);
          });
        });
      });
    }
  }
}
