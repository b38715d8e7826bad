// exact/rounding.hpp — internal to exact/: exact rationals from floats, and
// correct rounding of an exact value (a rational, or a Root_of_2 in Q(√Δ)) to
// nearest, ties to even, in float, double or long double.
//
// MPFR supplies the first guess; the decision is exact: the value is compared
// with the rational midpoints between the guess and its two neighbours, and the
// guess moves until the value lies between them (a tie at a midpoint goes to
// the neighbour with the even significand). A guess that is off by more than
// a few steps falls back to a bisection over the whole format, so a bad guess
// costs time, never correctness.
#pragma once

#include <gmpxx.h>
#include <mpfr.h>

#include <CGAL/Root_of_traits.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "exact/oracle.hpp"
#include "num/format.hpp"

namespace graze::exact::detail {

using Q = mpq_class;
using Root = CGAL::Root_of_traits<Q>::Root_of_2;  // a0 + a1 √root, exact

// The exact rational value of a finite float, double or long double.
inline Q to_q(double x) { return Q(x); }
inline Q to_q(float x) { return Q(static_cast<double>(x)); }
inline Q to_q(long double x) {
  if (x == 0) return Q(0);
  int e = 0;
  long double m = std::frexp(x, &e);  // |m| in [0.5, 1)
  bool neg = m < 0;
  unsigned long long M = static_cast<unsigned long long>(std::ldexp(neg ? -m : m, 64));
  mpz_class z;
  mpz_import(z.get_mpz_t(), 1, 1, sizeof M, 0, 0, &M);
  Q q(z);
  e -= 64;
  if (e > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  if (e < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  return neg ? Q(-q) : q;
}

inline int sign(const Q& q) { return sgn(q); }
inline int compare(const Q& x, const Q& m) { return cmp(x, m); }
inline int compare(const Root& x, const Q& m) { return static_cast<int>(CGAL::compare(x, Root(m))); }

// An MPFR number with RAII, at a working precision ample for a first guess
// in any format (f80 has 64 bits).
constexpr mpfr_prec_t kGuessPrecision = 192;
struct Mpfr {
  mpfr_t v;
  explicit Mpfr(mpfr_prec_t p = kGuessPrecision) { mpfr_init2(v, p); }
  explicit Mpfr(const Q& q, mpfr_prec_t p = kGuessPrecision) {
    mpfr_init2(v, p);
    mpfr_set_q(v, q.get_mpq_t(), MPFR_RNDN);
  }
  // An integer held exactly (the precision is its bit length).
  explicit Mpfr(mpz_srcptr z) {
    mpfr_init2(v, static_cast<mpfr_prec_t>(std::max<std::size_t>(mpz_sizeinbase(z, 2), 2)));
    mpfr_set_z(v, z, MPFR_RNDN);
  }
  ~Mpfr() { mpfr_clear(v); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
};

template <class F> F mpfr_get(const mpfr_t x);
template <> inline float mpfr_get<float>(const mpfr_t x) { return mpfr_get_flt(x, MPFR_RNDN); }
template <> inline double mpfr_get<double>(const mpfr_t x) { return mpfr_get_d(x, MPFR_RNDN); }
template <> inline long double mpfr_get<long double>(const mpfr_t x) { return mpfr_get_ld(x, MPFR_RNDN); }

// A first guess at one simple root of a x² + b x + c (a ≠ 0, Δ > 0) from
// MPFR copies of a, b, c and the exact Δ, by the stable form
// q = −(b + sign(b)√Δ)/2, roots q/a and c/q: no subtraction of nearly equal
// values, so the guess carries nearly the working precision (its bound is
// derived at kRootRelExp in exact/quadric.cpp). Both exact methods use it;
// it is a guess, never a decision.
inline void stable_root_guess(mpfr_t out, const mpfr_t A, const mpfr_t B, const mpfr_t C, const mpfr_t D, int sign_b,
                              bool smaller) {
  Mpfr s, q, x1, x2;
  mpfr_sqrt(s.v, D, MPFR_RNDN);
  if (sign_b >= 0) mpfr_add(q.v, B, s.v, MPFR_RNDN);
  else mpfr_sub(q.v, B, s.v, MPFR_RNDN);
  mpfr_div_si(q.v, q.v, -2, MPFR_RNDN);  // exact
  mpfr_div(x1.v, q.v, A, MPFR_RNDN);
  mpfr_div(x2.v, C, q.v, MPFR_RNDN);
  const bool first_is_smaller = mpfr_lessequal_p(x1.v, x2.v);
  mpfr_set(out, (first_is_smaller == smaller) ? x1.v : x2.v, MPFR_RNDN);
}

// A rational correctly rounded to double (for reported figures: grazing
// parameters and ratios; mpq_get_d truncates, this rounds to nearest).
inline double to_double_rn(const Q& q) {
  Mpfr m(q, 53);  // one rounding, straight to 53 bits (not 64 then 53)
  return mpfr_get_d(m.v, MPFR_RNDN);
}

// The threshold beyond which values round to +infinity in F:
// max + ulp(max)/2 (a tie there rounds to infinity: max's significand is odd).
template <class F>
inline Q overflow_threshold() {
  const F mx = std::numeric_limits<F>::max();
  Q m = to_q(mx);
  Q below = to_q(std::nextafter(mx, F(0)));
  return m + (m - below) / 2;
}

template <class F>
inline F neighbour(F x, bool up) {
  return std::nextafter(x, up ? std::numeric_limits<F>::infinity() : -std::numeric_limits<F>::infinity());
}

// The rational midpoint between finite x and its neighbour (up or down);
// beyond ±max it is the overflow threshold.
template <class F>
inline Q midpoint(F x, bool up) {
  const F mx = std::numeric_limits<F>::max();
  if (up && x == mx) return overflow_threshold<F>();
  if (!up && x == -mx) return -overflow_threshold<F>();
  Q a = to_q(x), b = to_q(neighbour(x, up));
  return (a + b) / 2;
}

template <class F>
inline F even_of(F x, F y) {
  return graze::fp::is_even_significand(x) ? x : y;
}

// The sign of zero for a value that rounds to zero: +0 for 0 and positive.
template <class F, class V>
inline F signed_zero(const V& v) {
  return compare(v, Q(0)) < 0 ? -F(0) : F(0);
}

// Decide the correctly rounded F of v, starting from the candidate x.
// Returns true and sets out when decided within max_steps moves.
template <class F, class V>
bool settle(const V& v, F x, int max_steps, F& out) {
  const F inf = std::numeric_limits<F>::infinity();
  const F mx = std::numeric_limits<F>::max();
  for (int step = 0; step <= max_steps; ++step) {
    if (std::isnan(x)) return false;
    if (std::isinf(x)) {
      const Q th = overflow_threshold<F>();
      if (x > 0) {
        if (compare(v, th) >= 0) { out = inf; return true; }
        x = mx;
      } else {
        if (compare(v, Q(-th)) <= 0) { out = -inf; return true; }
        x = -mx;
      }
      continue;
    }
    const int lo = compare(v, midpoint(x, false));
    if (lo < 0) { x = neighbour(x, false); continue; }
    const int hi = compare(v, midpoint(x, true));
    if (hi > 0) { x = neighbour(x, true); continue; }
    F r;
    if (lo == 0) r = even_of(x, neighbour(x, false));
    else if (hi == 0) r = even_of(x, neighbour(x, true));
    else r = x;
    if (r == F(0)) r = signed_zero<F>(v);
    out = r;
    return true;
  }
  return false;
}

// Bisection over the ordinals of F: the fallback when the guess was poor.
template <class F, class V>
F bisect(const V& v) {
  const F mx = std::numeric_limits<F>::max();
  const Q th = overflow_threshold<F>();
  if (compare(v, th) >= 0) return std::numeric_limits<F>::infinity();
  if (compare(v, Q(-th)) <= 0) return -std::numeric_limits<F>::infinity();
  // Smallest k with v ≤ midpoint(value(k), up).
  __int128 lo = graze::fp::ordinal(-mx), hi = graze::fp::ordinal(mx);
  while (lo < hi) {
    __int128 mid = lo + (hi - lo) / 2;
    if (compare(v, midpoint(graze::fp::from_ordinal<F>(mid), true)) <= 0) hi = mid;
    else lo = mid + 1;
  }
  F out;
  if (!settle(v, graze::fp::from_ordinal<F>(lo), 2, out))
    throw std::logic_error("graze exact: rounding did not settle after bisection");
  return out;
}

// The correctly rounded F of v, given a close approximation.
template <class F, class V>
F round_nearest(const V& v, const mpfr_t guess) {
  F out;
  if (settle(v, mpfr_get<F>(guess), 4, out)) return out;
  return bisect<F>(v);
}

template <class V>
Rounded round_all(const V& v, const mpfr_t guess, unsigned formats) {
  Rounded r;
  if (formats & kF32) r.f32 = round_nearest<float>(v, guess);
  if (formats & kF64) r.f64 = round_nearest<double>(v, guess);
  if (formats & kF80) r.f80 = round_nearest<long double>(v, guess);
  return r;
}

// ---------------------------------------------------------------- filter
//
// The integer method's first stage: given an approximation v~ with a proven
// bound |v − v~| ≤ 2^rel_exp |v~|, the candidate x = round(v~) is the correctly
// rounded value of v if the enclosure [v~ − δ, v~ + δ] lies strictly between
// x's two rounding midpoints (no tie is then possible). The midpoints of f32,
// f64 and f80 values have at most 66 significant bits, so they are exact in
// MPFR at kGuessPrecision; the enclosure is rounded outward. Zero, ±max and
// infinity are left to the exact stage.
template <class F>
bool filtered_round(const mpfr_t approx, int rel_exp, F& out) {
  const F x = mpfr_get<F>(approx);
  if (!std::isfinite(x) || x == F(0) || std::fabs(x) == std::numeric_limits<F>::max()) return false;
  Mpfr delta, lo, hi, a, b, mid;
  mpfr_abs(delta.v, approx, MPFR_RNDU);
  mpfr_mul_2si(delta.v, delta.v, rel_exp, MPFR_RNDU);
  mpfr_sub(lo.v, approx, delta.v, MPFR_RNDD);
  mpfr_add(hi.v, approx, delta.v, MPFR_RNDU);
  auto set = [](mpfr_t m, F value) {
    if constexpr (std::is_same_v<F, long double>) mpfr_set_ld(m, value, MPFR_RNDN);
    else mpfr_set_d(m, static_cast<double>(value), MPFR_RNDN);
  };
  set(a.v, x);
  set(b.v, neighbour(x, false));
  mpfr_add(mid.v, a.v, b.v, MPFR_RNDN);  // exact: ≤ 66 bits
  mpfr_div_2ui(mid.v, mid.v, 1, MPFR_RNDN);
  if (mpfr_cmp(lo.v, mid.v) <= 0) return false;
  set(b.v, neighbour(x, true));
  mpfr_add(mid.v, a.v, b.v, MPFR_RNDN);
  mpfr_div_2ui(mid.v, mid.v, 1, MPFR_RNDN);
  if (mpfr_cmp(hi.v, mid.v) >= 0) return false;
  out = x;
  return true;
}

// Counters of the filter's work (exact/quadric.cpp).
void count_filtered(bool decided);

// Round to every requested format: the filter first, and only where it cannot
// decide, the exact value (made once, on demand) and exact comparison.
template <class MakeExact>
Rounded round_all_filtered(const mpfr_t approx, int rel_exp, unsigned formats, MakeExact make_exact) {
  Rounded r;
  std::optional<decltype(make_exact())> exact;
  auto one = [&](auto& slot) {
    using F = std::remove_reference_t<decltype(slot)>;
    F out;
    const bool ok = filtered_round<F>(approx, rel_exp, out);
    count_filtered(ok);
    if (!ok) {
      if (!exact) exact.emplace(make_exact());
      out = round_nearest<F>(*exact, approx);
    }
    slot = out;
  };
  if (formats & kF32) one(r.f32);
  if (formats & kF64) one(r.f64);
  if (formats & kF80) one(r.f80);
  return r;
}

// The quotient x / y of two exact integers, correctly rounded to double.
inline double ratio_rn(const mpz_class& x, const mpz_class& y) {
  Mpfr X(x.get_mpz_t()), Y(y.get_mpz_t()), R(53);  // X, Y exact
  mpfr_div(R.v, X.v, Y.v, MPFR_RNDN);
  return mpfr_get_d(R.v, MPFR_RNDN);
}

// log2(x / y) for x, y > 0 given exactly as MPFR numbers: the quotient
// correctly rounded to 64 bits, q = m 2^e with m in [0.5, 1), and
// e + log2(m) in double (within a few 1e-16 of the truth: a reported figure,
// never a decision; mpfr_log2 cost a quarter of the oracle's time). Both
// methods compute the cancellation through this one function, so they
// report the same bits.
inline double log2_ratio(const mpfr_t x, const mpfr_t y) {
  Mpfr q(64);
  mpfr_div(q.v, x, y, MPFR_RNDN);
  long e = 0;
  const double m = mpfr_get_d_2exp(&e, q.v, MPFR_RNDN);
  return static_cast<double>(e) + std::log2(m);
}

// Cancellation of the exact subtraction x − y, in bits:
// log2(max(|x|, |y|) / |x − y|); +inf when x = y.
inline double cancellation_bits(const Q& x, const Q& y) {
  const Q diff = abs(Q(x - y));
  if (sgn(diff) == 0) return std::numeric_limits<double>::infinity();
  const Q big = abs(x) > abs(y) ? Q(abs(x)) : Q(abs(y));
  // big / diff as one exact rational, then through log2_ratio.
  const Q ratio = big / diff;
  Mpfr num(ratio.get_num_mpz_t()), den(ratio.get_den_mpz_t());
  return std::max(0.0, log2_ratio(num.v, den.v));  // x − y of opposite signs loses no bits
}
inline double cancellation_bits(const mpz_class& x, const mpz_class& y) {
  const mpz_class diff = abs(mpz_class(x - y));
  if (sgn(diff) == 0) return std::numeric_limits<double>::infinity();
  const mpz_class big = abs(x) > abs(y) ? mpz_class(abs(x)) : mpz_class(abs(y));
  Mpfr num(big.get_mpz_t()), den(diff.get_mpz_t());
  return std::max(0.0, log2_ratio(num.v, den.v));  // x − y of opposite signs loses no bits
}

// A rational, correctly rounded (MPFR's rounding of a rational is already
// correct, but it goes through the same exact decision).
inline Rounded round_all(const Q& q, unsigned formats) {
  Mpfr g(q);
  return round_all(q, g.v, formats);
}

}  // namespace graze::exact::detail
