// The body of certified_pow.cc's kernel, written once over GCC vector types and included there
// once per instruction set, inside a `#pragma GCC target` region that first defines
//   kWidth             doubles per vector,
//   Vec, Bits, Ints    vectors of kWidth doubles, uint64s and int64s,
//   Fma(a, b, c)       a * b + c with one rounding, lane by lane,
//   Lookup(table, j)   table[j] lane by lane, for a 16-entry table and j in 0..15.
// Kernel(x, y, out, n) sets out[i] to glibc's pow(x[i], y[i]) or, where the estimate does not
// decide it, NaN; n is a multiple of kWidth. Every lane runs the same operations (selects, no
// branches). Its error analysis: docs/simulator.md, "Why the shortcuts are exact".
// It includes nothing and defines only what has internal linkage (it sits in an anonymous
// namespace): see the regions in certified_pow.cc.
#ifndef FULLCYCLE_CERTIFIED_POW_KERNEL_REGION
#error "certified_pow_kernel.inc belongs inside certified_pow.cc's instruction-set regions"
#endif

// s + e = a + b exactly (Knuth's two-sum: any magnitudes).
inline void TwoSum(Vec a, Vec b, Vec& s, Vec& e) {
  s = a + b;
  const Vec b_part = s - a;
  e = (a - (s - b_part)) + (b - b_part);
}

inline Vec Splat(double value) { return value - Vec{}; }  // exact, -0 included

inline Vec Abs(Vec v) { return (Vec)((Bits)v & ~(std::uint64_t{1} << 63)); }

void Kernel(const double* x, const double* y, double* out, int n) {
  const PowTables& t = detail::GetPowTables();
  constexpr double kLn2Hi = 0x1.62e42fefa3800p-1;  // ln 2 = hi + lo, hi with 42 bits: e hi exact
  constexpr double kLn2Lo = 0x1.ef35793c76730p-45;
  constexpr double kInvStep = 0x1.71547652b82fep+4;  // 16 / ln 2
  constexpr double kStepHi = 0x1.62e42fefa39efp-5;   // ln 2 / 16 = hi + lo
  constexpr double kStepLo = 0x1.abc9e3b39803fp-60;
  constexpr double kRoundShift = 0x1.8p52;     // adding it rounds to an integer in the low bits
  constexpr double kCertifiedUlps = 0.46;      // the window for |D - c|
  constexpr double kCertifiedUlpsNear = 0.47;  // the window where |z_hi| <= 4
  for (int i = 0; i < n; i += kWidth) {
    Vec xi;
    Vec yi;
    std::memcpy(&xi, x + i, sizeof xi);
    std::memcpy(&yi, y + i, sizeof yi);
    // log x: x = 2^e m, m in [1, 2); table row j from m's leading 4 fraction bits.
    const Bits bits = (Bits)xi;
    const Bits j = (bits >> 48) & 15;
    const Vec m = (Vec)((bits & kMantissaBits) | std::uint64_t{0x3ff} << 52);
    const Vec e =  // the biased exponent through a double's low bits, minus the bias
        (Vec)((std::uint64_t{0x433} << 52) | (bits >> 52)) - (0x1p52 + 1023.0);
    const Vec c = Lookup(t.inv_c, j);
    const Vec p_hi = m * c;  // m c = p_hi + p_lo exactly
    const Vec p_lo = Fma(m, c, -p_hi);
    const Vec r = p_hi - 1.0;  // exact (Sterbenz), |r| <= 1/33
    const Vec r2_hi = r * r;
    const Vec r2_lo = Fma(r, r, -r2_hi);
    // log1p(r) = r - r^2/2 + r^3 q(r).
    Vec q = Splat(kLog1pSeries[0]);
    for (int term = 1; term < kLog1pTerms; ++term) q = Fma(q, r, Splat(kLog1pSeries[term]));
    Vec s1, e1, s2, e2, s3, e3;
    TwoSum(e * kLn2Hi, Lookup(t.log_inv_c_hi, j), s1, e1);
    TwoSum(s1, r, s2, e2);
    TwoSum(s2, -0.5 * r2_hi, s3, e3);
    // log(p_hi + p_lo) = log p_hi + p_lo / p_hi up to 2^-106.
    const Vec log_lo = e1 + e2 + e3 + e * kLn2Lo + Lookup(t.log_inv_c_lo, j) - 0.5 * r2_lo +
                       p_lo / p_hi + r2_hi * r * q;
    // z = y log x = z_hi + z_lo.
    const Vec z_hi = yi * s3;
    const Vec z_lo = Fma(yi, s3, -z_hi) + yi * log_lo;
    // z = k ln2/16 + r', k rounded to nearest; z_hi - k hi is exact (see the error analysis).
    const Vec k_shifted = z_hi * kInvStep + kRoundShift;
    const Vec kd = k_shifted - kRoundShift;
    const Ints k = (Ints)((Bits)k_shifted - std::bit_cast<std::uint64_t>(kRoundShift));
    Vec r_hi, r_lo;
    TwoSum(Fma(-kd, Splat(kStepHi), z_hi), z_lo - kd * kStepLo, r_hi, r_lo);
    // exp(r') = 1 + r_hi + r_lo (1 + r_hi) + r_hi^2 w(r_hi).
    Vec w = Splat(kExpSeries[0]);
    for (int term = 1; term < kExpTerms; ++term) w = Fma(w, r_hi, Splat(kExpSeries[term]));
    const Vec exp_hi = 1.0 + r_hi;
    const Vec exp_lo = (r_hi - (exp_hi - 1.0)) + r_lo * (1.0 + r_hi) + (r_hi * r_hi) * w;
    // x^y = 2^(k div 16) 2^((k mod 16)/16) exp(r').
    const Bits row = (Bits)k & 15;
    const Vec scale_hi = Lookup(t.exp2_hi, row);
    const Vec scale_lo = Lookup(t.exp2_lo, row);
    const Vec product_hi = scale_hi * exp_hi;
    const Vec product_lo = Fma(scale_hi, exp_hi, -product_hi) + scale_hi * exp_lo +
                           scale_lo * exp_hi + scale_lo * exp_lo;
    const Vec nearest = product_hi + product_lo;               // c, in [0.978, 1.96]
    const Vec residual = product_lo - (nearest - product_hi);  // D - c, exactly
    const Bits nearest_bits = (Bits)nearest;
    const Vec ulp = (Vec)((nearest_bits & kExponentBits) - (std::uint64_t{52} << 52));
    const auto in_range = (xi >= 0x1p-8) & (xi <= 0x1p8) & (yi >= 1.0) & (yi <= 8.0);
    const Vec window = Abs(z_hi) <= 4.0 ? Splat(kCertifiedUlpsNear) : Splat(kCertifiedUlps);
    const auto decided = ((nearest_bits & kMantissaBits) != 0) & (Abs(residual) <= window * ulp);
    // The scaling by 2^(k div 16) is exact: the result is a normal double in [2^-65, 2^65].
    const Vec value = (Vec)(nearest_bits + ((Bits)(k >> 4) << 52));
    const auto one = (xi == 1.0) & (yi == yi);  // pow(1, y) is 1 for every y but a NaN (Pow)
    const Vec certified = (in_range & decided) ? value : Splat(kUndecided);
    const Vec result = one ? Splat(1.0) : certified;
    std::memcpy(out + i, &result, sizeof result);
  }
}

// SquareKernel(x, out, n) sets out[i] to glibc's pow(x[i], 2.0) where Pow2's test (math_util.h)
// decides it, x[i] * x[i], and elsewhere to NaN: the same operations as Pow2's, lane by lane.
void SquareKernel(const double* x, double* out, int n) {
  for (int i = 0; i < n; i += kWidth) {
    Vec xi;
    std::memcpy(&xi, x + i, sizeof xi);
    const Vec p = xi * xi;
    const Bits p_bits = (Bits)p;
    const Bits exponent = (p_bits >> 52) & 0x7ff;
    const Bits m = ((Bits)xi & detail::kSignificandBits) | (detail::kSignificandBits + 1);
    const Bits shift = (Bits)(12 + (m >= detail::kSquareWide));  // 11 where m * m >= 2^105
    const Bits fraction = (m * m) << shift;
    const auto decided = (exponent >= detail::kSquareMinExponent) &
                         (exponent <= detail::kSquareMaxExponent) &
                         ((p_bits & detail::kSignificandBits) != 0) &
                         ((fraction <= detail::kSquareBelow) | (fraction >= detail::kSquareAbove));
    const Vec result = decided ? p : Splat(kUndecided);
    std::memcpy(out + i, &result, sizeof result);
  }
}
