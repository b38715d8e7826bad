// Correct rounding by the oracle, against answers known independently:
// IEEE division and square root are correctly rounded in hardware, and
// rounding midpoints are built by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "exact/oracle.hpp"
#include "gen/rng.hpp"

namespace {

namespace ex = graze::exact;

// A plane x = -K, as the degenerate quadric G x + K with G = 1, met by the
// ray o + t (1, 0, 0): t = -(ox + K), an exact sum of two doubles that need
// not be a double itself — the way to put t exactly on a rounding midpoint.
ex::RayQuadricResult plane_t(double ox, double K) {
  ex::QuadricInput in{{ox, 0, 0}, {1, 0, 0}, {0, 0, 0, 0, 0, 0, 1, 0, 0, K}};
  return ex::quadric(in);
}

TEST(Rounding, F64TieGoesToEvenBelow) {
  // t = 1 + 2^-53, halfway between 1 (even) and 1 + 2^-52 (odd).
  auto r = plane_t(-1.0, -0x1p-53);
  ASSERT_EQ(r.verdict, ex::RayVerdict::hit);
  EXPECT_EQ(r.t.f64, 1.0);
  EXPECT_EQ(r.t.f80, 1.0L + 0x1p-53L);  // exactly representable in f80
}

TEST(Rounding, F64TieGoesToEvenAbove) {
  // t = 1 + 3·2^-53, halfway between 1 + 2^-52 (odd) and 1 + 2^-51 (even).
  auto r = plane_t(-(1.0 + 0x1p-52), -0x1p-53);
  EXPECT_EQ(r.t.f64, 1.0 + 0x1p-51);
}

TEST(Rounding, JustAboveTheTieRoundsUp) {
  auto r = plane_t(-(1.0 + 0x1p-52), -0x1p-53 * (1 + 0x1p-30));
  EXPECT_EQ(r.t.f64, 1.0 + 0x1p-51);
  auto s = plane_t(-1.0, -0x1p-53 * (1 + 0x1p-40));
  EXPECT_EQ(s.t.f64, 1.0 + 0x1p-52);
}

TEST(Rounding, F80TieGoesToEven) {
  auto r = plane_t(-1.0, -0x1p-64);  // 1 + 2^-64: halfway between 1 and 1 + 2^-63
  EXPECT_EQ(r.t.f80, 1.0L);
  EXPECT_EQ(r.t.f64, 1.0);
}

TEST(Rounding, F32TiesFromDoubleInputs) {
  // Linear root of 1·x − (1 + 2^-24): halfway between 1 and 1 + 2^-23.
  auto r = ex::quadratic(0, 1, -(1 + 0x1p-24));
  ASSERT_EQ(r.verdict, ex::QuadraticVerdict::linear);
  EXPECT_EQ(r.roots[0].f32, 1.0f);
  auto s = ex::quadratic(0, 1, -(1 + 3 * 0x1p-24));
  EXPECT_EQ(s.roots[0].f32, 1.0f + 0x1p-22f);
  EXPECT_EQ(s.roots[0].f64, 1 + 3 * 0x1p-24);
}

TEST(Rounding, LinearRootsMatchIeeeDivision) {
  graze::gen::Rng rng(7, 0);
  for (int i = 0; i < 2000; ++i) {
    const double b = std::ldexp(rng.uniform(-1, 1), static_cast<int>(rng.range(-500, 500)));
    const double c = std::ldexp(rng.uniform(-1, 1), static_cast<int>(rng.range(-500, 500)));
    if (b == 0) continue;
    auto r = ex::quadratic(0, b, c);
    ASSERT_EQ(r.verdict, ex::QuadraticVerdict::linear);
    EXPECT_EQ(r.roots[0].f64, -c / b) << std::hexfloat << b << " " << c;
    EXPECT_EQ(r.roots[0].f80, -static_cast<long double>(c) / static_cast<long double>(b));
  }
}

TEST(Rounding, SquareRootsMatchIeeeSqrt) {
  // x² − c: roots ±√c, correctly rounded by IEEE sqrt in each format.
  graze::gen::Rng rng(11, 0);
  for (int i = 0; i < 2000; ++i) {
    const float cf = std::ldexp(static_cast<float>(rng.uniform(0.5, 1)), static_cast<int>(rng.range(-120, 120)));
    const double c = i % 2 ? static_cast<double>(cf)
                           : std::ldexp(rng.uniform(0.5, 1), static_cast<int>(rng.range(-1000, 1000)));
    auto r = ex::quadratic(1, 0, -c);
    ASSERT_EQ(r.verdict, ex::QuadraticVerdict::two);
    EXPECT_EQ(r.roots[1].f64, std::sqrt(c)) << std::hexfloat << c;
    EXPECT_EQ(r.roots[0].f64, -std::sqrt(c));
    EXPECT_EQ(r.roots[1].f80, std::sqrt(static_cast<long double>(c)));
    if (i % 2) { EXPECT_EQ(r.roots[1].f32, std::sqrt(cf)); }
  }
}

TEST(Rounding, BeyondTheRangeIsInfinity) {
  // −c/b = 1e300 · 2^1074 ≈ 2^2070: infinite in f32 and f64, finite in f80.
  auto r = ex::quadratic(0, std::numeric_limits<double>::denorm_min(), -1e300);
  EXPECT_EQ(r.roots[0].f64, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.roots[0].f32, std::numeric_limits<float>::infinity());
  EXPECT_EQ(r.roots[0].f80, std::ldexp(static_cast<long double>(1e300), 1074));
}

TEST(Rounding, BelowTheRangeIsZeroWithItsSign) {
  auto r = ex::quadratic(0, 1e300, -1e-300);  // root 1e-600
  EXPECT_EQ(r.roots[0].f64, 0.0);
  EXPECT_FALSE(std::signbit(r.roots[0].f64));
  EXPECT_EQ(r.roots[0].f80, static_cast<long double>(1e-300) / static_cast<long double>(1e300));
  auto s = ex::quadratic(0, 1e300, 1e-300);  // root −1e-600
  EXPECT_TRUE(std::signbit(s.roots[0].f64));
}

TEST(Rounding, SubnormalResultsAreCorrectlyRounded) {
  graze::gen::Rng rng(13, 0);
  for (int i = 0; i < 500; ++i) {
    const double b = std::ldexp(rng.uniform(0.5, 1), static_cast<int>(rng.range(1, 60)));
    const double c = -std::ldexp(rng.uniform(0.5, 1), static_cast<int>(rng.range(-1074, -1000)));
    auto r = ex::quadratic(0, b, c);
    EXPECT_EQ(r.roots[0].f64, -c / b) << std::hexfloat << b << " " << c;
  }
}

TEST(Rounding, MaxPlusHalfUlpOverflows) {
  // 2·max − … : t = max + ulp(max)/2 exactly, the overflow threshold: ties
  // go to infinity (max's significand is odd).
  const double mx = std::numeric_limits<double>::max();
  const double half_ulp = std::ldexp(1.0, 1023 - 53);
  auto r = plane_t(-mx, -half_ulp);
  EXPECT_EQ(r.t.f64, std::numeric_limits<double>::infinity());
  auto s = plane_t(-mx, -half_ulp * (1 - 0x1p-20));
  EXPECT_EQ(s.t.f64, mx);
}

TEST(HexParsing, ExactAndInexact) {
  EXPECT_EQ(ex::parse_hex_double("0x1.8p+1").value, 3.0);
  EXPECT_EQ(ex::parse_hex_double("-0x1p-1074").value, -std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(std::signbit(ex::parse_hex_double("-0x0p+0").value));
  EXPECT_FALSE(ex::parse_hex_double("0x1p-1075").ok);
  EXPECT_FALSE(ex::parse_hex_double("0x1.00000000000001p+0").ok);
  EXPECT_FALSE(ex::parse_hex_double("0x1p+1024").ok);
  EXPECT_FALSE(ex::parse_hex_double("nan").ok);
  EXPECT_FALSE(ex::parse_hex_double("1.5").ok);
  EXPECT_FALSE(ex::parse_hex_double("0x1.8p+1junk").ok);
}

}  // namespace
