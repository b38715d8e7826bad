// exact/integers.hpp — internal to exact/: doubles as exact integers over a
// common power of two, and the correctly rounded quotient of two integers.
//
// Every double is M 2^e with M a 53-bit integer; over a common exponent E ≤
// every e, each input is the integer x / 2^E. Polynomials of the inputs of
// one degree then share a power of two that ratios (roots, ray parameters,
// cancellations, grazing parameters) do not see. No gcd is ever taken.
#pragma once

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "exact/rounding.hpp"

namespace graze::exact::detail {

// The exponent of the last place of x ≠ 0: x = M 2^low with M an integer.
inline long low_exponent(double x) {
  int e = 0;
  std::frexp(x, &e);
  return static_cast<long>(e) - 53;
}

template <class It>
long common_exponent(It first, It last) {
  long E = 0;
  bool any = false;
  for (; first != last; ++first)
    if (*first != 0) {
      const long e = low_exponent(*first);
      E = any ? std::min(E, e) : e;
      any = true;
    }
  return E;
}
inline long common_exponent(std::initializer_list<double> xs) { return common_exponent(xs.begin(), xs.end()); }

// x / 2^E as an exact integer (E ≤ low_exponent(x)), into z, which keeps
// its limbs (no allocation once it has grown), or as a new integer.
inline void scale_into(mpz_class& z, double x, long E) {
  if (x == 0) {
    z = 0;
    return;
  }
  int e = 0;
  const double m = std::frexp(x, &e);
  mpz_set_si(z.get_mpz_t(), static_cast<long>(std::ldexp(m, 53)));  // exact: 53 bits
  mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(e - 53 - E));
}
inline mpz_class scaled(double x, long E) {
  mpz_class z;
  scale_into(z, x, E);
  return z;
}

// 2^k for k ≥ 0.
inline mpz_class pow2(long k) {
  mpz_class s;
  mpz_ui_pow_ui(s.get_mpz_t(), 2, static_cast<unsigned long>(k));
  return s;
}

// A quotient of two integers rounded once from exact values: ≤ 3u, u = 2^-192.
constexpr int kRatioRelExp = -189;

// num / den exactly (den ≠ 0), correctly rounded to the requested formats:
// the MPFR filter first, the exact rational where it cannot decide.
inline Rounded round_ratio(const mpz_class& num, const mpz_class& den, unsigned formats) {
  Mpfr n, d, g;
  mpfr_set_z(n.v, num.get_mpz_t(), MPFR_RNDN);
  mpfr_set_z(d.v, den.get_mpz_t(), MPFR_RNDN);
  mpfr_div(g.v, n.v, d.v, MPFR_RNDN);
  return round_all_filtered(g.v, kRatioRelExp, formats, [&] {
    Q q(num, den);
    q.canonicalize();
    return q;
  });
}

// log2(max |term| / |sum|): +inf for a zero sum of nonzero terms, 0 when
// every term is 0.
inline double sum_cancellation(const mpz_class* terms, int n) {
  mpz_class sum = 0, big = 0;
  for (int i = 0; i < n; ++i) {
    const mpz_class& t = terms[i];
    sum += t;
    if (mpz_cmpabs(t.get_mpz_t(), big.get_mpz_t()) > 0) big = abs(t);
  }
  if (sgn(big) == 0) return 0.0;
  if (sgn(sum) == 0) return std::numeric_limits<double>::infinity();
  sum = abs(sum);
  Mpfr x(big.get_mpz_t()), y(sum.get_mpz_t());
  // Terms that add rather than cancel (|sum| > max |term|) lose no bits.
  return std::max(0.0, log2_ratio(x.v, y.v));
}
inline double sum_cancellation(std::initializer_list<mpz_class> terms) {
  return sum_cancellation(terms.begin(), static_cast<int>(terms.size()));
}

}  // namespace graze::exact::detail
