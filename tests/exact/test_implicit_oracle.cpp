// The implicit family's exact oracle on hand-stated cases: a torus with
// axis z, R = 2, r = 1, at the origin. A line x = X0, z = 0 along y meets it
// where u = X0² + y² solves (u + 3)² − 16u = (u − 1)(u − 9) = 0.
#include <gtest/gtest.h>
#include <gmpxx.h>

#include <cmath>

#include "exact/oracle.hpp"

using namespace graze::exact;

namespace {

ImplicitInput torus(double ox, double oy, double oz, double dx, double dy, double dz) {
  ImplicitInput in;
  in.o[0] = ox, in.o[1] = oy, in.o[2] = oz;
  in.d[0] = dx, in.d[1] = dy, in.d[2] = dz;
  in.shape = ImplicitShape::torus;
  in.axis = 2;
  in.R = 2;
  in.r = 1;
  return in;
}

// x rounds correctly (to nearest) to d exactly when x lies between d's
// rounding midpoints; `above(m)` says whether the root is above m, decided
// exactly by the test's own formula.
template <class Above> void expect_correctly_rounded(double d, Above above) {
  const mpq_class lo = (mpq_class(d) + mpq_class(std::nextafter(d, -INFINITY))) / 2;
  const mpq_class hi = (mpq_class(d) + mpq_class(std::nextafter(d, INFINITY))) / 2;
  EXPECT_TRUE(above(lo)) << d;
  EXPECT_FALSE(above(hi)) << d;
}

}  // namespace

TEST(ImplicitOracle, AHeadOnTorusHitHasFourRationalRoots) {
  const ImplicitResult r = implicit(torus(-10, 0, 0, 1, 0, 0));
  EXPECT_EQ(r.verdict, RayVerdict::hit);
  ASSERT_EQ(r.roots.size(), 4u);
  const double expected[] = {7, 9, 11, 13};  // x = −3, −1, 1, 3
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.roots[i].f64, expected[i]);
    EXPECT_EQ(r.roots[i].f32, static_cast<float>(expected[i]));
    EXPECT_EQ(r.roots[i].f80, expected[i]);
    EXPECT_EQ(r.multiplicities[i], 1);
  }
  EXPECT_EQ(r.t.f64, 7.0);
  EXPECT_EQ(r.degree, 4);
}

TEST(ImplicitOracle, ARayTangentToTheOuterEquatorHasADoubleRoot) {
  const ImplicitResult r = implicit(torus(3, -10, 0, 0, 1, 0));
  EXPECT_EQ(r.verdict, RayVerdict::tangent);
  EXPECT_EQ(r.t.f64, 10.0);
  EXPECT_EQ(r.multiplicity, 2);
  EXPECT_EQ(r.grazing, 0.0);
  EXPECT_TRUE(std::isinf(r.cancellation_bits));
}

TEST(ImplicitOracle, ARayAlongTheTopOfTheTubeHasTwoDoubleRoots) {
  // x = 0, z = r = 1: (|y| − 2)² + 1 = 1 only at y = ±2, touching twice.
  const ImplicitResult r = implicit(torus(0, -10, 1, 0, 1, 0));
  EXPECT_EQ(r.verdict, RayVerdict::tangent);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_EQ(r.roots[0].f64, 8.0);
  EXPECT_EQ(r.roots[1].f64, 12.0);
  EXPECT_EQ(r.multiplicities[0], 2);
  EXPECT_EQ(r.multiplicities[1], 2);
}

TEST(ImplicitOracle, ARayTangentToTheInnerEquatorHitsFirstElsewhere) {
  // x = 1 = R − r: u = 1 at y = 0 (double), u = 9 at y = ±√8 (simple).
  const ImplicitResult r = implicit(torus(1, -10, 0, 0, 1, 0));
  EXPECT_EQ(r.verdict, RayVerdict::hit);
  ASSERT_EQ(r.roots.size(), 3u);
  EXPECT_EQ(r.multiplicities[0], 1);
  EXPECT_EQ(r.multiplicities[1], 2);
  EXPECT_EQ(r.roots[1].f64, 10.0);
  // t = 10 − √8 is above m exactly when 10 − m > √8, i.e. (10 − m)² > 8 (m < 10).
  expect_correctly_rounded(r.t.f64, [](const mpq_class& m) { return (10 - m) * (10 - m) > 8; });
}

TEST(ImplicitOracle, ARayThroughTheHoleMisses) {
  const ImplicitResult r = implicit(torus(0, 0, -10, 0, 0, 1));
  EXPECT_EQ(r.verdict, RayVerdict::miss);
  EXPECT_FALSE(r.has_t);
  EXPECT_TRUE(r.roots.empty());
  EXPECT_GT(r.grazing, 0.0);  // a miss: the nearest pair of roots is complex
}

TEST(ImplicitOracle, ARayInTheTorusPlaneMeetsItFourTimesCorrectlyRounded) {
  // y = 1/2: x² = u − 1/4 with u = 1 or 9, so x = ±√(3/4), ±√(35/4); t = 10 + x.
  const ImplicitResult r = implicit(torus(-10, 0.5, 0, 1, 0, 0));
  ASSERT_EQ(r.roots.size(), 4u);
  const mpq_class squares[] = {mpq_class(35, 4), mpq_class(3, 4), mpq_class(3, 4), mpq_class(35, 4)};
  for (int i = 0; i < 4; ++i) {
    const bool below_ten = i < 2;
    expect_correctly_rounded(r.roots[i].f64, [&](const mpq_class& m) {
      const mpq_class x = m - 10;  // the root's x is above m − 10
      return below_ten ? (x < 0 && x * x > squares[i]) : (x < 0 || x * x < squares[i]);
    });
  }
}

TEST(ImplicitOracle, GrazingIsSignedAndScalesWithTheOffsetFromTangency) {
  // x = X0 = 3 + h: the critical point is y = 0 (t = 10), where
  // p = (X0² − 1)(X0² − 9) and p'' = 4X0² − 20, so g = 2p / (p'' · 10²).
  for (int k = 8; k <= 44; k += 4)
    for (double side : {-1.0, 1.0}) {
      const double h = side * std::ldexp(1.0, -k);
      const long double X0 = 3.0L + h;
      const long double expected =
          2 * (X0 * X0 - 1) * (h * (6 + static_cast<long double>(h))) / ((4 * X0 * X0 - 20) * 100);
      const ImplicitResult r = implicit(torus(3 + h, -10, 0, 0, 1, 0));
      EXPECT_EQ(r.verdict, side > 0 ? RayVerdict::miss : RayVerdict::hit) << k;
      EXPECT_NEAR(r.grazing / static_cast<double>(expected), 1.0, 1e-9) << "k " << k << " side " << side;
    }
}

TEST(ImplicitOracle, TheNamedTanglecubeIsExpandedWithTheExactConstant) {
  // Along the x axis at y = z = 0: x⁴ − 5x² + 59/5 = 0 has no real root
  // (discriminant 25 − 4·59/5 < 0) — but the polynomial's constant is
  // 59/5 exactly, not the double nearest 11.8.
  ImplicitInput in;
  in.o[0] = -10, in.o[1] = 0, in.o[2] = 0;
  in.d[0] = 1, in.d[1] = 0, in.d[2] = 0;
  in.shape = ImplicitShape::tanglecube;
  const auto p = implicit_polynomial(in);
  ASSERT_EQ(p.size(), 5u);
  // p(t) at t = 10 (x = 0) is the constant term of x⁴ − 5x² + 59/5.
  mpq_class at10 = 0, pw = 1;
  for (const auto& c : p) {
    at10 += mpq_class(c) * pw;
    pw *= 10;
  }
  EXPECT_EQ(at10, mpq_class(59, 5));
  EXPECT_EQ(implicit(in).verdict, RayVerdict::miss);
}

TEST(ImplicitOracle, ASurfaceOfDegreeSixIsSolved) {
  // x⁶ + (y/2)⁶ + (z/3)⁶ = 1 along x from −10: x = ±1 → t = 9 and 11.
  ImplicitInput in;
  in.o[0] = -10, in.o[1] = 0, in.o[2] = 0;
  in.d[0] = 1, in.d[1] = 0, in.d[2] = 0;
  in.shape = ImplicitShape::superellipsoid;
  in.radii[0] = 1, in.radii[1] = 2, in.radii[2] = 3;
  in.exponent = 6;
  const ImplicitResult r = implicit(in);
  EXPECT_EQ(r.degree, 6);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_EQ(r.roots[0].f64, 9.0);
  EXPECT_EQ(r.roots[1].f64, 11.0);
  // t = 10 is a critical point of order 6 (p = (t − 10)⁶ − 1): the local
  // model gives |g| = (6! · 1 / 6!)^(1/3) / 10² = 1/100, on the hit side.
  EXPECT_DOUBLE_EQ(r.grazing, -0.01);
}

TEST(ImplicitOracle, TermsSumRepeatedMonomialsAndAZeroPolynomialIsOnSurface) {
  // x² + y² + z² − 4 as terms, x² given twice as ½ + ½; and a ray lying in
  // the plane z = 0 given as terms [[1, 0, 0, 1]].
  const ImplicitTerm sphere[] = {{0.5, 2, 0, 0}, {0.5, 2, 0, 0}, {1, 0, 2, 0}, {1, 0, 0, 2}, {-4, 0, 0, 0}};
  ImplicitInput in;
  in.o[0] = -10, in.o[1] = 0, in.o[2] = 0;
  in.d[0] = 1, in.d[1] = 0, in.d[2] = 0;
  in.terms = sphere;
  in.term_count = 5;
  const ImplicitResult r = implicit(in);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_EQ(r.roots[0].f64, 8.0);
  EXPECT_EQ(r.roots[1].f64, 12.0);
  const ImplicitTerm plane[] = {{1, 0, 0, 1}};
  in.terms = plane;
  in.term_count = 1;
  const ImplicitResult on = implicit(in);
  EXPECT_EQ(on.verdict, RayVerdict::on_surface);
  EXPECT_EQ(on.t.f64, 0.0);
}

TEST(ImplicitOracle, AnOriginOnTheSurfaceIsARootAtZero) {
  const ImplicitResult r = implicit(torus(-3, 0, 0, 1, 0, 0));
  EXPECT_EQ(r.verdict, RayVerdict::hit);
  EXPECT_EQ(r.t.f64, 0.0);
  EXPECT_EQ(r.roots.size(), 4u);  // 0, 2, 4, 6
  EXPECT_EQ(r.roots[3].f64, 6.0);
}

TEST(ImplicitOracle, BadInputNamesTheField) {
  ImplicitInput in = torus(0, 0, 0, 1, 0, 0);
  in.R = 1;  // R = r
  EXPECT_THROW(implicit(in), BadInput);
  const ImplicitTerm deg7[] = {{1, 7, 0, 0}};
  ImplicitInput t = torus(0, 0, 0, 1, 0, 0);
  t.shape = ImplicitShape::terms;
  t.terms = deg7;
  t.term_count = 1;
  try {
    implicit(t);
    FAIL();
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("terms"), std::string::npos);
  }
}

TEST(ImplicitOracle, RegressionAnOriginOnTheSurfaceWithAHugeDirectionHasOneRootAhead) {
  // Found by fuzz/fuzz_implicit.cpp (its property was too strong, not the
  // oracle): o on the outer equator, d almost along the equator's tangent
  // with |d| = 2^759. p = t (c1 + c2 t + ...) with c1 ~ 2^-1041 and
  // c2 ~ 2^1518: the other root near 0 is at about −2^-2559, behind the
  // origin, and ahead the line stays outside (distance from the axis ≥ 3).
  ImplicitInput in = torus(0x1.8p+1, 0, 0, 0x0.0000002p-1022, 0x1.2p+759, -0x1.fedff8p+2);
  const ImplicitResult r = implicit(in);
  EXPECT_EQ(r.verdict, RayVerdict::hit);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(r.roots[0].f64, 0.0);
  EXPECT_EQ(r.multiplicities[0], 1);
}
