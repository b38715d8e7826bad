// exact/normals.hpp — internal to exact/: unit normals correctly rounded.
//
// A normal's components lie in Q(√Δ): rational for planar faces (a cross
// product, a halfspace's normal), a + b√Δ for a quadric's gradient at a
// simple root t = (−b ± √Δ)/2a. The unit vector's component x = Nᵢ/|N| is
// compared with a rounding midpoint m exactly: when x and m have the same
// sign, sign(x − m) = ±sign(Nᵢ² − m² Σ N_k²), an element of Q(√Δ) whose sign
// is exact (sign of a + b√Δ: the signs of a and b, else a² against b²Δ).
// MPFR gives the first guess; exact/rounding.hpp's settle decides.
#pragma once

#include <gmpxx.h>
#include <mpfr.h>

#include "exact/rounding.hpp"

namespace graze::exact::detail {

// a + b √D (D ≥ 0 is shared by the values of one normal).
struct QS {
  Q a = 0, b = 0;
};
inline QS operator+(const QS& x, const QS& y) { return {x.a + y.a, x.b + y.b}; }
inline QS operator-(const QS& x, const QS& y) { return {x.a - y.a, x.b - y.b}; }
inline QS mul(const QS& x, const QS& y, const Q& D) { return {x.a * y.a + x.b * y.b * D, x.a * y.b + x.b * y.a}; }
inline QS scale(const QS& x, const Q& s) { return {x.a * s, x.b * s}; }
inline int sign(const QS& x, const Q& D) {
  const int sa = sgn(x.a), sb = sgn(x.b) * (sgn(D) > 0 ? 1 : 0);
  if (sb == 0) return sa;
  if (sa == 0) return sb;
  if (sa == sb) return sa;
  const int c = cmp(Q(x.a * x.a), Q(x.b * x.b * D));  // |a| against |b|√D
  return c > 0 ? sa : c < 0 ? sb : 0;
}

// The component i of N / |N|, as a value exact/rounding.hpp rounds.
struct UnitComponent {
  const QS* n;
  int i;
  const Q* D;
  QS norm2;  // Σ N_k², > 0
};
inline int compare(const UnitComponent& v, const Q& m) {
  const int sx = sign(v.n[v.i], *v.D), sm = sgn(m);
  if (sx > 0 && sm <= 0) return 1;
  if (sx < 0 && sm >= 0) return -1;
  if (sx == 0) return sm > 0 ? -1 : sm < 0 ? 1 : 0;
  // Same sign: |x| − |m| has the sign of Nᵢ² − m² Σ.
  const int s = sign(mul(v.n[v.i], v.n[v.i], *v.D) - scale(v.norm2, Q(m * m)), *v.D);
  return sx > 0 ? s : -s;
}

inline void mpfr_of(mpfr_t out, const QS& x, const Q& D) {
  Mpfr a(x.a), b(x.b), d(D);
  mpfr_sqrt(d.v, d.v, MPFR_RNDN);
  mpfr_mul(b.v, b.v, d.v, MPFR_RNDN);
  mpfr_add(out, a.v, b.v, MPFR_RNDN);
}

// N / |N| correctly rounded per component; has_normal false when N = 0.
inline Normal unit_normal(const QS n[3], const Q& D, unsigned formats) {
  Normal out;
  formats &= kAllFormats;
  QS norm2;
  for (int k = 0; k < 3; ++k) norm2 = norm2 + mul(n[k], n[k], D);
  if (sign(norm2, D) == 0) return out;
  out.has_normal = true;
  Mpfr c[3], len;
  mpfr_set_zero(len.v, 1);
  for (int k = 0; k < 3; ++k) {
    mpfr_of(c[k].v, n[k], D);
    mpfr_fma(len.v, c[k].v, c[k].v, len.v, MPFR_RNDN);
  }
  mpfr_sqrt(len.v, len.v, MPFR_RNDN);
  for (int k = 0; k < 3; ++k) {
    mpfr_div(c[k].v, c[k].v, len.v, MPFR_RNDN);
    out.n[k] = round_all(UnitComponent{n, k, &D, norm2}, c[k].v, formats);
  }
  return out;
}
// A rational (integer) normal.
inline Normal unit_normal(const mpz_class n[3], unsigned formats) {
  const QS q[3] = {{Q(n[0]), 0}, {Q(n[1]), 0}, {Q(n[2]), 0}};
  return unit_normal(q, Q(0), formats);
}

}  // namespace graze::exact::detail
