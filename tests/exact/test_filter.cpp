// The filter's arithmetic (exact/filter.hpp): what it may decide and what
// it must leave to the exact stage, on values whose answers are stated here.
#include <gtest/gtest.h>

#include <gmpxx.h>
#include <mpfr.h>

#include <cmath>
#include <limits>
#include <random>

#include "exact/filter.hpp"
#include "exact/sphere_filter.hpp"

namespace {

namespace flt = graze::exact::filter;
using flt::BV;

TEST(Filter, AnExactCancellationIsAnErrorFreeZero) {
  // 1 − 1 by 2Sum, and 3·0.1 − 0.1·3 by 2Prod: both exact, so both provably 0.
  EXPECT_EQ(flt::sign(flt::sum_exact(1.0, -1.0)), 0);
  EXPECT_EQ(flt::sign(flt::sub(flt::prod_exact(3.0, 0.1), flt::prod_exact(0.1, 3.0))), 0);
}

// 2Prod by either form (two_prod is the FMA one where the oracle is built
// with GRAZE_FMA, Dekker's otherwise; dekker_two_prod always Dekker's):
// p is the rounded product and p + e the exact one, checked in rationals,
// on products whose low part needs every bit (significands of all ones),
// on operands at the edges of the filter's range, and on random ones.
TEST(Filter, TwoProdIsExactByEitherForm) {
  std::vector<std::pair<double, double>> cases = {
      {0x1.fffffffffffffp+0, 0x1.fffffffffffffp+0}, {0x1.0000000000001p+0, 0x1.fffffffffffffp-1},
      {0x1.fffffffffffffp+119, 0x1.fffffffffffffp+119}, {0x1p-120, 0x1.0000000000001p-120},
      {-0x1.5555555555555p-3, 0x1.8000000000001p+7}, {0x1.921fb54442d18p+1, -0x1.5bf0a8b145769p+1},
      {0.1, 3.0}, {-0.0, 0x1.8p+3}};
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> sig(1, 2);
  std::uniform_int_distribution<int> ex(-120, 119);
  for (int i = 0; i < 2000; ++i)
    cases.push_back({std::ldexp(sig(rng), ex(rng)) * (i & 1 ? -1 : 1), std::ldexp(sig(rng), ex(rng))});
  for (const auto& [a, b] : cases) {
    const mpq_class exact = mpq_class(a) * mpq_class(b);
    for (const flt::DW r : {flt::two_prod(a, b), flt::dekker_two_prod(a, b)}) {
      EXPECT_EQ(r.hi, a * b) << std::hexfloat << a << " * " << b;
      EXPECT_EQ(mpq_class(r.hi) + mpq_class(r.lo), exact) << std::hexfloat << a << " * " << b;
    }
  }
}

// Expansions sign a sum of products exactly, zero included:
// (1 + 2^-52)(1 − 2^-52) = 1 − 2^-104, so with −1 and +2^-104 it is 0; one
// more 2^-1000 · 2^-20 tips it positive, one less negative.
TEST(Filter, AnExpansionSignsASumOfProductsExactly) {
  auto sum = [](double tail) {
    flt::Expansion e;
    e.add_product(1 + 0x1p-52, 1 - 0x1p-52);
    e.add(-1.0);
    e.add_product(0x1p-52, 0x1p-52);
    e.add_product(tail, 0x1p-20);
    return e.sign();
  };
  EXPECT_EQ(sum(0), 0);
  EXPECT_EQ(sum(0x1p-1000), 1);
  EXPECT_EQ(sum(-0x1p-1000), -1);
  flt::Expansion p;  // 3 · 5 · 7 − 105 by one product of three doubles
  p.add_product(3, 5, 7);
  p.add(-105);
  EXPECT_EQ(p.sign(), 0);
}

// round_by_midpoint with an exact comparison (in rationals): a value on a
// midpoint goes to the even neighbour, one on either side of it to that side.
TEST(Filter, RoundingByExactComparisonBreaksTiesToEven) {
  auto round_exactly = [](const mpq_class& x, const BV& enclosure) {
    auto compare = [&](const double* m, int k) {
      mpq_class M = 0;
      for (int i = 0; i < k; ++i) M += mpq_class(m[i]);
      return sgn(mpq_class(x - M));
    };
    double out = 0;
    EXPECT_TRUE(flt::round_by_midpoint<double>(enclosure, compare, out));
    return out;
  };
  const mpq_class tie = mpq_class(1) + mpq_class(0x1p-53);
  const BV around{1.0, 0x1p-53, 0x1p-80};  // holds the midpoint: the bounded rounding cannot tell
  double unused = 0;
  ASSERT_FALSE(flt::round<double>(around, unused));
  EXPECT_EQ(round_exactly(tie, around), 1.0);
  EXPECT_EQ(round_exactly(tie + mpq_class(0x1p-90), around), 0x1.0000000000001p0);
  EXPECT_EQ(round_exactly(tie - mpq_class(0x1p-90), around), 1.0);
  const mpq_class odd_tie = mpq_class(1) + mpq_class(0x1.8p-52);  // between 1 + 2^-52 and 1 + 2^-51
  EXPECT_EQ(round_exactly(odd_tie, BV{0x1.0000000000001p0, 0x1p-53, 0x1p-80}), 0x1.0000000000002p0);
  float f = 0;
  auto compare_f = [&](const double* m, int k) {
    mpq_class M = 0;
    for (int i = 0; i < k; ++i) M += mpq_class(m[i]);
    return sgn(mpq_class(mpq_class(1) + mpq_class(0x1p-24) - M));
  };
  ASSERT_TRUE(flt::round_by_midpoint<float>(BV{1.0 + 0x1p-24, 0, 0x1p-80}, compare_f, f));
  EXPECT_EQ(f, 1.0f);
  long double l = 0;
  auto compare_l = [&](const double* m, int k) {
    mpq_class M = 0;
    for (int i = 0; i < k; ++i) M += mpq_class(m[i]);
    return sgn(mpq_class(mpq_class(1) + mpq_class(0x1p-64) - M));
  };
  ASSERT_TRUE(flt::round_by_midpoint<long double>(BV{1.0, 0x1p-64, 0x1p-90}, compare_l, l));
  EXPECT_EQ(l, 1.0L);
}

TEST(Filter, ASumThatRoundsIsNeverCalledZero) {
  // (1 + 2^-60) − 1 in double-word is 2^-60 with a bound: a sign, not a zero.
  const BV x = flt::add(flt::sum_exact(1.0, 0x1p-60), flt::exact(0x1p-120));
  EXPECT_EQ(flt::sign(flt::sub(x, flt::exact(1.0))), 1);
}

TEST(Filter, DividingByAnUndecidedValueDecidesNothing) {
  const BV tiny{0x1p-80, 0, 0x1p-70};  // sign unknown: |hi| < err
  ASSERT_EQ(flt::sign(tiny), 2);
  const BV q = flt::div(flt::exact(1.0), tiny);
  EXPECT_EQ(flt::sign(q), 2);
  double d = 0;
  EXPECT_FALSE(flt::round<double>(q, d));
  EXPECT_EQ(flt::sign(flt::add(q, flt::exact(1.0))), 2);  // nor anything made from it
  EXPECT_EQ(flt::sign(flt::sqrt(tiny)), 2);
}

TEST(Filter, AValueOnADoubleMidpointIsLeftToTheExactStage) {
  double d = 0;
  EXPECT_FALSE(flt::round<double>(BV{1.5, 0x1p-53, 0}, d));  // 1.5 + 2^-53: a tie
  ASSERT_TRUE(flt::round<double>(BV{1.5, 0x1p-54, 0}, d));   // below the midpoint
  EXPECT_EQ(d, 1.5);
  ASSERT_TRUE(flt::round<double>(BV{0x1.8000000000001p0, -0x1p-54, 0}, d));  // above it
  EXPECT_EQ(d, 0x1.8000000000001p0);
  EXPECT_FALSE(flt::round<double>(BV{1.5, 0x1p-54, 0x1p-53}, d));  // an enclosure across it
  // At a power of two the midpoints are 1 − 2^-54 below and 1 + 2^-53
  // above: 1 + 2^-54 and 1 − 2^-55 round to 1, and each midpoint is a tie.
  ASSERT_TRUE(flt::round<double>(BV{1.0, 0x1p-54, 0}, d));
  EXPECT_EQ(d, 1.0);
  ASSERT_TRUE(flt::round<double>(BV{1.0, -0x1p-55, 0}, d));
  EXPECT_EQ(d, 1.0);
  EXPECT_FALSE(flt::round<double>(BV{1.0, 0x1p-53, 0}, d));
  EXPECT_FALSE(flt::round<double>(BV{1.0, -0x1p-54, 0}, d));
  // An enclosure must clear both midpoints: 1 + 2^-54 ± 2^-55 does;
  // ± 1.5·2^-54 reaches the upper one, and 1 − 2^-56 ± 1.5·2^-55 the lower.
  ASSERT_TRUE(flt::round<double>(BV{1.0, 0x1p-54, 0x1p-55}, d));
  EXPECT_FALSE(flt::round<double>(BV{1.0, 0x1p-54, 0x1.8p-54}, d));
  EXPECT_FALSE(flt::round<double>(BV{1.0, -0x1p-56, 0x1.8p-55}, d));
  // The same at −1 (away from zero is below it).
  ASSERT_TRUE(flt::round<double>(BV{-1.0, -0x1p-54, 0}, d));
  EXPECT_EQ(d, -1.0);
  EXPECT_FALSE(flt::round<double>(BV{-1.0, 0x1p-54, 0}, d));
}

// A double-word pair (hi, lo) with |lo| ≤ ulp(hi)/2, of either sign, hi
// within 2^±100, and an error radius that is 0 or up to 2^-70 |hi|.
BV random_bv(std::mt19937_64& rng, bool with_error) {
  std::uniform_real_distribution<double> sig(1, 2), frac(-0.5, 0.5);
  std::uniform_int_distribution<int> ex(-100, 100), rel(70, 110);
  const double hi = std::ldexp(sig(rng), ex(rng)) * (rng() & 1 ? -1 : 1);
  const double ulp = std::ldexp(1.0, std::ilogb(hi) - 52);
  const double lo = rng() % 4 == 0 ? 0.0 : frac(rng) * ulp;  // |lo| < ulp/2, so fl(hi + lo) = hi
  const double err = with_error && rng() % 2 ? std::ldexp(std::fabs(hi), -rel(rng)) : 0.0;
  return {hi, lo, err};
}
mpq_class value(const BV& x) { return mpq_class(x.hi) + mpq_class(x.lo); }

// div and sqrt enclose every quotient and root their operands' enclosures
// allow: the corners of [v_x ± err_x] / [v_y ± err_y] (the quotient is
// monotone in each operand there) and the ends of √[v ± err], checked in
// rationals (a root z ± err encloses √x when (z − err)² ≤ x ≤ (z + err)²);
// and the bound stays within 2^-100 of the value for exact operands (a
// looser one would leave the rounding to the exact stage more often).
TEST(Filter, DivisionAndSquareRootEncloseEveryValueTheirOperandsAllow) {
  std::mt19937_64 rng(1414);
  for (int i = 0; i < 20000; ++i) {
    const bool with_error = i % 2 == 1;
    const BV x = random_bv(rng, with_error), y = random_bv(rng, with_error);
    const BV q = flt::div(x, y);
    ASSERT_TRUE(std::isfinite(q.err)) << std::hexfloat << x.hi << " / " << y.hi;
    const mpq_class vq = value(q);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const mpq_class corner = (value(x) + sx * mpq_class(x.err)) / (value(y) + sy * mpq_class(y.err));
        EXPECT_LE(abs(mpq_class(corner - vq)), mpq_class(q.err))
            << std::hexfloat << "(" << x.hi << " + " << x.lo << " ± " << x.err << ") / (" << y.hi << " + " << y.lo
            << " ± " << y.err << ")";
      }
    const BV ax = flt::abs(x), r = flt::sqrt(ax);
    ASSERT_TRUE(std::isfinite(r.err)) << std::hexfloat << ax.hi;
    const mpq_class vr = value(r), low = vr - mpq_class(r.err), high = vr + mpq_class(r.err);
    EXPECT_GE(low, 0);
    EXPECT_LE(low * low, value(ax) - mpq_class(ax.err)) << std::hexfloat << "sqrt(" << ax.hi << " + " << ax.lo << ")";
    EXPECT_GE(high * high, value(ax) + mpq_class(ax.err)) << std::hexfloat << "sqrt(" << ax.hi << " + " << ax.lo << ")";
    if (!with_error) {
      EXPECT_LE(q.err, 0x1p-100 * std::fabs(q.hi));
      EXPECT_LE(r.err, 0x1p-100 * r.hi);
    }
  }
}

// The f80 rounding by two doubles (round64_dw, no x87 arithmetic) and the
// cancellation's log2 built on it agree with MPFR's rounding of the exact
// value to 64 bits wherever they answer: on random pairs, and on pairs
// placed on a 64-bit midpoint of hi's binade, on the doubles next to it
// (lo's own ulp either side), and next to a power of two (where the grid below is
// twice as fine).
TEST(Filter, RoundsToF80AsMpfrDoesWithoutTheX87Unit) {
  std::mt19937_64 rng(8064);
  std::uniform_int_distribution<int> grid(-1024, 1023);
  mpfr_t exact, rounded;
  mpfr_inits2(256, exact, nullptr);
  mpfr_init2(rounded, 64);
  int decided = 0, cases = 0;
  for (int i = 0; i < 20000; ++i) {
    BV x = random_bv(rng, false);
    x.hi = std::fabs(x.hi);
    const double g = std::ldexp(1.0, std::ilogb(x.hi) - 63);  // the 64-bit grid of hi's binade
    switch (i % 5) {
      case 1: x.lo = (grid(rng) + 0.5) * g; break;                                  // a midpoint: a tie
      case 2: x.lo = std::nextafter((grid(rng) + 0.5) * g, 1.0); break;   // the next double above one
      case 3: x.lo = std::nextafter((grid(rng) + 0.5) * g, -1.0); break;  // and below one
      case 4: x.hi = std::ldexp(1.0, std::ilogb(x.hi)), x.lo = -(grid(rng) & 511) * g / 2; break;  // 2^E − k g/2
      default: break;
    }
    if (std::fabs(x.lo) > 1024 * g) continue;  // keep |lo| ≤ ulp(hi)/2
    ++cases;
    mpfr_set_d(exact, x.hi, MPFR_RNDN);
    mpfr_add_d(exact, exact, x.lo, MPFR_RNDN);  // exact in 256 bits
    mpfr_set(rounded, exact, MPFR_RNDN);         // RN_64, ties to even
    long double f80 = 0;
    if (flt::round<long double>(x, f80)) {
      ++decided;
      EXPECT_EQ(f80, mpfr_get_ld(rounded, MPFR_RNDN)) << std::hexfloat << x.hi << " + " << x.lo;
    }
    if (i % 5 == 1) {
      EXPECT_FALSE(flt::round<long double>(x, f80)) << "a tie is the exact stage's";
    }
    // log2(x / 1): e + log2(m), m the 64-bit quotient's significand rounded to double.
    double bits = 0;
    if (flt::log2_ratio(x, flt::exact(1.0), bits)) {
      long e = 0;
      const double m = mpfr_get_d_2exp(&e, rounded, MPFR_RNDN);
      EXPECT_EQ(bits, static_cast<double>(e) + std::log2(m)) << std::hexfloat << x.hi << " + " << x.lo;
    }
  }
  EXPECT_GT(decided, cases / 2);  // the random fifth and the near-midpoint ones decide
  mpfr_clears(exact, rounded, nullptr);
}

// A sphere's Δ' = a r² − |f × d|² and |f × d|² near tangency
// (filter::sphere_lagrange) enclose the exact values, computed here in
// rationals from the same doubles, and keep the bound within 2^-95 of Δ'
// plus 2^-130 of a r² (the figures need Δ' to ~2^-70 of itself, and Δ'
// reaches 2^-60 a r² here; double-word left 2^-104 a r²):
// lines at relative distances 2^-k (k = 1..60) from spheres of awkward
// centres and radii, some far from the origin, in random directions.
TEST(Filter, SphereNearTangencyEnclosesTheExactDiscriminant) {
  std::mt19937_64 rng(2040);
  std::uniform_real_distribution<double> unit(-1, 1), sig(1, 2);
  std::uniform_int_distribution<int> kk(1, 60), far(0, 30);
  for (int i = 0; i < 3000; ++i) {
    const double c[3] = {unit(rng) * 7, unit(rng) * 7, unit(rng) * 7};
    const double r = sig(rng) * std::ldexp(1.0, far(rng) - 15);
    // a unit-ish direction d, a unit vector u ⟂ d (roughly), the origin at
    // c + r (1 ± 2^-k) u − L d: the line passes (1 ± 2^-k) r from c.
    double d[3] = {unit(rng), unit(rng), unit(rng)};
    const double nd = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& x : d) x /= nd;
    double u[3] = {d[1], -d[0], 0};
    const double nu = std::hypot(u[0], u[1]);
    for (double& x : u) x /= nu;
    const double s = 1 + (i % 2 ? 1 : -1) * std::ldexp(1.0, -kk(rng)), L = std::ldexp(r, far(rng));
    const double o[3] = {c[0] + r * s * u[0] - L * d[0], c[1] + r * s * u[1] - L * d[1], c[2] + r * s * u[2] - L * d[2]};
    BV f[3];
    for (int k = 0; k < 3; ++k) f[k] = flt::sum_exact(o[k], -c[k]);
    const BV r2 = flt::prod_exact(r, r);
    BV disc, cross2;
    ASSERT_TRUE(flt::sphere_lagrange(f, d, r2, disc, &cross2));
    mpq_class F[3], D[3];
    for (int k = 0; k < 3; ++k) F[k] = mpq_class(o[k]) - mpq_class(c[k]), D[k] = d[k];
    mpq_class X2 = 0, A = 0;
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3, l = (k + 2) % 3;
      const mpq_class x = F[j] * D[l] - F[l] * D[j];
      X2 += x * x;
      A += D[k] * D[k];
    }
    const mpq_class ar2 = A * mpq_class(r) * mpq_class(r), exact_disc = ar2 - X2;
    EXPECT_LE(abs(mpq_class(value(disc) - exact_disc)), mpq_class(disc.err)) << i;
    EXPECT_LE(abs(mpq_class(value(cross2) - X2)), mpq_class(cross2.err)) << i;
    EXPECT_LE(mpq_class(disc.err), abs(exact_disc) * mpq_class(0x1p-95) + ar2 * mpq_class(0x1p-130)) << i;
  }
}

TEST(Filter, F80AndF32RoundingHonourTheirOwnMidpoints) {
  long double e = 0;
  EXPECT_FALSE(flt::round<long double>(BV{1.5, 0x1p-64, 0}, e));  // the f80 tie after 1.5
  ASSERT_TRUE(flt::round<long double>(BV{1.5, 0x1.8p-65, 0}, e));  // below it
  EXPECT_EQ(e, 1.5L);
  // Below 2, between the midpoint 2 − 2^-64 and 2 − 2^-63: the value
  // 2 − 2.5·2^-65 rounds down to 2 − 2^-63; 2 − 1.5·2^-65 rounds up to 2.
  ASSERT_TRUE(flt::round<long double>(BV{2.0, -0x1.4p-64, 0}, e));
  EXPECT_EQ(e, 2.0L - 0x1p-63L);
  ASSERT_TRUE(flt::round<long double>(BV{2.0, -0x1.8p-65, 0}, e));
  EXPECT_EQ(e, 2.0L);
  float f = 0;
  EXPECT_FALSE(flt::round<float>(BV{1.5, 0x1p-24, 0}, f));  // the f32 tie after 1.5
  ASSERT_TRUE(flt::round<float>(BV{1.5, 0x1.8p-24, 0}, f));  // above it
  EXPECT_EQ(f, 0x1.800002p0f);
}

TEST(Filter, InputsOutsideTheRangeAreNotFiltered) {
  EXPECT_TRUE(flt::in_range(0.0));
  EXPECT_TRUE(flt::in_range(-0x1p+120));
  EXPECT_FALSE(flt::in_range(0x1p-121));
  EXPECT_FALSE(flt::in_range(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(flt::in_range(std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace

// The half-gap, read from the bits, against its definition by nextafter:
// half the smaller of the gaps to c's neighbours, in each format, at powers
// of two (where the gap below is half the gap above), negative values and
// the ends of the callers' ranges.
template <class F>
F half_gap_by_neighbours(F c) {
  const F below = c - std::nextafter(c, -std::numeric_limits<F>::infinity());
  const F above = std::nextafter(c, std::numeric_limits<F>::infinity()) - c;
  return (below < above ? below : above) / 2;
}
// binary32's, in double (half of a subnormal step is not a float).
double half_gap_f32_by_neighbours(float c) {
  const double below = static_cast<double>(c) - std::nextafter(c, -std::numeric_limits<float>::infinity());
  const double above = std::nextafter(c, std::numeric_limits<float>::infinity()) - static_cast<double>(c);
  return std::isinf(above) ? below / 2 : (below < above ? below : above) / 2;
}
TEST(Filter, HalfGapsAreHalfTheSmallerGapToANeighbour) {
  for (double c : {1.0, 1.5, -1.0, -3.0, 0x1.fffffffffffffp0, 0x1p-1000, -0x1.8p-1000, 0x1.fffffffffffffp+1019, 1e300}) {
    EXPECT_EQ(flt::half_gap(c), half_gap_by_neighbours(c)) << c;
    const long double l = c;
    EXPECT_EQ(flt::half_gap(l), half_gap_by_neighbours(l)) << c;
  }
  EXPECT_EQ(flt::half_gap(0x1.fffffffffffffffep0L), half_gap_by_neighbours(0x1.fffffffffffffffep0L));
  for (float c : {1.0f, 1.5f, -1.0f, -3.0f, 0x1.fffffep0f, 0x1p-100f, -0x1.8p-100f, 0x1.fffffep+124f, 0x1p-126f,
                  -0x1p-126f, 0x1.8p-126f, 0x1p-125f, 0x1.fffffep+127f}) {
    // (in double: half of 2^-149 is not a float)
    EXPECT_EQ(flt::half_gap(c), half_gap_f32_by_neighbours(c)) << c;
  }
}

// binary32 rounding over its whole range, against values stated by hand:
// subnormals (a uniform grid of 2^-149), the signed zeros, the overflow
// threshold 2^128 − 2^103 (FLT_MAX plus half its ulp, a tie that rounds to
// infinity), and the ties themselves, which are never decided.
TEST(Filter, RoundsBinary32OverItsWholeRange) {
  auto r32 = [](double hi, double err, float& out) { return flt::round<float>(BV{hi, 0, err}, out); };
  float f = 1;
  ASSERT_TRUE(r32(0x3p-140, 0, f));  // 1536 · 2^-149: a subnormal, exactly
  EXPECT_EQ(f, 0x3p-140f);
  EXPECT_FALSE(r32(0x1.8p-149, 0, f));  // the midpoint of 2^-149 and 2^-148: a tie
  ASSERT_TRUE(r32(0x1.8p-149 + 0x1p-170, 0x1p-190, f));  // above it, beyond the bound's margins
  EXPECT_EQ(f, 0x1p-148f);
  ASSERT_TRUE(r32(-0x1p-160, 0x1p-170, f));  // below half of 2^-149, negative: −0
  EXPECT_EQ(f, 0.0f);
  EXPECT_TRUE(std::signbit(f));
  ASSERT_TRUE(r32(0x1p-160, 0x1p-170, f));
  EXPECT_FALSE(std::signbit(f));
  EXPECT_FALSE(r32(0x1p-160, 0x1p-150, f));  // the enclosure holds 0: the sign is undecided
  ASSERT_TRUE(r32(0x1p-126 - 0x1p-151, 0, f));  // a quarter-step below FLT_MIN rounds to it
  EXPECT_EQ(f, 0x1p-126f);
  ASSERT_TRUE(r32(0x1p200, 0, f));
  EXPECT_EQ(f, std::numeric_limits<float>::infinity());
  ASSERT_TRUE(r32(-0x1p200, 0x1p150, f));
  EXPECT_EQ(f, -std::numeric_limits<float>::infinity());
  EXPECT_FALSE(r32(0x1.ffffffp127, 0, f));  // the overflow threshold itself
  ASSERT_TRUE(r32(0x1.ffffffp127 + 0x1p100, 0, f));
  EXPECT_EQ(f, std::numeric_limits<float>::infinity());
  ASSERT_TRUE(r32(0x1.ffffffp127 - 0x1p100, 0, f));
  EXPECT_EQ(f, 0x1.fffffep127f);  // FLT_MAX
  ASSERT_TRUE(r32(0x1.fffffep127, 0, f));
  EXPECT_EQ(f, 0x1.fffffep127f);
}

// The power of two that brings inputs into the filter's range 2^±120: none
// needed in range; one for a span of at most 239 binades; none possible
// beyond (a subnormal beside 1).
TEST(Filter, RangeShiftBringsEveryInputIntoRangeOrSaysItCannot) {
  auto shift_of = [](std::initializer_list<double> xs, int& s) {
    flt::RangeShift r;
    for (double x : xs) r.add(x);
    return r.shift(s);
  };
  int s = 7;
  EXPECT_TRUE(shift_of({0.0, 1.0, -0x1p100}, s));
  EXPECT_EQ(s, 0);
  EXPECT_TRUE(shift_of({0x1p-300, -0x1p-200, 0.0}, s));
  for (double x : {0x1p-300, 0x1p-200}) EXPECT_TRUE(flt::in_range(std::ldexp(x, s))) << s;
  EXPECT_TRUE(shift_of({0x1p-300, 0x1.fffffffffffffp-62}, s));  // exponents -300 and -62: 239 binades
  for (double x : {0x1p-300, 0x1.fffffffffffffp-62}) EXPECT_TRUE(flt::in_range(std::ldexp(x, s))) << s;
  EXPECT_FALSE(shift_of({0x1p-300, 0x1p-60}, s));
  EXPECT_FALSE(shift_of({0x1p-1074, 1.0}, s));
}

// The plain-double quotient's radius encloses every quotient the two
// bounded values allow: each corner (v_x ± err_x) / (v_y ± err_y), exact in
// rationals, lies within q ± rad, for random double-words whose errors
// range from none to 2^-12 relative.
TEST(Filter, QuickQuotientEnclosesEveryQuotientItsOperandsAllow) {
  std::mt19937_64 g(14);
  std::uniform_real_distribution<double> unit(1, 2);
  auto bv = [&](int e) {
    const double hi = std::ldexp(unit(g), e) * (g() % 2 ? 1 : -1);
    const double lo = std::ldexp(unit(g) - 1.5, e - 54);  // within half an ulp of hi
    const double err = g() % 4 == 0 ? 0 : std::ldexp(unit(g), e - static_cast<int>(12 + g() % 100));
    return BV{hi, lo, err};
  };
  for (int n = 0; n < 20000; ++n) {
    const BV x = bv(static_cast<int>(g() % 200) - 100), y = bv(static_cast<int>(g() % 200) - 100);
    const flt::QuickQuotient r = flt::quick_div(x, y);
    ASSERT_TRUE(r.ok);
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const mpq_class vx = mpq_class(x.hi) + mpq_class(x.lo) + sx * mpq_class(x.err);
        const mpq_class vy = mpq_class(y.hi) + mpq_class(y.lo) + sy * mpq_class(y.err);
        const mpq_class dist = abs(vx / vy - mpq_class(r.q));
        ASSERT_LE(dist, mpq_class(r.rad)) << std::hexfloat << x.hi << " " << x.lo << " " << x.err << " / " << y.hi
                                          << " " << y.lo << " " << y.err;
      }
  }
  // A divisor that may be zero, or a dividend that may be, is not approximated.
  EXPECT_FALSE(flt::quick_div(flt::exact(1), BV{0x1p-20, 0, 0x1p-12}).ok);
  EXPECT_FALSE(flt::quick_div(BV{0, 0, 0x1p-60}, flt::exact(1)).ok);
  const flt::QuickQuotient z = flt::quick_div(flt::exact(0), flt::exact(3));
  EXPECT_TRUE(z.ok && z.q == 0 && z.rad == 0);
}

// Two quick quotients compare only when their enclosures are disjoint.
TEST(Filter, QuickComparisonDecidesOnlyDisjointEnclosures) {
  const flt::QuickQuotient third = flt::quick_div(flt::exact(1), flt::exact(3));
  const flt::QuickQuotient half = flt::quick_div(flt::exact(1), flt::exact(2));
  EXPECT_EQ(flt::quick_compare(third, half), -1);
  EXPECT_EQ(flt::quick_compare(half, third), 1);
  EXPECT_EQ(flt::quick_compare(third, third), 2);  // equal: left to the double-word comparison
  // 1/3 against (1 + 2^-60)/3: distinct, but within the plain enclosures.
  EXPECT_EQ(flt::quick_compare(third, flt::quick_div(flt::sum_exact(1, 0x1p-60), flt::exact(3))), 2);
}

// The largest cancellation of several groups: (1 − (1 − 2^-20)) loses 20
// bits, (4 − (4 − 2^-8)) loses 10, and a sum that is an error-free zero
// loses them all (+inf); a group of zeros loses none.
TEST(Filter, MaxCancellationIsTheLargestGroupsFigure) {
  const BV a[2] = {flt::exact(1), flt::exact(-(1 - 0x1p-20))}, b[2] = {flt::exact(4), flt::exact(-(4 - 0x1p-8))};
  const BV sa = flt::add(a[0], a[1]), sb = flt::add(b[0], b[1]);
  double m = -1;
  ASSERT_TRUE(flt::max_cancellation(a, 2, sa, b, 2, sb, m));
  EXPECT_EQ(m, 20);
  ASSERT_TRUE(flt::max_cancellation(b, 2, sb, a, 2, sa, m));
  EXPECT_EQ(m, 20);
  const BV z[2] = {flt::exact(3), flt::exact(-3)}, zeros[2] = {flt::exact(0), flt::exact(0)};
  ASSERT_TRUE(flt::max_cancellation(a, 2, sa, z, 2, flt::add(z[0], z[1]), m));
  EXPECT_EQ(m, std::numeric_limits<double>::infinity());
  ASSERT_TRUE(flt::max_cancellation(zeros, 2, flt::exact(0), b, 2, sb, m));
  EXPECT_EQ(m, 10);
  // Ratios too close for the plain enclosures: both logarithms are taken.
  const BV c[2] = {flt::exact(1), flt::exact(-(1 - 0x1p-20))};
  const BV c2[2] = {flt::sum_exact(1, 0x1p-70), flt::exact(-(1 - 0x1p-20))};
  double m1 = 0, m2 = 0;
  ASSERT_TRUE(flt::max_cancellation(c, 2, flt::add(c[0], c[1]), c2, 2, flt::add(c2[0], c2[1]), m));
  ASSERT_TRUE(flt::sum_cancellation(c, 2, flt::add(c[0], c[1]), m1));
  ASSERT_TRUE(flt::sum_cancellation(c2, 2, flt::add(c2[0], c2[1]), m2));
  EXPECT_EQ(m, std::max(m1, m2));
}
