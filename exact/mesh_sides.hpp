// exact/mesh_sides.hpp — which side of a mesh edge a ray's line passes,
// where a filter proves it (internal to exact/): by a double bound
// (LineSides), then as a bounded double-word value (SideFilter); and the
// degeneracy filter. The mesh's integer stage culls by them (exact/mesh.cpp)
// as its filtered stage does (exact/polygon_filtered.cpp).
#pragma once

#include <array>
#include <cmath>

#include "exact/error_bounds.hpp"
#include "exact/filter.hpp"
#include "num/vec3.hpp"

namespace graze::exact::polygon_stage {

using filter::BV;

// The filter in front of the mesh oracle. The side product of the ray's
// line (d, m = o × d) with the edge v → w is s = d·(v × w) + m·(w − v);
// computed in double it is within bounds::plucker_side_bound(M) of the
// exact value, M the sum of the monomials' absolute values computed in
// double (derived in exact/error_bounds.hpp). Two side products of opposite
// signs beyond their bounds prove that the line misses the closed triangle
// (Plücker), so the triangle cannot be hit, nor be an in-plane contact
// (those have every side product exactly 0). Inputs beyond 2^±300 are not
// filtered (products could overflow or underflow).
// The line's side products by the double bound, one edge at a time (m =
// o × d and its magnitudes formed once): +1, −1, or 2 where the bound
// cannot tell or an input is beyond 2^±300.
struct LineSides {
  bool ok = false;
  std::array<double, 3> D, m, am, ad;
  static bool in_range(const std::array<double, 3>& a) {
    for (double x : a)
      if (!(std::fabs(x) < 0x1p+300) || (x != 0 && std::fabs(x) < 0x1p-300)) return false;
    return true;
  }
  static std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static std::array<double, 3> abs_cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return {std::fabs(a[1] * b[2]) + std::fabs(a[2] * b[1]), std::fabs(a[2] * b[0]) + std::fabs(a[0] * b[2]),
            std::fabs(a[0] * b[1]) + std::fabs(a[1] * b[0])};
  }
  static double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) { return num::dot3(a, b); }
  // A direction with components below 2^-300 (a ray one subnormal ulp off
  // an axis, say) is split, d = D + T: the sides are taken with D, T's
  // share bounded apart. s(d) − s(D) = T·((v − o) × (w − o)) (the side's
  // identity), each component of the cross product at most 2 A B in
  // magnitude, A = max_i |v_i| + |o_i|, B likewise for w: so
  // |s(d) − s(D)| ≤ 2 A B Σ|T_k|, computed with up() for each rounding of a
  // normal result and 2^-1070 for the absolute error of a subnormal one.
  // Without it every such ray's triangles would go uncut to the integers.
  double tiny = 0;  // Σ|T_k|, rounded up
  std::array<double, 3> ox;  // |o_k|
  LineSides(const double o[3], const double d[3]) {
    const std::array<double, 3> O{o[0], o[1], o[2]};
    ox = {std::fabs(o[0]), std::fabs(o[1]), std::fabs(o[2])};
    D = {d[0], d[1], d[2]};
    for (double& x : D)
      if (x != 0 && std::fabs(x) < 0x1p-300) tiny += std::fabs(x), x = 0;
    if (tiny != 0) tiny = filter::up(tiny) + 0x1p-1070;
    ok = in_range(O) && in_range(D);
    m = cross(O, D), am = abs_cross(O, D), ad = {std::fabs(D[0]), std::fabs(D[1]), std::fabs(D[2])};
  }
  // The side of the edge v → w: +1, −1, or 2 where the bound cannot tell.
  int side(const std::array<double, 3>& v, const std::array<double, 3>& w) const {
    if (!ok || !in_range(v) || !in_range(w)) return 2;
    return side_in_range(v, w);
  }
  // The same where the caller knows o, d, v and w within 2^±300 (the
  // filter's narrower range, say: a mesh's vertices checked once, not at
  // every edge of every triangle).
  int side_in_range(const std::array<double, 3>& v, const std::array<double, 3>& w) const {
    const std::array<double, 3> wv{w[0] - v[0], w[1] - v[1], w[2] - v[2]};
    const std::array<double, 3> sum_abs{std::fabs(w[0]) + std::fabs(v[0]), std::fabs(w[1]) + std::fabs(v[1]),
                                        std::fabs(w[2]) + std::fabs(v[2])};
    const double s = dot(D, cross(v, w)) + dot(m, wv);
    const double M = dot(ad, abs_cross(v, w)) + dot(am, sum_abs);
    double bound = bounds::plucker_side_bound(M);
    if (tiny != 0) {
      double A = 0, B = 0;
      for (int k = 0; k < 3; ++k) A = std::max(A, ox[k] + std::fabs(v[k])), B = std::max(B, ox[k] + std::fabs(w[k]));
      bound = filter::up(bound + filter::up(filter::up(filter::up(2 * filter::up(A)) * filter::up(B)) * tiny) + 0x1p-1070);
    }
    if (!std::isfinite(s) || !std::isfinite(bound)) return 2;
    return s > bound ? 1 : s < -bound ? -1 : 2;
  }
};

// The degeneracy filter (exact/error_bounds.hpp): true when the double
// cross product proves the triangle has a nonzero area; false when it
// cannot tell (then the exact test decides).
inline bool proven_nondegenerate(const std::array<double, 3>& v0, const std::array<double, 3>& v1,
                          const std::array<double, 3>& v2) {
  for (const auto* v : {&v0, &v1, &v2})
    for (double x : *v)
      if (!(std::fabs(x) < 0x1p+300) || (x != 0 && std::fabs(x) < 0x1p-300)) return false;
  const double a[3] = {v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]};
  const double b[3] = {v2[0] - v0[0], v2[1] - v0[1], v2[2] - v0[2]};
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const double c = a[i] * b[j] - a[j] * b[i];
    const double M = std::fabs(a[i] * b[j]) + std::fabs(a[j] * b[i]);
    if (std::fabs(c) > bounds::kCrossRelative * M) return true;
  }
  return false;
}

// The line's side products of the edges a ray is tried against: by the
// double bound (LineSides), and where that cannot tell, the side product
// s = d·(v × w) + m·(w − v), m = o × d, as a bounded double-word value
// (inputs in the filter's range): its sign, or 2 (also for an exact zero,
// which only the exact stage proves). m is formed once per ray, not once
// per edge (a third of each double-word side's products). Every point it is
// given, the ray's and the edges', in the filter's range
// (filter::all_in_range): its callers check them.
struct SideFilter {
  LineSides ls;
  const double* d;
  BV m[3];
  SideFilter(const double o[3], const double d_[3]) : ls(o, d_), d(d_) {
    using namespace filter;
    for (int k = 0; k < 3; ++k) {
      const int p = (k + 1) % 3, q = (k + 2) % 3;
      m[k] = sub(prod_exact(o[p], d[q]), prod_exact(o[q], d[p]));
    }
  }
  int side(const std::array<double, 3>& v, const std::array<double, 3>& w) const {
    using namespace filter;
    const int bound_side = ls.side_in_range(v, w);
    if (bound_side != 2) return bound_side;
    BV s = exact(0);
    for (int k = 0; k < 3; ++k) {
      const int p = (k + 1) % 3, q = (k + 2) % 3;
      const BV vw = sub(prod_exact(v[p], w[q]), prod_exact(v[q], w[p]));
      s = add(s, add(mul(exact(d[k]), vw), mul(m[k], sum_exact(w[k], -v[k]))));
    }
    const int sg = filter::sign(s);
    return sg == 0 ? 2 : sg;
  }
  // The same side product's exact sign (−1, 0, +1), by an expansion
  // (filter::Expansion): d·(v × w) as six products of three doubles, and
  // m·(w − v) with m_k = o_p d_q − o_q d_p and w_k − v_k each an exact sum
  // (2Prod, 2Sum): 72 doubles in all. Inputs in the filter's range.
  int exact_side(const double o[3], const std::array<double, 3>& v, const std::array<double, 3>& w) const {
    filter::Expansion x;
    for (int k = 0; k < 3; ++k) {
      const int p = (k + 1) % 3, q = (k + 2) % 3;
      x.add_product(d[k], v[p], w[q]);
      x.add_product(-d[k], v[q], w[p]);
      const filter::DW P = filter::two_prod(o[p], d[q]), Q = filter::two_prod(o[q], d[p]);
      const filter::DW diff = filter::two_sum(w[k], -v[k]);
      for (double mc : {P.hi, P.lo, -Q.hi, -Q.lo}) x.add_product(mc, diff.lo), x.add_product(mc, diff.hi);
    }
    return x.sign();
  }
  void triangle(const std::array<double, 3>& v0, const std::array<double, 3>& v1, const std::array<double, 3>& v2,
                int sg[3]) const {
    sg[0] = side(v0, v1);
    sg[1] = side(v1, v2);
    sg[2] = side(v2, v0);
  }
};

}  // namespace graze::exact::polygon_stage
