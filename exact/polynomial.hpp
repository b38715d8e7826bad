// exact/polynomial.hpp — univariate polynomials over Z and Q, as the exact
// oracles use them (internal: GMP types). Coefficients lowest first; the
// zero polynomial is empty. The implicit family's oracle (exact/implicit.cpp)
// and the exact reals that order first hits across families (exact/real.hpp)
// share them.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "exact/rounding.hpp"

namespace graze::exact::detail {

using QPoly = std::vector<Q>;          // lowest coefficient first
using ZPoly = std::vector<mpz_class>;  // lowest coefficient first

template <class P> void trim(P& p) {
  while (!p.empty() && sgn(p.back()) == 0) p.pop_back();
}
template <class P> int degree(const P& p) { return static_cast<int>(p.size()) - 1; }

inline QPoly add(const QPoly& a, const QPoly& b) {
  QPoly r(std::max(a.size(), b.size()), Q(0));
  for (std::size_t i = 0; i < a.size(); ++i) r[i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) r[i] += b[i];
  trim(r);
  return r;
}
inline QPoly mul(const QPoly& a, const QPoly& b) {
  if (a.empty() || b.empty()) return {};
  QPoly r(a.size() + b.size() - 1, Q(0));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (sgn(a[i]) != 0)
      for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  trim(r);
  return r;
}
inline QPoly scaled(const QPoly& a, const Q& s) {
  QPoly r = a;
  for (Q& x : r) x *= s;
  trim(r);
  return r;
}
inline QPoly power(const QPoly& a, int n) {
  QPoly r{Q(1)};
  for (int i = 0; i < n; ++i) r = mul(r, a);
  return r;
}

// p divided by its content (the gcd of its coefficients, > 0): signs kept.
inline void divide_content(ZPoly& p) {
  mpz_class g = 0;
  for (const auto& c : p) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), c.get_mpz_t());
  if (g > 1)
    for (auto& c : p) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
}

// The primitive integer polynomial with the roots of q (a positive multiple).
inline ZPoly primitive(const QPoly& q) {
  ZPoly z;
  if (q.empty()) return z;
  mpz_class l = 1;
  for (const Q& c : q) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), c.get_den_mpz_t());
  z.reserve(q.size());
  for (const Q& c : q) z.push_back(c.get_num() * (l / c.get_den()));
  divide_content(z);
  trim(z);
  return z;
}
inline QPoly to_q(const ZPoly& z) {
  QPoly q;
  for (const auto& c : z) q.push_back(Q(c));
  return q;
}
template <class P> P derivative(const P& p) {
  P d;
  for (std::size_t i = 1; i < p.size(); ++i) d.push_back(p[i] * static_cast<unsigned long>(i));
  trim(d);
  return d;
}

// a = quot · b + rem over Q (b ≠ 0).
inline void divmod(QPoly a, const QPoly& b, QPoly& quot, QPoly& rem) {
  trim(a);
  quot.assign(std::max<int>(0, degree(a) - degree(b) + 1), Q(0));
  while (!a.empty() && degree(a) >= degree(b)) {
    const int shift = degree(a) - degree(b);
    const Q f = a.back() / b.back();
    quot[shift] = f;
    for (std::size_t i = 0; i < b.size(); ++i) a[i + shift] -= f * b[i];
    a.pop_back();  // exactly zero now
    trim(a);
  }
  rem = a;
}
inline QPoly exact_quotient(const QPoly& a, const QPoly& b) {
  QPoly q, r;
  divmod(a, b, q, r);
  if (!r.empty()) throw std::logic_error("graze exact: an exact polynomial division left a remainder");
  return q;
}
inline QPoly gcd(const QPoly& a, const QPoly& b) {
  QPoly x = a, y = b, q, r;
  while (!y.empty()) {
    divmod(x, y, q, r);
    x = std::move(y);
    y = std::move(r);
  }
  return x;
}

// The sign of p at the rational x = n/m (m > 0): Σ p_i nⁱ m^(deg−i).
inline int sign_at(const ZPoly& p, const Q& x) {
  if (p.empty()) return 0;
  const mpz_class& n = x.get_num();
  const mpz_class& m = x.get_den();
  const mp_bitcnt_t e = mpz_scan1(m.get_mpz_t(), 0);
  if (mpz_sizeinbase(m.get_mpz_t(), 2) == e + 1) {
    // A dyadic x = n / 2^e (every isolation and bisection point): shifts.
    mpz_class acc = p.back(), term;
    mp_bitcnt_t shift = 0;
    for (int i = degree(p) - 1; i >= 0; --i) {
      shift += e;
      acc *= n;
      mpz_mul_2exp(term.get_mpz_t(), p[i].get_mpz_t(), shift);
      acc += term;
    }
    return sgn(acc);
  }
  mpz_class acc = p.back(), mp = 1;
  for (int i = degree(p) - 1; i >= 0; --i) {
    mp *= m;
    acc = acc * n + p[i] * mp;
  }
  return sgn(acc);
}

inline Q eval_q(const QPoly& p, const Q& x) {
  Q v = 0;
  for (int i = degree(p); i >= 0; --i) v = v * x + p[i];
  return v;
}

}  // namespace graze::exact::detail
