// The quadratic solvers, typed over f32, f64, f80. Expected values are
// stated by hand or come from the exact oracle (independent code).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "exact/oracle.hpp"
#include "num/format.hpp"
#include "float/quadratic.hpp"

namespace {

using namespace graze::fp;

template <class T>
class Solvers : public ::testing::Test {};
using Types = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(Solvers, Types);

template <class T>
using Solver = Roots<T> (*)(T, T, T);
template <class T>
std::vector<Solver<T>> all_solvers() {
  return {&quadratic_textbook<T>, &quadratic_stable<T>, &quadratic_fma<T>, &quadratic_robust<T>};
}

TYPED_TEST(Solvers, SmallIntegerRootsAreExact) {
  using T = TypeParam;
  for (auto solve : all_solvers<T>()) {
    auto r = solve(T(1), T(-3), T(2));
    ASSERT_EQ(r.count, 2);
    EXPECT_EQ(r.root[0], T(1));
    EXPECT_EQ(r.root[1], T(2));
  }
}

TYPED_TEST(Solvers, NoRealRoots) {
  using T = TypeParam;
  for (auto solve : all_solvers<T>()) EXPECT_EQ(solve(T(1), T(0), T(1)).count, 0);
}

TYPED_TEST(Solvers, DoubleRoot) {
  using T = TypeParam;
  for (auto solve : all_solvers<T>()) {
    auto r = solve(T(1), T(2), T(1));
    ASSERT_GE(r.count, 1);
    EXPECT_EQ(r.root[0], T(-1));
  }
}

TYPED_TEST(Solvers, LinearWhenAIsZero) {
  using T = TypeParam;
  for (auto solve : all_solvers<T>()) {
    auto r = solve(T(0), T(2), T(1));
    ASSERT_EQ(r.count, 1);
    EXPECT_EQ(r.root[0], T(-0.5));
    EXPECT_EQ(solve(T(0), T(0), T(1)).count, 0);
  }
}

// The root of smaller magnitude of x² − 2^k x + 1 is ≈ 2^-k: the textbook
// formula loses it to cancellation, the stable form keeps it.
TYPED_TEST(Solvers, StableKeepsTheSmallRoot) {
  using T = TypeParam;
  const int k = std::numeric_limits<T>::digits / 2 + 4;
  const T b = -std::ldexp(T(1), k);
  auto exact = graze::exact::quadratic(1, static_cast<double>(b), 1);
  const T small = exact.roots[0].template get<T>();
  auto tb = quadratic_textbook(T(1), b, T(1));
  auto st = quadratic_stable(T(1), b, T(1));
  EXPECT_GT(ulp_distance(tb.root[0], small), 1000u);
  EXPECT_LE(ulp_distance(st.root[0], small), 2u);
}

TYPED_TEST(Solvers, RobustSurvivesHugeCoefficients) {
  using T = TypeParam;
  const T s = std::ldexp(T(1), std::numeric_limits<T>::max_exponent - 4);
  auto r = quadratic_robust(s, T(-3) * s, T(2) * s);
  ASSERT_EQ(r.count, 2);
  EXPECT_EQ(r.root[0], T(1));
  EXPECT_EQ(r.root[1], T(2));
  // The other solvers overflow in b²: no roots or non-finite ones.
  auto t = quadratic_textbook(s, T(-3) * s, T(2) * s);
  EXPECT_TRUE(t.count == 0 || !std::isfinite(t.root[0]) || t.root[0] != T(1));
}

TYPED_TEST(Solvers, RobustSurvivesTinyCoefficients) {
  using T = TypeParam;
  const T s = std::ldexp(T(1), std::numeric_limits<T>::min_exponent + 2);
  auto r = quadratic_robust(s, T(-3) * s, T(2) * s);
  ASSERT_EQ(r.count, 2);
  EXPECT_EQ(r.root[0], T(1));
  EXPECT_EQ(r.root[1], T(2));
}

TYPED_TEST(Solvers, RobustHugeLinearTerm) {
  // a = c = 2^-e, b = 2^e: roots ≈ −2^-2e... and −2^2e, both representable
  // in T for e a quarter of the exponent range; b² would overflow.
  using T = TypeParam;
  const int e = std::numeric_limits<T>::max_exponent / 3;
  const T a = std::ldexp(T(1), -e), b = std::ldexp(T(1), e), c = a;
  auto r = quadratic_robust(a, b, c);
  ASSERT_EQ(r.count, 2);
  EXPECT_EQ(r.root[0], -std::ldexp(T(1), 2 * e));
  EXPECT_EQ(r.root[1], -std::ldexp(T(1), -2 * e));
}

TEST(SolversF64, KahanExampleNeedsTheFma) {
  // Kahan's example: exact roots 1 and c/a (see the oracle's test).
  const double a = 94906265.625, b = -2 * 94906267.0, c = 94906268.375;
  auto f = quadratic_fma(a, b, c);
  ASSERT_EQ(f.count, 2);
  EXPECT_LE(ulp_distance(f.root[0], 1.0), 4u);
  EXPECT_LE(ulp_distance(f.root[1], c / a), 4u);
  auto t = quadratic_textbook(a, b, c);
  // The naive Δ is off by its whole size: the roots lose half their digits.
  const bool lost = t.count < 2 || ulp_distance(t.root[0], 1.0) > 1000u;
  EXPECT_TRUE(lost);
}

TYPED_TEST(Solvers, HerbieExpressionsOnAnEasyCase) {
  using T = TypeParam;
  EXPECT_EQ(quadratic_herbie_quadp(T(1), T(-3), T(2)), T(2));
  EXPECT_EQ(quadratic_herbie_quadm(T(1), T(-3), T(2)), T(1));
  EXPECT_TRUE(std::isnan(quadratic_herbie_quadp(T(1), T(0), T(1))));
}

TYPED_TEST(Solvers, DifferenceOfProductsIsAccurate) {
  using T = TypeParam;
  // (1 + u)(1 − u) − 1 = −u² exactly, u = 2^-(p/2 + 1): the naive form gives 0
  // or a rounding error, Kahan's form the exact value.
  const int p = std::numeric_limits<T>::digits;
  const T u = std::ldexp(T(1), -(p / 2 + 1));
  EXPECT_EQ(difference_of_products(T(1) + u, T(1) - u, T(1), T(1)), -u * u);
}

}  // namespace
