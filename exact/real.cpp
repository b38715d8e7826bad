// exact/real.cpp — ordering exact reals (exact/real.hpp): first hits on
// different objects, compared exactly.
//
// compare(a, b):
// 1. The f80 roundings, where both are known and differ, order the values:
//    rounding to nearest is monotone, so round(a) < round(b) implies a < b.
// 2. A rational against anything: the sign of the other's polynomial at it
//    (p changes sign from sign_lo at its one root in (lo, hi)).
// 3. Two algebraic values with overlapping intervals: equal iff
//    G = gcd(p_a, p_b) changes sign over J = (lo_a, hi_a) ∩ (lo_b, hi_b).
//    Proof: G divides p_a, whose only root in (lo_a, hi_a) is a, and p_b,
//    whose only root in (lo_b, hi_b) is b, so G's roots in J are among
//    {a} ∩ {b}; G is nonzero at J's ends (each end is an end of one of the
//    intervals, where that polynomial is nonzero). If a = b ∈ J it is a
//    simple root of p_a, hence of G, and G changes sign; if a ≠ b, G has no
//    root in J and keeps its sign.
// 4. Unequal values part under exact bisection of both intervals.
#include "exact/real.hpp"
#include "exact/budget.hpp"

#include <cmath>
#include <stdexcept>

namespace graze::exact {

namespace {

using detail::Q;
using detail::ZPoly;

struct Work {
  bool rational;
  Q lo, hi;
  const ZPoly* p;
  int sign_lo;
  explicit Work(const ExactReal& r) : rational(r.rational), lo(r.lo), hi(r.hi), p(&r.p), sign_lo(r.sign_lo) {}
  void bisect() {
    if (rational) return;
    budget_check();
    const Q mid = (lo + hi) / 2;
    const int s = detail::sign_at(*p, mid);
    if (s == 0) {
      lo = hi = mid;
      rational = true;
    } else if (s == sign_lo) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
};

// sign(w − x).
int against(const Work& w, const Q& x) {
  if (w.rational) return cmp(w.lo, x);
  if (cmp(x, w.lo) <= 0) return 1;
  if (cmp(x, w.hi) >= 0) return -1;
  const int s = detail::sign_at(*w.p, x);
  if (s == 0) return 0;
  return s == w.sign_lo ? 1 : -1;
}

int sign_q(const detail::QPoly& p, const Q& x) { return sgn(detail::eval_q(p, x)); }

// Narrows (lo, hi) to the neighbours of the correctly rounded f80 value,
// which enclose the root strictly (it lies within half a gap of it).
void narrow(ExactReal& r) {
  if (r.rational || !std::isfinite(r.f80)) return;
  const long double below = std::nextafter(r.f80, -INFINITY), above = std::nextafter(r.f80, INFINITY);
  if (!std::isfinite(below) || !std::isfinite(above)) return;
  const Q b = detail::to_q(below), a = detail::to_q(above);
  if (cmp(b, r.lo) > 0) r.lo = b;
  if (cmp(a, r.hi) < 0) r.hi = a;
}

ExactRealPtr finish(ExactReal r) {
  narrow(r);
  if (!r.rational) {
    r.sign_lo = detail::sign_at(r.p, r.lo);
    const int sign_hi = detail::sign_at(r.p, r.hi);
    if (r.sign_lo == 0 || sign_hi == 0 || sign_hi == r.sign_lo || cmp(r.lo, r.hi) >= 0)
      throw std::logic_error("graze exact: an exact real without an isolating interval");
  }
  return std::make_shared<const ExactReal>(std::move(r));
}

}  // namespace

namespace detail {

ExactRealPtr rational_real(const Q& v, const Rounded& rounded) {
  ExactReal r;
  r.lo = r.hi = v;
  r.f80 = rounded.f80;
  return std::make_shared<const ExactReal>(std::move(r));
}

ExactRealPtr rational_real(const mpz_class& p, const mpz_class& q, const Rounded& rounded) {
  Q v(p, q);
  v.canonicalize();
  return rational_real(v, rounded);
}

ExactRealPtr quadratic_real(const Q& a, const Q& b, const Q& c, bool smaller, const Rounded& rounded) {
  // The vertex −b/2a separates the two simple roots; Cauchy's bound
  // 1 + max(|b|, |c|)/|a| exceeds both in magnitude, and p there has the
  // sign of a, at the vertex the sign of −a.
  ExactReal r;
  r.rational = false;
  r.p = primitive(QPoly{c, b, a});
  const Q vertex = -b / (2 * a);
  const Q bound = 1 + std::max(Q(abs(b)), Q(abs(c))) / abs(a);
  r.lo = smaller ? Q(-bound) : vertex;
  r.hi = smaller ? vertex : bound;
  r.f80 = rounded.f80;
  return finish(std::move(r));
}

ExactRealPtr algebraic_real(const ZPoly& g, const Q& lo, const Q& hi, int, const Rounded& rounded) {
  ExactReal r;
  r.rational = false;
  r.p = g;
  r.lo = lo;
  r.hi = hi;
  r.f80 = rounded.f80;
  return finish(std::move(r));
}

}  // namespace detail

int compare(const ExactReal& a, const ExactReal& b) {
  if (!std::isnan(a.f80) && !std::isnan(b.f80) && a.f80 != b.f80) return a.f80 < b.f80 ? -1 : 1;
  Work x(a), y(b);
  if (x.rational) return -against(y, x.lo);
  if (y.rational) return against(x, y.lo);
  bool unequal = false;
  for (int it = 0; it < 100000; ++it) {
    if (x.rational) return -against(y, x.lo);
    if (y.rational) return against(x, y.lo);
    if (cmp(x.hi, y.lo) <= 0) return -1;
    if (cmp(y.hi, x.lo) <= 0) return 1;
    if (!unequal) {
      const detail::QPoly G = detail::gcd(detail::to_q(*x.p), detail::to_q(*y.p));
      if (detail::degree(G) >= 1) {
        const Q jlo = std::max(x.lo, y.lo), jhi = std::min(x.hi, y.hi);
        const int s0 = sign_q(G, jlo), s1 = sign_q(G, jhi);
        if (s0 == 0 || s1 == 0) throw std::logic_error("graze exact: a common factor vanishing at an interval's end");
        if (s0 != s1) return 0;
      }
      unequal = true;
    }
    x.bisect();
    y.bisect();
  }
  throw std::logic_error("graze exact: two unequal exact reals did not part");
}

int compare(const ExactReal& a, double x) {
  if (!std::isnan(a.f80)) {
    if (a.f80 < x) return -1;
    if (a.f80 > x) return 1;
  }
  return against(Work(a), detail::to_q(static_cast<long double>(x)));
}

long double approximate(const ExactReal& a) {
  if (!std::isnan(a.f80)) return a.f80;
  if (a.rational) return a.lo.get_d();
  return detail::Q((a.lo + a.hi) / 2).get_d();
}

double dot_rounded(const double* a, const double* b, int n) {
  Q sum = 0;
  for (int i = 0; i < n; ++i) sum += detail::to_q(static_cast<long double>(a[i])) * detail::to_q(static_cast<long double>(b[i]));
  return detail::round_all(sum, kF64).f64;
}

}  // namespace graze::exact
