// The implicit-surface root finders and their number types, typed over
// f32, f64, f80, on a torus with axis z, R = 2, r = 1 at the origin (hit
// head-on from x = −10 it meets x = −3, −1, 1, 3: t = 7, 9, 11, 13).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "float/implicit.hpp"

namespace {

using namespace graze::fp;

template <class T> class ImplicitRoutines : public ::testing::Test {};
using Types = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(ImplicitRoutines, Types);

template <class T> Implicit<T> torus() {
  Implicit<T> s;
  s.kind = ImplicitKind::torus;
  s.axis = 2;
  s.R = 2;
  s.r = 1;
  s.bound_r = T(3 * 1.0625);
  s.degree = 4;
  return s;
}
template <class T> Ray<T> head_on() { return {{-10, 0, 0}, {1, 0, 0}}; }

template <class T> long ulps_apart(T a, T b) {
  long n = 0;
  while (a != b && n < 1000000) a = std::nextafter(a, b), ++n;
  return n;
}

}  // namespace

TYPED_TEST(ImplicitRoutines, TheFunctionIsTheTorusPolynomial) {
  using T = TypeParam;
  // At (3, 0, 0): q = 9 + 3 = 12, f = 144 − 16·9 = 0; at the origin f = 9.
  EXPECT_EQ(implicit_value<T>(torus<T>(), T(3), T(0), T(0)), T(0));
  EXPECT_EQ(implicit_value<T>(torus<T>(), T(0), T(0), T(0)), T(9));
}

TYPED_TEST(ImplicitRoutines, DualNumbersCarryTheDerivativeAlongTheRay) {
  using T = TypeParam;
  // Along x from −10: p(t) = (x² + 3)² − 16x², x = t − 10; p'(t) = 4x³ − 20x.
  const Dual<T> f = df_at(head_on<T>(), torus<T>(), T(8));  // x = −2
  EXPECT_EQ(f.v, T(49 - 64));
  EXPECT_EQ(f.d, T(-32 + 40));
}

TYPED_TEST(ImplicitRoutines, IntervalsEncloseTheExactResult) {
  using T = TypeParam;
  // 1/3 and 1/10 are not representable: their enclosures hold the
  // rationals, and so do a sum, a product and a square formed from them.
  const Interval<T> third = Lift<Interval<T>>::ratio(1, 3), tenth = Lift<Interval<T>>::ratio(1, 10);
  EXPECT_LT(third.lo * 3, T(1) + std::numeric_limits<T>::epsilon());
  EXPECT_LT(T(3) * third.lo, T(1));
  EXPECT_GT(T(3) * third.hi, T(1));
  EXPECT_LT(T(10) * tenth.lo, T(1));
  EXPECT_GT(T(10) * tenth.hi, T(1));
  const Interval<T> s = third + tenth, p = third * tenth, q = sqr(third - tenth);
  // 13/30, 1/30 and (7/30)² = 49/900, checked by cross-multiplication in T
  // where it is exact enough: each bound is at least an ulp away.
  EXPECT_LT(s.lo, T(13) / T(30));
  EXPECT_GT(s.hi, T(13) / T(30));
  EXPECT_LT(p.lo, T(1) / T(30));
  EXPECT_GT(p.hi, T(1) / T(30));
  EXPECT_LT(q.lo, T(49) / T(900));
  EXPECT_GT(q.hi, T(49) / T(900));
  // An even power of an interval across zero starts at zero.
  const Interval<T> across = sqr(Interval<T>{T(-1), T(2)});
  EXPECT_EQ(across.lo, T(0));
  EXPECT_GE(across.hi, T(4));
}

TYPED_TEST(ImplicitRoutines, EveryMethodFindsTheFirstRootHeadOn) {
  using T = TypeParam;
  const auto ray = head_on<T>();
  const auto s = torus<T>();
  long it = 0;
  auto expect_near_7 = [&](std::optional<T> t, long max_ulps, const char* what) {
    ASSERT_TRUE(t) << what;
    EXPECT_LE(ulps_apart(*t, T(7)), max_ulps) << what << " " << static_cast<double>(*t);
  };
  expect_near_7(implicit_closed_form(ray, s), 64, "closed-form");
  expect_near_7(implicit_newton(ray, s, it), 4, "newton");
  EXPECT_GT(it, 1);
  for (Refine how : {Refine::bisection, Refine::secant, Refine::regula_falsi})
    for (int steps : {64, 512}) expect_near_7(implicit_march(ray, s, steps, how, it), 4, "march");
  expect_near_7(implicit_interval(ray, s, it), 64, "interval");
  // Sphere tracing stops where |f| / λ ≤ ρ 2^-(p/2); the distance is then
  // at most λ / |∇f| (about 5.6 here) times that.
  for (bool relaxed : {false, true}) {
    const auto t = implicit_sphere_tracing(ray, s, relaxed, it);
    ASSERT_TRUE(t);
    EXPECT_NEAR(static_cast<double>(*t), 7.0, 8 * std::ldexp(3.2, -std::numeric_limits<T>::digits / 2));
    EXPECT_LE(*t, T(7));  // it approaches from outside
  }
  // By the exact distance (λ = 1) it stops within the tolerance itself.
  const auto t = implicit_sphere_tracing_sdf(ray, s, it);
  ASSERT_TRUE(t);
  EXPECT_NEAR(static_cast<double>(*t), 7.0, 1.01 * std::ldexp(3.1875, -std::numeric_limits<T>::digits / 2));
  EXPECT_LE(*t, T(7));
}

TYPED_TEST(ImplicitRoutines, MethodsCountTheirEvaluations) {
  using T = TypeParam;
  long it = -1;
  implicit_march(head_on<T>(), torus<T>(), 64, Refine::bisection, it);
  // The march reaches t = 7 from the ball's entry (t ≈ 6.8) in the first
  // step or two, then bisects a step of 6.4/64 to the last bit.
  EXPECT_GT(it, 10);
  EXPECT_LT(it, 64 + std::numeric_limits<T>::digits + 4);
  implicit_march(Ray<T>{{-10, 100, 0}, {1, 0, 0}}, torus<T>(), 64, Refine::bisection, it);
  EXPECT_EQ(it, 0);  // the ray misses the ball: f is never evaluated
}

TYPED_TEST(ImplicitRoutines, TheIntervalMethodAnswersAHitOnATangentRay) {
  using T = TypeParam;
  // Tangent to the outer equator at (3, 0, 0): a double root at t = 10,
  // where f ≥ 0 everywhere on the line. It may not call this a miss.
  long it = 0;
  const auto t = implicit_interval(Ray<T>{{3, -10, 0}, {0, 1, 0}}, torus<T>(), it);
  ASSERT_TRUE(t);
  // Near a double root the enclosure's overestimation (ε of the terms)
  // leaves boxes of width about √ε·scale holding 0: f32 answers 9.99.
  EXPECT_NEAR(static_cast<double>(*t), 10.0, 5e-2);
}

TYPED_TEST(ImplicitRoutines, TheQuarticSolverFindsFourSimpleRoots) {
  using T = TypeParam;
  // (x − 1)(x − 2)(x − 3)(x − 4) = x⁴ − 10x³ + 35x² − 50x + 24.
  const T c[5] = {24, -50, 35, -10, 1};
  T s[4];
  const int n = solve_quartic(c, s);
  ASSERT_EQ(n, 4);
  std::sort(s, s + 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(static_cast<double>(s[i]), i + 1.0, 1e-3);
}

TYPED_TEST(ImplicitRoutines, TheClosedFormDeclinesAboveDegreeFour) {
  using T = TypeParam;
  Implicit<T> s;
  s.kind = ImplicitKind::superellipsoid;
  s.n = 6;
  s.degree = 6;
  s.bound_r = 2;
  EXPECT_FALSE(implicit_closed_form(head_on<T>(), s));
}
