// The filter's arithmetic (exact/filter.hpp): what it may decide and what
// it must leave to the exact stage, on values whose answers are stated here.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "exact/filter.hpp"

namespace {

namespace flt = graze::exact::filter;
using flt::BV;

TEST(Filter, AnExactCancellationIsAnErrorFreeZero) {
  // 1 − 1 by 2Sum, and 3·0.1 − 0.1·3 by 2Prod: both exact, so both provably 0.
  EXPECT_EQ(flt::sign(flt::sum_exact(1.0, -1.0)), 0);
  EXPECT_EQ(flt::sign(flt::sub(flt::prod_exact(3.0, 0.1), flt::prod_exact(0.1, 3.0))), 0);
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
  // At a power of two the test takes the smaller half-gap (below 1 it is
  // 2^-54): 1 + 2^-54 rounds to 1, but the filter leaves it to the exact stage.
  EXPECT_FALSE(flt::round<double>(BV{1.0, 0x1p-54, 0}, d));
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
