// The oracle's verdicts and roots for spheres, quadrics and quadratics, on
// cases whose answers are stated by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "exact/oracle.hpp"

namespace {

namespace ex = graze::exact;
using V = ex::RayVerdict;
using QV = ex::QuadraticVerdict;

ex::RayQuadricResult sphere(std::array<double, 3> o, std::array<double, 3> d, std::array<double, 3> c, double r) {
  ex::SphereInput in{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, {c[0], c[1], c[2]}, r};
  return ex::sphere(in);
}

ex::RayQuadricResult quadric(std::array<double, 3> o, std::array<double, 3> d, std::array<double, 10> k) {
  ex::QuadricInput in{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, {}};
  for (int i = 0; i < 10; ++i) in.coef[i] = k[i];
  return ex::quadric(in);
}

TEST(SphereOracle, HeadOnHitTakesTheNearRoot) {
  auto r = sphere({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 4.0);
  EXPECT_EQ(r.root_count, 2);
  EXPECT_EQ(r.roots[1].f64, 6.0);
}

TEST(SphereOracle, UnnormalisedDirectionScalesT) {
  auto r = sphere({0, 0, -5}, {0, 0, 4}, {0, 0, 0}, 1);
  EXPECT_EQ(r.t.f64, 1.0);
}

TEST(SphereOracle, ExactTangent) {
  // The line x = 0, y = 1 touches the unit sphere at z = 0.
  auto r = sphere({0, 1, -5}, {0, 0, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(r.verdict, V::tangent);
  EXPECT_EQ(r.t.f64, 5.0);
  EXPECT_TRUE(std::isinf(r.cancellation_bits));
  EXPECT_EQ(r.grazing, 0.0);
}

TEST(SphereOracle, TangentAtAnIrrationalLookingDistance) {
  // 3-4-5: centre (0, 0, 0), r = 5, the line y = 5 (perpendicular distance 5).
  auto r = sphere({-3, 5, 4}, {3, 0, -4}, {0, 0, 0}, 5);
  EXPECT_EQ(r.verdict, V::tangent);
  EXPECT_EQ(r.t.f64, 1.0);
}

TEST(SphereOracle, MissBesideAndBehind) {
  EXPECT_EQ(sphere({0, 2, -5}, {0, 0, 1}, {0, 0, 0}, 1).verdict, V::miss);
  auto behind = sphere({0, 0, 5}, {0, 0, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(behind.verdict, V::miss);
  EXPECT_EQ(behind.root_count, 2);  // both roots negative
  EXPECT_FALSE(behind.has_t);
}

TEST(SphereOracle, OriginInsideTakesTheFarRoot) {
  auto r = sphere({0, 0, 0.5}, {0, 0, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 0.5);
}

TEST(SphereOracle, OriginOnTheSurfaceIsAHitAtZero) {
  auto in = sphere({0, 0, -1}, {0, 0, 1}, {0, 0, 0}, 1);  // going in
  EXPECT_EQ(in.verdict, V::hit);
  EXPECT_EQ(in.t.f64, 0.0);
  auto out = sphere({0, 0, 1}, {0, 0, 1}, {0, 0, 0}, 1);  // going out: roots −2 and 0
  EXPECT_EQ(out.verdict, V::hit);
  EXPECT_EQ(out.t.f64, 0.0);
}

TEST(SphereOracle, OneUlpOffTheSurface) {
  // Origin 1 ulp outside the unit sphere on the z axis, going out: miss.
  auto r = sphere({0, 0, std::nextafter(1.0, 2.0)}, {0, 0, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(r.verdict, V::miss);
  auto s = sphere({0, 0, std::nextafter(1.0, 0.0)}, {0, 0, 1}, {0, 0, 0}, 1);  // inside: hit at 2^-53
  EXPECT_EQ(s.verdict, V::hit);
  EXPECT_EQ(s.t.f64, 0x1p-53);
}

TEST(SphereOracle, HugeAndTinyExponents) {
  const double big = 0x1p+900, small = 0x1p-900;
  auto r = sphere({0, 0, -5 * big}, {0, 0, 1}, {0, 0, 0}, big);
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 4 * big);
  auto s = sphere({0, 0, -5 * small}, {0, 0, 1}, {0, 0, 0}, small);
  EXPECT_EQ(s.t.f64, 4 * small);
  auto u = sphere({0, 0, -5 * small}, {0, 0, big}, {0, 0, 0}, small);  // t = 4 small / big
  EXPECT_EQ(u.t.f64, 0.0);                // 2^-1798 is below the double range
  EXPECT_EQ(u.t.f80, 4.0L * std::ldexp(1.0L, -1800));
}

TEST(SphereOracle, GrazingIsTheRelativeDistanceFromTangency) {
  EXPECT_DOUBLE_EQ(sphere({0, 2, -5}, {0, 0, 1}, {0, 0, 0}, 1).grazing, 1.0);
  EXPECT_DOUBLE_EQ(sphere({0, 0.5, -5}, {0, 0, 1}, {0, 0, 0}, 1).grazing, -0.5);
  // y = 1 + 2^-40: (h − r)/r = 2^-40 exactly.
  EXPECT_DOUBLE_EQ(sphere({0, 1 + 0x1p-40, -5}, {0, 0, 1}, {0, 0, 0}, 1).grazing, 0x1p-40);
}

TEST(SphereOracle, CancellationOfTheDiscriminant) {
  // b = −10, b² = 100, 4ac = 96, Δ = 4: log2(100/4) bits.
  EXPECT_DOUBLE_EQ(sphere({0, 0, -5}, {0, 0, 1}, {0, 0, 0}, 1).cancellation_bits, std::log2(25.0));
}

TEST(QuadricOracle, SphereAsQuadricAgrees) {
  // x² + y² + z² − 1 (A = D = F = 1, K = −1).
  auto r = quadric({0, 0, -5}, {0, 0, 1}, {1, 0, 0, 1, 0, 1, 0, 0, 0, -1});
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 4.0);
}

TEST(QuadricOracle, CylinderAlongItsAxis) {
  // x² + y² = 1, ray along z: a = 0, b = 0. Outside: miss; on it: on-surface.
  EXPECT_EQ(quadric({2, 0, 0}, {0, 0, 1}, {1, 0, 0, 1, 0, 0, 0, 0, 0, -1}).verdict, V::miss);
  EXPECT_EQ(quadric({0.5, 0, 0}, {0, 0, 1}, {1, 0, 0, 1, 0, 0, 0, 0, 0, -1}).verdict, V::miss);
  auto on = quadric({1, 0, 7}, {0, 0, -1}, {1, 0, 0, 1, 0, 0, 0, 0, 0, -1});
  EXPECT_EQ(on.verdict, V::on_surface);
  EXPECT_EQ(on.t.f64, 0.0);
}

TEST(QuadricOracle, ConeAlongAGenerator) {
  // x² + y² − z² = 0 and the ray (s, 0, s) + t (1, 0, 1): a = b = c = 0.
  EXPECT_EQ(quadric({2, 0, 2}, {1, 0, 1}, {1, 0, 0, 1, 0, -1, 0, 0, 0, 0}).verdict, V::on_surface);
  // Parallel to the generator, offset: a = 0, linear root. o = (2, 0, 3):
  // (2 + t)² − (3 + t)² = −5 − 2t = 0 → t = −2.5: behind.
  auto behind = quadric({2, 0, 3}, {1, 0, 1}, {1, 0, 0, 1, 0, -1, 0, 0, 0, 0});
  EXPECT_EQ(behind.verdict, V::miss);
  EXPECT_EQ(behind.root_count, 1);
  EXPECT_EQ(behind.roots[0].f64, -2.5);
  // o = (3, 0, 2): 9 + 6t − 4 − 4t = 5 + 2t... a = 0, b = 2(3 − 2) = 2, c = 5: t = −2.5 too; use (−3, 0, 2)
  // (−3 + t)² − (2 + t)² = 5 − 10 t → t = 0.5.
  auto ahead = quadric({-3, 0, 2}, {1, 0, 1}, {1, 0, 0, 1, 0, -1, 0, 0, 0, 0});
  EXPECT_EQ(ahead.verdict, V::hit);
  EXPECT_EQ(ahead.t.f64, 0.5);
}

TEST(QuadricOracle, ParaboloidAlongItsAxisIsLinear) {
  // z = x² + y² (A = D = 1, J = −1), ray from (0, 0, −3) up: t = 3.
  auto r = quadric({0, 0, -3}, {0, 0, 1}, {1, 0, 0, 1, 0, 0, 0, 0, -1, 0});
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 3.0);
  EXPECT_TRUE(std::isnan(r.cancellation_bits));
}

TEST(QuadricOracle, PlaneAsDegenerateQuadric) {
  // x + y + z − 3 = 0, ray from the origin along (1, 1, 1): t = 1.
  auto r = quadric({0, 0, 0}, {1, 1, 1}, {0, 0, 0, 0, 0, 0, 1, 1, 1, -3});
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 1.0);
  // Parallel to it: a = b = 0, c ≠ 0.
  EXPECT_EQ(quadric({0, 0, 0}, {1, -1, 0}, {0, 0, 0, 0, 0, 0, 1, 1, 1, -3}).verdict, V::miss);
  // In it: on-surface.
  EXPECT_EQ(quadric({3, 0, 0}, {1, -1, 0}, {0, 0, 0, 0, 0, 0, 1, 1, 1, -3}).verdict, V::on_surface);
}

TEST(QuadricOracle, CrossTermsAreUsed) {
  // xy − 1 = 0 (B = 1): the ray (t, t, 0) meets it at t = 1.
  auto r = quadric({0, 0, 0}, {1, 1, 0}, {0, 1, 0, 0, 0, 0, 0, 0, 0, -1});
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 1.0);
  // xz − 1 = 0 (C is the xz term): the ray (t, 0, t).
  auto s = quadric({0, 0, 0}, {1, 0, 1}, {0, 0, 1, 0, 0, 0, 0, 0, 0, -1});
  EXPECT_EQ(s.t.f64, 1.0);
  // yz − 4 = 0 (E): the ray (0, t, t): t = 2.
  auto u = quadric({0, 0, 0}, {0, 1, 1}, {0, 0, 0, 0, 1, 0, 0, 0, 0, -4});
  EXPECT_EQ(u.t.f64, 2.0);
}

TEST(QuadricOracle, NegativeLeadingCoefficient) {
  // −(x² + y² + z²) + 1: the same sphere with every sign flipped.
  auto r = quadric({0, 0, -5}, {0, 0, 1}, {-1, 0, 0, -1, 0, -1, 0, 0, 0, 1});
  EXPECT_EQ(r.verdict, V::hit);
  EXPECT_EQ(r.t.f64, 4.0);
  EXPECT_EQ(r.roots[0].f64, 4.0);
  EXPECT_EQ(r.roots[1].f64, 6.0);
}

TEST(QuadraticOracle, EveryVerdict) {
  auto two = ex::quadratic(1, -3, 2);
  EXPECT_EQ(two.verdict, QV::two);
  EXPECT_EQ(two.roots[0].f64, 1.0);
  EXPECT_EQ(two.roots[1].f64, 2.0);
  auto one = ex::quadratic(1, 2, 1);
  EXPECT_EQ(one.verdict, QV::one);
  EXPECT_EQ(one.roots[0].f64, -1.0);
  EXPECT_EQ(ex::quadratic(1, 0, 1).verdict, QV::none);
  auto lin = ex::quadratic(0, 2, 1);
  EXPECT_EQ(lin.verdict, QV::linear);
  EXPECT_EQ(lin.roots[0].f64, -0.5);
  EXPECT_EQ(ex::quadratic(0, 0, 1).verdict, QV::degenerate);
  EXPECT_EQ(ex::quadratic(0, 0, 0).verdict, QV::degenerate);
}

TEST(QuadraticOracle, KahansDiscriminantExample) {
  // Kahan (2004): a = 94906265.625, b = −2·94906267, c = 94906268.375.
  // With m = 94906267 and δ = 1.375, a = m − δ, c = m + δ: Δ/4 = m² − (m² −
  // δ²) = δ², so the roots are (m ± δ)/a: exactly 1 and c/a.
  const double a = 94906265.625, b = -2 * 94906267.0, c = 94906268.375;
  auto r = ex::quadratic(a, b, c);
  EXPECT_EQ(r.verdict, QV::two);
  EXPECT_EQ(r.roots[0].f64, 1.0);
  EXPECT_EQ(r.roots[1].f64, c / a);  // IEEE division is correctly rounded
  // Δ = 4δ² against b² = 4m²: log2(m²/δ²) bits cancel.
  EXPECT_NEAR(r.cancellation_bits, 2 * std::log2(94906267.0 / 1.375), 1e-9);
}

TEST(QuadraticOracle, NegativeLeadingCoefficientOrdersRoots) {
  auto r = ex::quadratic(-1, 0, 4);  // −x² + 4: ±2
  EXPECT_EQ(r.roots[0].f64, -2.0);
  EXPECT_EQ(r.roots[1].f64, 2.0);
}

TEST(QuadraticOracle, HugeCoefficients) {
  // 1e300 (x − 1)(x − 2): b² = 9e600 is far beyond double; exactly fine.
  auto r = ex::quadratic(0x1p+996, -3 * 0x1p+996, 2 * 0x1p+996);
  EXPECT_EQ(r.verdict, QV::two);
  EXPECT_EQ(r.roots[0].f64, 1.0);
  EXPECT_EQ(r.roots[1].f64, 2.0);
}

TEST(HerbieExpression, QuadpAndQuadm) {
  // x² − 3x + 2: (3 ± 1)/2.
  EXPECT_EQ(ex::herbie_quadratic(1, -3, 2, +1)->f64, 2.0);
  EXPECT_EQ(ex::herbie_quadratic(1, -3, 2, -1)->f64, 1.0);
  // a < 0: −x² + 3x − 2: quadp = (−3 + 1)/(−2) = 1, quadm = 2.
  EXPECT_EQ(ex::herbie_quadratic(-1, 3, -2, +1)->f64, 1.0);
  EXPECT_EQ(ex::herbie_quadratic(-1, 3, -2, -1)->f64, 2.0);
  EXPECT_FALSE(ex::herbie_quadratic(1, 0, 1, +1).has_value());  // Δ < 0
  EXPECT_FALSE(ex::herbie_quadratic(0, 1, 1, +1).has_value());  // a = 0
  EXPECT_EQ(ex::herbie_quadratic(1, 2, 1, -1)->f64, -1.0);      // Δ = 0
}

TEST(HerbieExpression, IrrationalValueMatchesSqrt) {
  // x² − 2: quadp = √8/2 = √2.
  EXPECT_EQ(ex::herbie_quadratic(1, 0, -2, +1)->f64, std::sqrt(2.0));
  EXPECT_EQ(ex::herbie_quadratic(1, 0, -2, -1)->f64, -std::sqrt(2.0));
}

}  // namespace

namespace {

// Regression (found by the fast-vs-reference test): the reference rounded
// h²/r² to 64 bits and then to 53, which gave 0x1.a6fcd9a599ad4p+1 here; the
// exact value rounds once to 0x1.a6fcd9a599ad3p+1 (checked with a 53-bit MPFR
// rounding of the exact rational). With x = h²/r², e = x − 1 is exact in
// the same binade, and the grazing parameter is e / (√x + 1).
TEST(Regression, GrazingRoundsOnceNotTwice) {
  ex::SphereInput in{{-0x1.3b4304d4d9dap+3, 0x1.ec7db9955632p+0, 0x1.e85e2c276be5cp+3},
                     {0x1.5ab2beb265469p+3, -0x1.61980d3a751e5p+1, -0x1.23d961b749569p+4},
                     {0x1.a6e51a7c463p-3, 0x1.1ba4d699e979cp+1, -0x1.a245a7e8835e8p+1},
                     0x1.b71f4d4fa0ee1p+0};
  const double x = 0x1.a6fcd9a599ad3p+1;
  const double expected = (x - 1) / (std::sqrt(x) + 1);
  EXPECT_EQ(ex::sphere(in, ex::kF64, ex::Method::reference).grazing, expected);
  EXPECT_EQ(ex::sphere(in, ex::kF64, ex::Method::integer).grazing, expected);
}

// The filtered method answers, itself, an origin a few ulps off a sphere
// whose centre is not a short binary number (c = |o − centre|² − r² cancels
// in its terms: the small root needs c to its own precision) and a sphere
// 2^40 away (h² − ac cancels by ~80 bits: Δ' by Lagrange's identity): its
// counters for the roots and the figures move, not the exact stage's, and
// every answer equals the integer method's (the exact integers).
std::pair<unsigned long long, unsigned long long> decisions(const char* name) {
  for (const auto& d : ex::decision_counts())
    if (d.name == std::string(name)) return {d.filtered, d.exact};
  ADD_FAILURE() << "no decision " << name;
  return {0, 0};
}
void expect_filtered_alone(const ex::SphereInput& in) {
  const auto roots0 = decisions("quadric.roots"), figures0 = decisions("quadric.figures");
  const ex::RayQuadricResult f = ex::sphere(in, ex::kAllFormats, ex::Method::filtered);
  const auto roots1 = decisions("quadric.roots"), figures1 = decisions("quadric.figures");
  EXPECT_EQ(roots1.first - roots0.first, 1u);
  EXPECT_EQ(roots1.second, roots0.second);
  EXPECT_EQ(figures1.first - figures0.first, 1u);
  EXPECT_EQ(figures1.second, figures0.second);
  const ex::RayQuadricResult e = ex::sphere(in, ex::kAllFormats, ex::Method::integer);
  EXPECT_EQ(f.verdict, e.verdict);
  ASSERT_EQ(f.root_count, 2);
  ASSERT_EQ(e.root_count, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(f.roots[i].f32, e.roots[i].f32) << i;
    EXPECT_EQ(f.roots[i].f64, e.roots[i].f64) << i;
    EXPECT_EQ(f.roots[i].f80, e.roots[i].f80) << i;
  }
  EXPECT_EQ(f.t.f64, e.t.f64);
  EXPECT_EQ(f.cancellation_bits, e.cancellation_bits);
  EXPECT_EQ(f.grazing, e.grazing);
}
TEST(SphereFilter, AnswersAnOriginNearTheSurfaceItself) {
  // The surface point centre + r (0.6, 0, 0.8), the origin 3 ulps outside
  // it in x, the ray inwards: roots ~1e-16 and ~1.2.
  const double cx = 0x1.999999999999ap-4, cy = 0x1.999999999999ap-3, cz = 0x1.3333333333333p-2, r = 0.5;
  const double px = cx + 0.6 * r, pz = cz + 0.8 * r;
  ex::SphereInput in{{std::nextafter(std::nextafter(std::nextafter(px, 1.0), 1.0), 1.0), cy, pz}, {-0.6, 0, -0.8},
                     {cx, cy, cz}, r};
  const auto e = ex::sphere(in, ex::kF64, ex::Method::integer);
  ASSERT_EQ(e.verdict, V::hit);
  EXPECT_LT(std::fabs(e.roots[0].f64), 0x1p-40);  // the near root, a few ulps of x away
  expect_filtered_alone(in);
}
// Through the centre from 2^-50 outside the unit sphere: roots 2^-50 and
// 2 + 2^-50, grazing −1 (the line's distance 0): 1 + e is an error-free 0.
TEST(SphereFilter, AnswersALineThroughTheCentreItself) {
  ex::SphereInput in{{0, 0, -(1 + 0x1p-50)}, {0, 0, 1}, {0, 0, 0}, 1};
  const auto f = ex::sphere(in, ex::kAllFormats, ex::Method::filtered);
  EXPECT_EQ(f.roots[0].f64, 0x1p-50);
  EXPECT_EQ(f.roots[1].f64, 2 + 0x1p-50);
  EXPECT_EQ(f.grazing, -1.0);
  expect_filtered_alone(in);
}
// A quadratic beyond the filter's range, scaled into it: 2^600 t² −
// 3·2^300 t + 2 = (y² − 3y + 2) for t = 2^-300 y, roots 2^-300 and 2^-299
// (f64 and f80; in f32 they underflow, so f32 is not asked: the exact stage
// would answer it). Filtered by its own stage, and equal to the hand values.
TEST(QuadraticFilter, ScalesCoefficientsBeyondItsRangeIntoIt) {
  const unsigned formats = ex::kF64 | ex::kF80;
  const auto roots0 = decisions("quadric.roots");
  const auto f = ex::quadratic(0x1p600, -0x3p300, 2, formats, ex::Method::filtered);
  const auto roots1 = decisions("quadric.roots");
  EXPECT_EQ(roots1.first - roots0.first, 1u);
  EXPECT_EQ(roots1.second, roots0.second);
  ASSERT_EQ(f.verdict, QV::two);
  EXPECT_EQ(f.roots[0].f64, 0x1p-300);
  EXPECT_EQ(f.roots[1].f64, 0x1p-299);
  EXPECT_EQ(f.roots[0].f80, 0x1p-300L);
  EXPECT_EQ(f.roots[1].f80, 0x1p-299L);
  // The figures are those of y² − 3y + 2: b² = 9 against 4ac = 8, Δ = 1.
  EXPECT_EQ(f.cancellation_bits, std::log2(9.0));
  const auto r = ex::quadratic(0x1p600, -0x3p300, 2, formats, ex::Method::reference);
  EXPECT_EQ(f.cancellation_bits, r.cancellation_bits);
  EXPECT_EQ(f.grazing, r.grazing);
}
// Where the root is not a normal number of a format asked for (2^-300 in
// f32 underflows), the exact stage answers: +0 in f32.
TEST(QuadraticFilter, LeavesARootBeyondAFormatsRangeToTheExactStage) {
  const auto f = ex::quadratic(0x1p600, -0x3p300, 2, ex::kAllFormats, ex::Method::filtered);
  ASSERT_EQ(f.verdict, QV::two);
  EXPECT_EQ(f.roots[0].f32, 0.0f);
  EXPECT_FALSE(std::signbit(f.roots[0].f32));
  EXPECT_EQ(f.roots[0].f64, 0x1p-300);
}
// Regression (the libFuzzer harness): a x² + b x with a near the bottom of
// the normal range and the root −b/a near 2^355 (beyond binary32: +inf
// there). Every method gives the reference's roots in every format.
TEST(Regression, AQuadraticWithATinyLeadingCoefficientRoundsAsTheReference) {
  const double a = 0x1.69e6c00000041p-1017, b = -0x1.03da600696bc3p-661, c = 0;
  const auto r = ex::quadratic(a, b, c, ex::kAllFormats, ex::Method::reference);
  ASSERT_EQ(r.root_count, 2);
  for (ex::Method m : {ex::Method::integer, ex::Method::filtered}) {
    const auto f = ex::quadratic(a, b, c, ex::kAllFormats, m);
    ASSERT_EQ(f.root_count, 2) << ex::to_string(m);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(f.roots[i].f32, r.roots[i].f32) << ex::to_string(m) << " root " << i;
      EXPECT_EQ(f.roots[i].f64, r.roots[i].f64) << ex::to_string(m) << " root " << i << std::hexfloat << " " << f.roots[i].f64 << " " << r.roots[i].f64;
      EXPECT_EQ(f.roots[i].f80, r.roots[i].f80) << ex::to_string(m) << " root " << i << std::hexfloat << " " << f.roots[i].f80 << " " << r.roots[i].f80;
    }
  }
}
TEST(SphereFilter, AnswersASphereFarAwayItself) {
  ex::SphereInput in{{0, 0, 0}, {1, 0x1.5p-41, -0x1.3p-42}, {0x1p40 + 0.1, 0.3, -0.7}, 3.0};
  const auto e = ex::sphere(in, ex::kF64, ex::Method::integer);
  ASSERT_EQ(e.verdict, V::hit);
  expect_filtered_alone(in);
}

}  // namespace
