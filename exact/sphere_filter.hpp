// exact/sphere_filter.hpp — the sphere's own filter piece (internal to
// exact/): its discriminant in Lagrange's form, bounded tightly enough near
// tangency for the figures, on the filters' toolkit (exact/filter.hpp).
// Used by the quadric oracle's filtered stage (exact/quadric.cpp).
#pragma once

#include "exact/filter.hpp"

namespace graze::exact::filter {

// Δ' = a r² − |f × d|² and |f × d|² of a sphere, bounded to some 2^-100
// of Δ' plus 2^-130 of a r², where double-word leaves 2^-104 a r² (near
// tangency Δ' is a small fraction g of a r², and its figures need Δ' to
// ~2^-70 of itself). Each component C = f_j d_k − f_k d_j is the exact sum
// of eight doubles (four 2Prods, f = fh + fl exactly), grown into a
// nonoverlapping expansion and compressed (Expansion, above); its three largest
// components H, L, M (|L| < 2^-52 |H|, |M| < 2^-52 |L|) and the rest R,
// |R| ≤ ρ = the others' absolute sum (rounded up), give
//   C² = H² + 2HL + L² + 2HM + [2LM + M² + (2(H + L + M) + R) R],
// the first four exactly (2Prods, eight doubles) and the bracket at most
// 2|L||M| + M² + (2(|H| + |L| + |M|) + ρ) ρ, added to the bound. a r² =
// Σ d_i² r² exactly (each d_i² a 2Prod, times r²'s two parts: eight
// doubles). Δ' is then the distilled sum of those 48 doubles (a r²'s 24,
// the squares' 24 negated; distilled_sum_many, three passes) plus the
// brackets' bound; |f × d|² likewise from the 24, where asked for (the
// figures need it only on a line near the centre). False if a bound is not
// finite. Where the result still cannot prove a figure, the caller's exact
// expansion does.
// Component i of f × d exactly, for f held exactly as hi + lo (a 2Sum of
// o − centre): f_j d_k − f_k d_j, the expansion of its four 2Prods.
inline Expansion cross_component(const BV f[3], const double d[3], int i) {
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  Expansion c;
  c.add_product(f[j].hi, d[k]), c.add_product(f[j].lo, d[k]);
  c.add_product(-f[k].hi, d[j]), c.add_product(-f[k].lo, d[j]);
  return c;
}
inline bool sphere_lagrange(const BV f[3], const double d[3], const BV& r2, BV& disc, BV* cross2 = nullptr) {
  double t[48], u[24];
  int n = 0, m = 0;
  double rest = 0;
  for (int i = 0; i < 3; ++i) {
    Expansion c = cross_component(f, d, i);
    c.compress();
    const double H = c.n > 0 ? c.e[c.n - 1] : 0, L = c.n > 1 ? c.e[c.n - 2] : 0, M = c.n > 2 ? c.e[c.n - 3] : 0;
    double rho = 0;
    for (int q = 0; q + 3 < c.n; ++q) rho += std::fabs(c.e[q]);
    rho = up(rho);
    const double aH = std::fabs(H), aL = std::fabs(L), aM = std::fabs(M);
    rest += up(up(2 * aL * aM + aM * aM) + up((2 * (aH + aL + aM) + rho) * rho));
    const DW hh = two_prod(H, H), hl = two_prod(2 * H, L), ll = two_prod(L, L), hm = two_prod(2 * H, M);
    for (double x : {hh.hi, hh.lo, hl.hi, hl.lo, ll.hi, ll.lo, hm.hi, hm.lo}) u[m++] = x, t[n++] = -x;
    const DW di2 = two_prod(d[i], d[i]);
    for (double x : {di2.hi, di2.lo})
      for (double y : {r2.hi, r2.lo}) {
        const DW q = two_prod(x, y);
        t[n++] = q.hi, t[n++] = q.lo;
      }
  }
  rest = up(rest);
  disc = distilled_sum_many(t, n, 3);
  disc.err = up(disc.err + rest);
  if (!cross2) return std::isfinite(disc.err);
  *cross2 = distilled_sum_many(u, m, 2);
  cross2->err = up(cross2->err + rest);
  return std::isfinite(disc.err) && std::isfinite(cross2->err);
}

}  // namespace graze::exact::filter
