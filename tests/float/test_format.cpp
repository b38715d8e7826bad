// Ordinals, ulp distances and evenness, typed over the three formats.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "num/format.hpp"

namespace {

using graze::fp::from_ordinal;
using graze::fp::is_even_significand;
using graze::fp::ordinal;
using graze::fp::ulp_distance;

template <class T>
class Format : public ::testing::Test {};
using Types = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(Format, Types);

TYPED_TEST(Format, NeighboursAreOneApart) {
  using T = TypeParam;
  for (T x : {T(1), T(-1), T(0.1), std::numeric_limits<T>::min(), std::numeric_limits<T>::denorm_min(),
              T(1e30), -std::numeric_limits<T>::max() / 2}) {
    EXPECT_EQ(ulp_distance(x, std::nextafter(x, std::numeric_limits<T>::infinity())), 1u) << x;
    EXPECT_EQ(ulp_distance(x, std::nextafter(x, -std::numeric_limits<T>::infinity())), 1u) << x;
  }
}

TYPED_TEST(Format, SignedZerosCoincide) {
  using T = TypeParam;
  EXPECT_EQ(ordinal(T(0)), ordinal(-T(0)));
  EXPECT_EQ(ulp_distance(-std::numeric_limits<T>::denorm_min(), std::numeric_limits<T>::denorm_min()), 2u);
}

TYPED_TEST(Format, InfinityIsOnePastMax) {
  using T = TypeParam;
  EXPECT_EQ(ulp_distance(std::numeric_limits<T>::max(), std::numeric_limits<T>::infinity()), 1u);
}

TYPED_TEST(Format, SubnormalToNormalIsContinuous) {
  using T = TypeParam;
  const T mn = std::numeric_limits<T>::min();
  EXPECT_EQ(ulp_distance(std::nextafter(mn, T(0)), mn), 1u);
}

TYPED_TEST(Format, OrdinalRoundTrips) {
  using T = TypeParam;
  for (T x : {T(1), T(-3.5), std::numeric_limits<T>::denorm_min(), -std::numeric_limits<T>::min(),
              std::numeric_limits<T>::max(), T(0), std::numeric_limits<T>::infinity()}) {
    T y = from_ordinal<T>(ordinal(x));
    EXPECT_EQ(x, y);
  }
}

TYPED_TEST(Format, OrdinalOrdersLikeTheReals) {
  using T = TypeParam;
  T v[] = {-std::numeric_limits<T>::infinity(), T(-2), T(-1), -std::numeric_limits<T>::denorm_min(), T(0),
           std::numeric_limits<T>::denorm_min(), T(0.5), T(1), std::numeric_limits<T>::max()};
  for (std::size_t i = 1; i < std::size(v); ++i) EXPECT_LT(ordinal(v[i - 1]), ordinal(v[i]));
}

TYPED_TEST(Format, EvenSignificand) {
  using T = TypeParam;
  const T one = T(1), next = std::nextafter(one, T(2));
  EXPECT_TRUE(is_even_significand(one));
  EXPECT_FALSE(is_even_significand(next));
  EXPECT_TRUE(is_even_significand(std::nextafter(next, T(2))));
  EXPECT_FALSE(is_even_significand(std::numeric_limits<T>::denorm_min()));
  EXPECT_TRUE(is_even_significand(T(2) * std::numeric_limits<T>::denorm_min()));
  EXPECT_FALSE(is_even_significand(std::numeric_limits<T>::max()));
}

}  // namespace
