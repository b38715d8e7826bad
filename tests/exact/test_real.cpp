// Exact reals (exact/real.hpp): algebraic and rational values ordered and
// told equal exactly, with no rounding known to help (values by hand).
#include <gtest/gtest.h>

#include "exact/real.hpp"

namespace {

using namespace graze;
using exact::detail::Q;

exact::Rounded none;  // no rounding known: the comparison must decide alone

// √2 as the larger root of t² − 2, and as the larger root of 3t² − 6.
TEST(ExactReal, OneAlgebraicNumberFromTwoPolynomialsIsEqual) {
  const auto a = exact::detail::quadratic_real(Q(1), Q(0), Q(-2), false, none);
  const auto b = exact::detail::quadratic_real(Q(3), Q(0), Q(-6), false, none);
  EXPECT_EQ(exact::compare(*a, *b), 0);
}

// 1 + √2 (t² − 2t − 1) is not √2 + 2^-60 (no rational tie, distinct
// polynomials): ordered the right way both ways round.
TEST(ExactReal, DistinctQuadraticRootsAreOrdered) {
  const auto sqrt2 = exact::detail::quadratic_real(Q(1), Q(0), Q(-2), false, none);
  const auto one_plus = exact::detail::quadratic_real(Q(1), Q(-2), Q(-1), false, none);
  EXPECT_EQ(exact::compare(*sqrt2, *one_plus), -1);
  EXPECT_EQ(exact::compare(*one_plus, *sqrt2), 1);
}

// √2 against the doubles around it: 0x1.6a09e667f3bcdp+0 < √2 < 0x1.6a09e667f3bcdp+0 + ulp.
TEST(ExactReal, AnAlgebraicNumberAgainstTheDoublesAroundIt) {
  const auto s = exact::detail::quadratic_real(Q(1), Q(0), Q(-2), false, none);
  EXPECT_EQ(exact::compare(*s, 0x1.6a09e667f3bccp+0), 1);
  EXPECT_EQ(exact::compare(*s, 0x1.6a09e667f3bcdp+0), -1);
}

// A rational equal to an algebraic number's value: 3 as a root of
// t² − 4t + 3 (roots 1 and 3) and as the rational 6/2.
TEST(ExactReal, ARationalRootEqualsTheRational) {
  const auto r = exact::detail::quadratic_real(Q(1), Q(-4), Q(3), false, none);
  const auto q = exact::detail::rational_real(mpz_class(6), mpz_class(2), none);
  EXPECT_EQ(exact::compare(*r, *q), 0);
  EXPECT_EQ(exact::compare(*q, *r), 0);
}

// Two square roots that agree to 120 bits are still told apart:
// √(2 + 2^-100) > √2.
TEST(ExactReal, RootsAgreeingTo120BitsAreTold) {
  Q c(-2);
  Q tiny(1);
  mpq_div_2exp(tiny.get_mpq_t(), tiny.get_mpq_t(), 100);
  const auto a = exact::detail::quadratic_real(Q(1), Q(0), Q(c - tiny), false, none);
  const auto b = exact::detail::quadratic_real(Q(1), Q(0), c, false, none);
  EXPECT_EQ(exact::compare(*a, *b), 1);
}

}  // namespace
