// exact/real.hpp — an exact real t (internal: GMP types), as the ray
// families' oracles hand it out with exact::kExactT so that first hits on
// different objects (a quadric's algebraic root against a triangle's
// rational t, a torus's quartic root against either) can be ordered
// exactly. exact/oracle.hpp has the public face (ExactReal, compare).
//
// A value is either an exact rational (lo = hi), or the one root of an
// integer polynomial p in the open interval (lo, hi), rational endpoints,
// where p(lo) and p(hi) are nonzero with opposite signs and the root is a
// simple root of p (the oracles give the square-free factor a root belongs
// to). Both conditions are what exact/real.cpp's comparison needs.
#pragma once

#include <memory>

#include "exact/oracle.hpp"
#include "exact/polynomial.hpp"

namespace graze::exact {

struct ExactReal {
  bool rational = true;
  detail::Q lo, hi;  // rational: the value (lo = hi)
  detail::ZPoly p;   // otherwise
  int sign_lo = 0;   // sign p(lo)
  // The value correctly rounded to f80 when the oracle rounded it (NaN
  // otherwise): two reals whose roundings differ are ordered by them.
  long double f80 = std::numeric_limits<long double>::quiet_NaN();
};

namespace detail {
// p/q (q ≠ 0).
ExactRealPtr rational_real(const Q& v, const Rounded& r);
ExactRealPtr rational_real(const mpz_class& p, const mpz_class& q, const Rounded& r);
// A simple root of a t² + b t + c (a ≠ 0, b² − 4ac > 0): the smaller one
// or the larger one.
ExactRealPtr quadratic_real(const Q& a, const Q& b, const Q& c, bool smaller, const Rounded& r);
// The one root of the square-free g in (lo, hi), sign g(lo) = sign_lo ≠ 0.
ExactRealPtr algebraic_real(const ZPoly& g, const Q& lo, const Q& hi, int sign_lo, const Rounded& r);
}  // namespace detail

}  // namespace graze::exact
