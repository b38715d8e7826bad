// exact/polygon_filtered.cpp — the filtered stages of the polygon and mesh
// oracles (exact/filter.hpp's double-word values with proven bounds, CGAL's
// exact predicates on doubles): each answers a case whole or gives it to
// the integer stage (exact/polygon.cpp, exact/mesh.cpp).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "exact/real.hpp"
#include "exact/error_bounds.hpp"
#include "exact/affine.hpp"
#include "exact/integers.hpp"
#include "exact/normals.hpp"
#include "exact/oracle.hpp"
#include "exact/filter.hpp"
#include "exact/preconditions.hpp"
#include "exact/predicates.hpp"
#include "exact/rounding.hpp"
#include "exact/polygon_stage.hpp"
#include "exact/polygon_vertices.hpp"
#include "exact/mesh_sides.hpp"

namespace graze::exact::polygon_stage {



// ================================================================ filtered
//
// The mesh oracle's filtered stage (exact/filter.hpp), which answers a case
// whole or not at all. Every triangle is either culled by the Plücker
// filter (its nonzero area proven by the degeneracy filter, unless the mesh
// was checked when read) or crossed strictly inside: its three side
// products of one sign beyond their bounds, so that its area is nonzero
// (the side products sum to d·N) and the line is not in its plane, with
// t = N·(v0 − o) / N·d, N = (v1 − v0) × (v2 − v0), a bounded double-word
// value whose sign is decided. The first hit is decided among the crossed
// triangles by disjoint enclosures, its t rounded, and its figures (the
// cancellation of N·w and N·d, the grazing label from the hit point
// projected on N's dominant axis) computed as the exact stage computes
// them. Anything else (a side or t it cannot sign, an edge or vertex
// contact, an in-plane ray, a near tie, a rounding it cannot prove, the
// exact t or the normal asked for) gives the case to the exact stage.



struct Crossing {
  int tri;
  int edge = -1;    // a crossing on edge v_edge → v_edge+1 (its side product exactly 0); −1 elsewhere
  int vertex = -1;  // a crossing at vertex v_vertex (the two side products of its edges exactly 0)
  BV t, N[3], nw[3], nd[3], num, den;
};

// The side of the plane through the edge a → b and the direction d on which
// the vertex c lies: sign((b − a)·((c − a) × d)), as the exact stage takes
// it for the two triangles on a crossed edge (opposite sides: the ray
// crosses the surface there; the same side: a fold it grazes). Bounded
// first, and exactly (filter::Expansion, 96 doubles) where the bound cannot
// tell.
int fold_side(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
              const double d[3]) {
  using namespace filter;
  BV ba[3], ca[3], x[3];
  for (int k = 0; k < 3; ++k) ba[k] = sum_exact(b[k], -a[k]), ca[k] = sum_exact(c[k], -a[k]);
  for (int k = 0; k < 3; ++k) {
    const int p = (k + 1) % 3, q = (k + 2) % 3;
    x[k] = sub(mul(ca[p], exact(d[q])), mul(ca[q], exact(d[p])));
  }
  const int bounded = filter::sign(dot3(ba, x));
  if (bounded == 1 || bounded == -1) return bounded;
  Expansion e;
  for (int k = 0; k < 3; ++k) {
    const int p = (k + 1) % 3, q = (k + 2) % 3;
    for (double u : {ba[k].hi, ba[k].lo})
      for (int j = 0; j < 2; ++j) {
        e.add_product(u, j ? ca[p].lo : ca[p].hi, d[q]);
        e.add_product(-u, j ? ca[q].lo : ca[q].hi, d[p]);
      }
  }
  return e.sign();
}

double projected_grazing(const std::array<double, 3>* const* v, int n, int axis, double px, double py, bool inside);

using filter::bounded;
using filter::combined;
using filter::ratio_comparison;
using filter::round_ratio_d;

// A polygon's (a triangle's) plane exactly, as expansions
// (filter::Expansion): Newell's normal N = Σ (v_i − v0) × (v_i+1 − v0) —
// for a triangle (v1 − v0) × (v2 − v0), for any polygon the exact stage's
// Σ v_i × v_i+1, the same vector — the terms N_k w_k, N_k d_k (w = v0 − o)
// and their sums N·w and N·d: for the figures and signs the bounded values
// could not prove (a plane point that cancels against the origin or lies
// on the boundary, a dominant axis tied between two equal components, t or
// a coordinate on a rounding midpoint).
struct ExactPlane {
  filter::Expansion N[3], nw[3], nd[3], num, den;
  ExactPlane(const double o[3], const double d[3], const std::array<double, 3>* const* v, int n) {
    using filter::DW;
    DW w[3];
    for (int k = 0; k < 3; ++k) w[k] = filter::two_sum((*v[0])[k], -o[k]);
    for (int i = 1; i + 1 < n; ++i) {
      DW a[3], b[3];
      for (int k = 0; k < 3; ++k)
        a[k] = filter::two_sum((*v[i])[k], -(*v[0])[k]), b[k] = filter::two_sum((*v[i + 1])[k], -(*v[0])[k]);
      for (int k = 0; k < 3; ++k) {
        const int p = (k + 1) % 3, q = (k + 2) % 3;
        for (double x : {a[p].hi, a[p].lo})
          for (double y : {b[q].hi, b[q].lo}) N[k].add_product(x, y);
        for (double x : {a[q].hi, a[q].lo})
          for (double y : {b[p].hi, b[p].lo}) N[k].add_product(-x, y);
      }
    }
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < N[k].n; ++i) {
        nw[k].add_product(N[k].e[i], w[k].lo), nw[k].add_product(N[k].e[i], w[k].hi);
        nd[k].add_product(N[k].e[i], d[k]);
      }
    num = combined(combined(nw[0], 1, nw[1], 1), 1, nw[2], 1);
    den = combined(combined(nd[0], 1, nd[1], 1), 1, nd[2], 1);
  }
  bool overflow() const {
    bool any = num.overflow || den.overflow;
    for (int k = 0; k < 3; ++k) any = any || N[k].overflow || nw[k].overflow || nd[k].overflow;
    return any;
  }
  // N's dominant axis, the first of equal magnitudes (dominant_axis_of, exactly).
  int dominant_axis() const {
    int axis = 0;
    for (int i = 1; i < 3; ++i) {
      const int si = N[i].sign(), sk = N[axis].sign();
      if (si == 0) continue;
      if (sk == 0 || combined(N[i], si, N[axis], -sk).sign() > 0) axis = i;
    }
    return axis;
  }
  // Coordinate j of the plane point o + (N·w / N·d) d times N·d, exactly:
  // o_j N·d + d_j N·w.
  filter::Expansion point_numerator(const double o[3], const double d[3], int j) const {
    filter::Expansion x;
    for (int i = 0; i < den.n; ++i) x.add_product(o[j], den.e[i]);
    for (int i = 0; i < num.n; ++i) x.add_product(d[j], num.e[i]);
    return x;
  }
  // sign(P_j − c) for the plane point P and a double c, exactly:
  // sign((o_j − c) N·d + d_j N·w) sign(N·d); 2 on overflow.
  int point_side(const double o[3], const double d[3], int j, double c) const {
    filter::Expansion x;
    const filter::DW oc = filter::two_sum(o[j], -c);
    for (int i = 0; i < den.n; ++i) x.add_product(oc.hi, den.e[i]), x.add_product(oc.lo, den.e[i]);
    for (int i = 0; i < num.n; ++i) x.add_product(d[j], num.e[i]);
    const int s = x.sign(), sd = den.sign();
    return s == 2 || sd == 2 || overflow() ? 2 : s * sd;
  }
};

// exact_cancellation over a plane's two groups of three terms (N·w's, N·d's).
bool exact_cancellation(const filter::Expansion* const terms[2], const filter::Expansion* const sums[2],
                        double& out) {
  const int n[2] = {3, 3};
  return filter::exact_cancellation(terms, n, sums, 2, out);
}

// A plane's t, cancellation and grazing label from its exact plane, as the
// exact stage gives them: t where `t` is asked for; the plane point where it
// is known to be a vertex (`at`), else rounded from its exact coordinates;
// the projection along N's dominant axis (`axis`, or the exact plane's
// where −1). False where a rounding is still not proven (or an expansion
// overflowed).
bool exact_figures(const ExactPlane& X, const double o[3], const double d[3], const std::array<double, 3>* const* v,
                   int n, const std::array<double, 3>* at, int axis, bool inside, unsigned formats, Rounded* t,
                   double& cancellation, double& grazing) {
  using namespace filter;
  if (X.overflow()) return false;
  if (t && !round_all_exactly(div(bounded(X.num), bounded(X.den)), formats, ratio_comparison(X.num, X.den), *t))
    return false;
  const Expansion* const terms[2] = {X.nw, X.nd};
  const Expansion* const sums[2] = {&X.num, &X.den};
  if (!exact_cancellation(terms, sums, cancellation)) return false;
  if (axis < 0) axis = X.dominant_axis();
  const int px_k = (axis + 1) % 3, py_k = (axis + 2) % 3;
  double px = 0, py = 0;
  if (at) {
    px = (*at)[px_k], py = (*at)[py_k];
  } else if (!round_ratio_d(X.point_numerator(o, d, px_k), X.den, px) ||
             !round_ratio_d(X.point_numerator(o, d, py_k), X.den, py)) {
    return false;
  }
  grazing = projected_grazing(v, n, axis, px, py, inside);
  return true;
}
bool exact_plane_figures(const double o[3], const double d[3], const std::array<double, 3>* v[3],
                         const std::array<double, 3>* at, unsigned formats, MeshResult& out) {
  const ExactPlane X(o, d, v, 3);
  return exact_figures(X, o, d, v, 3, at, -1, true, formats, &out.t, out.cancellation_bits, out.grazing);
}

// vertex_crossing on the doubles: whether the ray through mesh vertex vtx
// crosses the surface, as the exact stage decides it — every triangle
// around the vertex faces one way along d (fold_side of its opposite edge,
// nonzero and of one sign), their opposite edges form one cycle, and the
// cycle winds once around the vertex seen along d. The exact stage counts
// the winding in the plane ⟂ u with e1 = u × e_k (k the first smallest
// |u_k|), e2 = u × e1, by Sunday's rule: a link edge a → b counts +1 when
// it goes up across y = 0 (a.y ≤ 0 < b.y) with the vertex on its left
// (orient > 0), −1 when it goes down (b.y ≤ 0 < a.y) with it on the right.
// orient(a, b, 0) = |e1|² u·((a − V) × (b − V)) (Binet–Cauchy, e1 × e2 =
// |e1|² u), the same sign as the face's fold_side, which is one sign for
// all: so only the signs of the link vertices' y = (x − V)·e2 remain, with
// e2 = u_k u − |u|² e_k: y = d_k (w·d) − |d|² w_k, w = x − V (u is d times
// a power of two). Those by bounds, then exactly (48 doubles). Returns
// 0 or 1, or 2 where an expansion overflowed.
int filtered_vertex_crossing(const MeshInput& in, long long vtx) {
  using namespace filter;
  const auto& V = in.vertices[vtx];
  std::vector<std::pair<long long, long long>> link;
  int sign = 0;
  auto face = [&](long long x, long long y) { return fold_side(V, in.vertices[x], in.vertices[y], in.d); };
  if (const int l = vertex_link(in, vtx, face, link, sign); l != 1) return l;
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(in.d[i]) < std::fabs(in.d[k])) k = i;
  const double* d = in.d;
  auto y_sign = [&](long long x) {
    const auto& X = in.vertices[x];
    BV w[3];
    for (int j = 0; j < 3; ++j) w[j] = sum_exact(X[j], -V[j]);
    BV wd = exact(0), dd = exact(0);
    for (int j = 0; j < 3; ++j) wd = add(wd, mul(w[j], exact(d[j]))), dd = add(dd, prod_exact(d[j], d[j]));
    const int bounded_sign = filter::sign(sub(mul(exact(d[k]), wd), mul(dd, w[k])));
    if (bounded_sign == 1 || bounded_sign == -1) return bounded_sign;
    Expansion e;
    for (int j = 0; j < 3; ++j) {
      for (double part : {w[j].hi, w[j].lo}) e.add_product(part, d[j], d[k]);   // d_k (w·d)
      for (double part : {w[k].hi, w[k].lo}) e.add_product(-part, d[j], d[j]);  // −|d|² w_k
    }
    return e.sign();
  };
  int winding = 0;
  for (const auto& e : link) {
    const int ya = y_sign(e.first), yb = y_sign(e.second);
    if (ya == 2 || yb == 2) return 2;
    if (ya <= 0) {
      if (yb > 0 && sign > 0) ++winding;
    } else if (yb <= 0 && sign < 0) {
      --winding;
    }
  }
  return winding == 1 || winding == -1 ? 1 : 0;
}


// N = (v1 − v0) × (v2 − v0) (Newell's normal of the triangle), the terms
// N_k w_k and N_k d_k (w = v0 − o) and their sums N·w and N·d, bounded.
void triangle_plane(const double o[3], const double d[3], const std::array<double, 3>& v0,
                    const std::array<double, 3>& v1, const std::array<double, 3>& v2, Crossing& c) {
  using namespace filter;
  const BV a[3] = {sum_exact(v1[0], -v0[0]), sum_exact(v1[1], -v0[1]), sum_exact(v1[2], -v0[2])};
  const BV b[3] = {sum_exact(v2[0], -v0[0]), sum_exact(v2[1], -v0[1]), sum_exact(v2[2], -v0[2])};
  for (int k = 0; k < 3; ++k) {
    const int p = (k + 1) % 3, q = (k + 2) % 3;
    c.N[k] = sub(mul(a[p], b[q]), mul(a[q], b[p]));
  }
  for (int k = 0; k < 3; ++k) {
    c.nw[k] = mul(c.N[k], sum_exact(v0[k], -o[k]));
    c.nd[k] = mul(c.N[k], exact(d[k]));
  }
  c.num = add(add(c.nw[0], c.nw[1]), c.nw[2]);
  c.den = add(add(c.nd[0], c.nd[1]), c.nd[2]);
}

// The dominant axis of N (the first of equal magnitudes), or −1 where the
// bounds cannot order the components.
int dominant_axis_of(const BV N[3]) {
  using namespace filter;
  using filter::sign;
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    const int si = sign(N[i]), sk = sign(N[axis]);
    if (si == 2 || sk == 2) return -1;
    if (si == 0) continue;
    const int c = sk == 0 ? 1 : sign(sub(abs(N[i]), abs(N[axis])));
    if (c == 2) return -1;
    if (c > 0) axis = i;
  }
  return axis;
}

// The grazing label of the plane point o + t d against a polygon, as the
// exact stage computes it (grazing_of on the projection along `axis`, N's
// dominant axis).
// The label of a plane point (px, py) already in the projection along `axis`.
double projected_grazing(const std::array<double, 3>* const* v, int n, int axis, double px, double py, bool inside) {
  const int px_k = (axis + 1) % 3, py_k = (axis + 2) % 3;
  Scratch<std::array<double, 2>> poly(n);
  for (int k = 0; k < n; ++k) poly[k] = {(*v[k])[px_k], (*v[k])[py_k]};
  return grazing_of(poly.data(), n, px, py, inside);
}
bool plane_point_grazing(const double o[3], const double d[3], const std::array<double, 3>* const* v, int n, int axis,
                         const BV& t, bool inside, double& out) {
  using namespace filter;
  const int px_k = (axis + 1) % 3, py_k = (axis + 2) % 3;
  double px = 0, py = 0;
  if (!round_d(add(exact(o[px_k]), mul(t, exact(d[px_k]))), px) ||
      !round_d(add(exact(o[py_k]), mul(t, exact(d[py_k]))), py))
    return false;
  out = projected_grazing(v, n, axis, px, py, inside);
  return true;
}
// `at`: the plane point where it is known to be a vertex (a vertex contact:
// the point is that vertex exactly, no rounding to prove).
bool triangle_grazing(const double o[3], const double d[3], const std::array<double, 3>* v[3], const Crossing& c,
                      const BV& t, const std::array<double, 3>* at, double& out) {
  const int axis = dominant_axis_of(c.N);
  if (axis < 0) return false;
  if (!at) return plane_point_grazing(o, d, v, 3, axis, t, true, out);
  out = projected_grazing(v, 3, axis, (*at)[(axis + 1) % 3], (*at)[(axis + 2) % 3], true);
  return true;
}

// A polygon's answer from its bounded plane — the terms N_k w_k and N_k d_k
// (w = v0 − o), their sums N·w and N·d of proven signs sn, sd — and where
// its plane point lies (`located`: inside, on edge or vertex `index`, or
// outside): the verdict, t rounded, the cancellation of both sums and the
// grazing label in the projection along `axis`, each as the exact stage
// gives it (a point behind the origin is a miss, its label still that of
// where it lies; at a vertex the point is the vertex). Where a bounded
// value cannot prove a rounding, the exact plane (`X`, formed here if the
// caller has not) does; false where neither can.
bool plane_answer(const PolygonInput& in, int axis, const BV nw[3], const BV nd[3], const BV& num, const BV& den,
                  int sn, int sd, PolygonVerdict located, int index, unsigned formats, std::optional<ExactPlane>& X,
                  PolygonResult& r) {
  using namespace filter;
  const bool inside = located != PolygonVerdict::miss, has_t = inside && sn == sd;
  if (has_t) {
    r.verdict = located;
    r.where = index;
    r.has_t = true;
  }
  Scratch<const std::array<double, 3>*> vs(in.count);
  for (int i = 0; i < in.count; ++i) vs[i] = &in.vertices[i];
  const std::array<double, 3>* at = located == PolygonVerdict::vertex ? vs[index] : nullptr;
  const BV t = div(num, den);
  bool ok = (!has_t || round_all(t, formats, r.t)) && max_cancellation(nw, 3, num, nd, 3, den, r.cancellation_bits);
  if (ok && at) {
    r.grazing = projected_grazing(vs.data(), in.count, axis, (*at)[(axis + 1) % 3], (*at)[(axis + 2) % 3], true);
  } else if (ok) {
    ok = plane_point_grazing(in.o, in.d, vs.data(), in.count, axis, t, inside, r.grazing);
  }
  if (ok) return true;
  if (!X) X.emplace(in.o, in.d, vs.data(), in.count);
  return exact_figures(*X, in.o, in.d, vs.data(), in.count, at, axis, inside, formats, has_t ? &r.t : nullptr,
                       r.cancellation_bits, r.grazing);
}

// The filtered stage of a triangle (a polygon of 3 vertices): a line that
// crosses it inside (three Plücker sides of one sign), on an edge (one side
// exactly 0) or at a vertex (two), the sides the bound leaves signed
// exactly, or misses its closure (two of opposite signs, its area proven
// nonzero), with the plane parameter's sign decided; then the verdict, t,
// the cancellation and the grazing label as the exact stage gives them. A
// ray in or parallel to the plane, an origin on it, and the normal or exact
// t asked for go to the exact stage.
bool filtered_triangle(const PolygonInput& in, unsigned formats, PolygonResult& out) {
  using namespace filter;
  using filter::sign;
  if (formats & (kExactT | kNormal)) return false;
  const auto &v0 = in.vertices[0], &v1 = in.vertices[1], &v2 = in.vertices[2];
  // Beyond the filter's range (after polygon()'s scaling, where it could
  // not scale): counted as fallen to the exact stage.
  if (!all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2])) return decided(decision::polygon_triangle, false);
  for (const auto* v : {&v0, &v1, &v2})
    if (!all_in_range((*v)[0], (*v)[1], (*v)[2])) return decided(decision::polygon_triangle, false);
  const SideFilter side_filter(in.o, in.d);
  int sg[3];
  side_filter.triangle(v0, v1, v2, sg);
  auto opposite = [&] {
    return (sg[0] == 1 || sg[1] == 1 || sg[2] == 1) && (sg[0] == -1 || sg[1] == -1 || sg[2] == -1);
  };
  const std::array<double, 3>* v[3] = {&v0, &v1, &v2};
  if (!opposite())  // the sides the bounds leave, exactly (0 on an edge's line)
    for (int e = 0; e < 3; ++e)
      if (sg[e] == 2) sg[e] = side_filter.exact_side(in.o, *v[e], *v[(e + 1) % 3]);
  const int zeros = (sg[0] == 0) + (sg[1] == 0) + (sg[2] == 0);
  const bool outside = opposite();
  // Inside, on edge e (its side 0, the others of one sign), at the vertex
  // where two zero sides' edges meet (locate's indices, as quick_triangle
  // gives them); three zeros (in the plane, or degenerate) and any side an
  // expansion could not sign go to the exact stage.
  PolygonVerdict located = PolygonVerdict::miss;
  int index = -1;
  if (!outside) {
    if (zeros > 2 || sg[0] == 2 || sg[1] == 2 || sg[2] == 2) return decided(decision::polygon_triangle, false);
    located = zeros == 0 ? PolygonVerdict::hit : zeros == 1 ? PolygonVerdict::edge : PolygonVerdict::vertex;
    if (zeros == 1) index = sg[0] == 0 ? 0 : sg[1] == 0 ? 1 : 2;
    if (zeros == 2) index = sg[0] != 0 ? 2 : sg[1] != 0 ? 0 : 1;
  }
  if (outside && !proven_nondegenerate(v0, v1, v2)) return decided(decision::polygon_triangle, false);
  Crossing c;
  triangle_plane(in.o, in.d, v0, v1, v2, c);
  const int sn = sign(c.num), sd = sign(c.den);
  // A parallel ray (D = 0) or an origin on the plane goes to the exact stage.
  if (!decided(decision::polygon_triangle, (sd == 1 || sd == -1) && (sn == 1 || sn == -1))) return false;
  std::optional<ExactPlane> X;
  int axis = dominant_axis_of(c.N);
  if (axis < 0) {
    X.emplace(in.o, in.d, v, 3);
    axis = X->overflow() ? -1 : X->dominant_axis();
  }
  PolygonResult r;
  r.convex = true;
  if (!decided(decision::polygon_round, axis >= 0 && plane_answer(in, axis, c.nw, c.nd, c.num, c.den, sn, sd, located,
                                                                   index, formats, X, r)))
    return false;
  out = std::move(r);
  return true;
}

// ---- Polygons of four or more vertices.
//
// The validity checks of prepare_with on the vertices as doubles: the
// coincidences, collinearities, coplanarities, 2D orientations and turns
// are CGAL's exact predicates on the doubles themselves (exact/predicates),
// so they decide exactly what the integer checks decide; the dominant axes
// and Newell's normal N are bounded double-word values (N from the
// vertices' differences to v0: the same vector, with less cancellation
// for a polygon far from the origin), undecided on a near or exact tie.
struct DoubleVertices {
  using P2 = pred::P2;
  struct N3 {
    BV c[3];
  };
  const std::array<double, 3>* v;
  int n;
  int k3 = -1;
  bool same(int i, int j) const { return v[i] == v[j]; }
  int plane_triple() {
    for (int k = 2; k < n; ++k)
      if (!pred::collinear(v[0], v[1], v[k])) return k3 = k;
    return -1;
  }
  bool off_plane(int i) const { return pred::orientation(v[0], v[1], v[k3], v[i]) != 0; }
  BV diff(int i, int k) const { return filter::sum_exact(v[i][k], -v[0][k]); }
  int plane_axis() const {
    using namespace filter;
    BV N[3];
    for (int k = 0; k < 3; ++k) {
      const int p = (k + 1) % 3, q = (k + 2) % 3;
      N[k] = sub(mul(diff(1, p), diff(k3, q)), mul(diff(1, q), diff(k3, p)));
    }
    const int axis = dominant_axis_of(N);
    return axis < 0 ? -2 : axis;
  }
  int newell(N3& N) const {
    using namespace filter;
    for (auto& c : N.c) c = exact(0);
    for (int i = 1; i + 1 < n; ++i)  // Σ (v_i − v0) × (v_i+1 − v0): the terms at v0 vanish
      for (int k = 0; k < 3; ++k) {
        const int p = (k + 1) % 3, q = (k + 2) % 3;
        N.c[k] = add(N.c[k], sub(mul(diff(i, p), diff(i + 1, q)), mul(diff(i, q), diff(i + 1, p))));
      }
    int zeros = 0;
    for (const auto& c : N.c) {
      const int sg = filter::sign(c);
      if (sg == 2) return -2;
      zeros += sg == 0;
    }
    if (zeros == 3) return -1;
    const int axis = dominant_axis_of(N.c);
    return axis < 0 ? -2 : axis;
  }
  P2 proj(int i, int axis) const { return {v[i][(axis + 1) % 3], v[i][(axis + 2) % 3]}; }
};

// The filtered stage of a polygon of 4 or more vertices: valid or not (with
// the exact stage's error) by prepare_with on the doubles; then the plane
// parameter t = N·(v0 − o) / N·d of signed numerator and denominator, and
// the plane point P = o + t d located by Sunday's winding number in the
// projection along N's dominant axis k without forming P: for an edge
// a → b, orient_k(a, b, P) = λ N_k where (b − a) × (P − a) = λ N, and the
// line's Plücker side of the edge is [d, a − o, b − o] = [d, a − P, b − P]
// = λ N·d, so sign orient_k = sign(side) sign(N·d) sign(N_k); and P's
// second projected coordinate against a vertex's, sign(P_y − a_y) =
// sign((o_y − a_y) N·d + N·w d_y) sign(N·d). A side or a comparison the
// bounds cannot sign is taken exactly (the side's expansion, the exact
// plane's point_side), zero included, and a point on the boundary is
// located as locate() locates it. A ray parallel to the plane or an origin
// on it goes to the exact stage, as does any rounding neither the bounded
// nor the exact plane can prove.
bool filtered_polygon(const PolygonInput& in, unsigned formats, PolygonResult& out, std::optional<bool>& valid_convex) {
  using namespace filter;
  using filter::sign;
  if (formats & (kExactT | kNormal)) return false;
  if (!all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2])) return decided(decision::polygon_valid, false);
  const int n = in.count;
  for (int i = 0; i < n; ++i)
    if (!all_in_range(in.vertices[i][0], in.vertices[i][1], in.vertices[i][2])) return decided(decision::polygon_valid, false);
  DoubleVertices k{in.vertices, n};
  const auto pr = prepare_with(k);
  if (!decided(decision::polygon_valid, !pr.undecided)) return false;
  PolygonResult r;
  if (!pr.error.empty()) {
    r.valid = false;
    r.error = pr.error;
    out = std::move(r);
    return true;
  }
  valid_convex = pr.convex;
  const BV* N = pr.normal.c;
  BV nw[3], nd[3];
  for (int j = 0; j < 3; ++j) {
    nw[j] = mul(N[j], sum_exact(in.vertices[0][j], -in.o[j]));
    nd[j] = mul(N[j], exact(in.d[j]));
  }
  const BV num = add(add(nw[0], nw[1]), nw[2]), den = add(add(nd[0], nd[1]), nd[2]);
  const int sn = sign(num), sd = sign(den);
  const int axis = pr.axis, yk = (axis + 2) % 3;
  if (!((sd == 1 || sd == -1) && (sn == 1 || sn == -1))) return decided(decision::polygon_locate, false);
  const int s_axis = sign(N[axis]);  // nonzero: the dominant component of a nonzero N
  const int xk = (axis + 1) % 3;
  // The exact plane, formed at the first sign the bounds cannot tell.
  std::optional<ExactPlane> X;
  Scratch<const std::array<double, 3>*> vs(n);
  for (int i = 0; i < n; ++i) vs[i] = &in.vertices[i];
  // sign(P_c − v_c) for P's coordinate c against a vertex's: bounded, else exact.
  auto point_side = [&](int c, const std::array<double, 3>& v) {
    const int s = sign(add(mul(sum_exact(in.o[c], -v[c]), den), mul(num, exact(in.d[c]))));
    if (s == 1 || s == -1) return s * sd;
    if (!X) X.emplace(in.o, in.d, vs.data(), n);
    return X->point_side(in.o, in.d, c, v[c]);
  };
  Scratch<int> above(n);  // sign(P_y − v_y)
  for (int i = 0; i < n; ++i) {
    above[i] = point_side(yk, in.vertices[i]);
    if (above[i] == 2) return decided(decision::polygon_locate, false);
  }
  const SideFilter sides(in.o, in.d);
  int winding = 0, index = -1;
  PolygonVerdict located = PolygonVerdict::miss;
  for (int i = 0; i < n && index < 0; ++i) {
    const int j = (i + 1) % n;
    const auto &a = in.vertices[i], &b = in.vertices[j];
    int side = sides.side(a, b);
    if (side == 2) side = sides.exact_side(in.o, a, b);
    if (side == 2) return decided(decision::polygon_locate, false);
    const int o = side * sd * s_axis;
    if (o == 0) {  // P on the edge's line: on the closed edge when between a and b in both coordinates
      const int ax = point_side(xk, a), bx = point_side(xk, b);
      if (ax == 2 || bx == 2) return decided(decision::polygon_locate, false);
      if (ax * bx <= 0 && above[i] * above[j] <= 0) {
        if (ax == 0 && above[i] == 0) {
          located = PolygonVerdict::vertex, index = i;
        } else if (bx == 0 && above[j] == 0) {
          located = PolygonVerdict::vertex, index = j;
        } else {
          located = PolygonVerdict::edge, index = i;
        }
        break;
      }
    }
    // Sunday's winding number, as locate counts it: a.y ≤ P.y is above[i] ≥ 0.
    if (above[i] >= 0) {
      if (above[j] < 0 && o > 0) ++winding;
    } else if (above[j] >= 0 && o < 0) {
      --winding;
    }
  }
  if (index < 0) located = winding != 0 ? PolygonVerdict::hit : PolygonVerdict::miss;
  count(decision::polygon_locate, true);
  r.convex = pr.convex;
  if (!decided(decision::polygon_round,
               plane_answer(in, axis, nw, nd, num, den, sn, sd, located, index, formats, X, r)))
    return false;
  out = std::move(r);
  return true;
}

// Validity without a ray: the double-word representation where every
// vertex is in its range and it decides (its predicates are exact; only
// a tie in the normal's dominant axis leaves it undecided), else the
// integers'. The same checks as polygon()'s, so the same answer and error.
bool valid_by_doubles(const std::array<double, 3>* vertices, int count, std::string* error, bool& decided) {
  decided = false;
  for (int i = 0; i < count; ++i)
    if (!filter::all_in_range(vertices[i][0], vertices[i][1], vertices[i][2])) return false;
  DoubleVertices k{vertices, count};
  const auto pr = prepare_with(k);
  if (pr.undecided) return false;
  decided = true;
  if (error) *error = pr.error;
  return pr.error.empty();
}

// `sides` keeps the Plücker side signs of the triangles it reached (the
// first sides.size()), which the exact stage reuses when this fails: +1, −1,
// 0 where an expansion proved it, 2 where nothing did.
//
// A crossing on an edge (one side product exactly 0, the other two of one
// sign) is decided here too: the ray's line meets the plane (N·d ≠ 0) on
// that edge's line, inside the edge, so every triangle on the same mesh
// edge is met at the same point and the same t — no enclosure need tell
// them apart. The contact is then the edge's: its border from the edge's
// uses, its crossing from the fold sides of the two triangles' third
// vertices (fold_side), as the exact stage takes them. At a vertex (two
// zero sides) likewise: every triangle around it meets the ray there, and
// the contact is the vertex's — its border from its edges' uses, its
// crossing from the winding of its link (filtered_vertex_crossing). An
// in-plane triangle (three zero sides), an origin on a plane and inputs
// beyond the filter's range go to the exact stage; so does a first hit
// whose figures even its exact plane (ExactPlane) cannot round.
bool filtered_mesh(const MeshInput& in, const std::vector<int>* tried, unsigned formats, MeshResult& r,
                   std::vector<std::array<int, 3>>& sides) {
  using namespace filter;
  if (formats & (kExactT | kNormal)) return false;
  if (!all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2])) return decided(decision::mesh_first, false);
  const int tried_count = tried ? static_cast<int>(tried->size()) : in.triangle_count;
  sides.reserve(static_cast<std::size_t>(tried_count));
  if (in.index) {  // checked once, when the index was made
    if (!in.index->in_filter_range) return decided(decision::triangle_crossing, false);
  } else {
    for (int i = 0; i < in.vertex_count; ++i)  // once per vertex, not at each of its triangles
      if (!all_in_range(in.vertices[i][0], in.vertices[i][1], in.vertices[i][2]))
        return decided(decision::triangle_crossing, false);
  }
  std::vector<Crossing> hits;
  unsigned long long culled = 0, proven_area = 0;
  const SideFilter side_filter(in.o, in.d);
  for (int j = 0; j < tried_count; ++j) {
    const int i = tried ? (*tried)[j] : j;
    const auto& t = in.triangles[i];
    const std::array<double, 3>* v[3] = {&in.vertices[t[0]], &in.vertices[t[1]], &in.vertices[t[2]]};
    // The sides by the double bound, then (unless two already differ)
    // exactly: the double-word stage between them, which the exact zeros
    // of seams defeat anyway, cost more than it saved (mesh/seams' oracle
    // 6.4 -> 5.9 us a case without it).
    int sg[3];
    for (int e = 0; e < 3; ++e) sg[e] = side_filter.ls.side_in_range(*v[e], *v[(e + 1) % 3]);
    auto opposite = [&] {
      return (sg[0] == 1 || sg[1] == 1 || sg[2] == 1) && (sg[0] == -1 || sg[1] == -1 || sg[2] == -1);
    };
    if (!opposite())
      for (int e = 0; e < 3; ++e)
        if (sg[e] == 2) sg[e] = side_filter.exact_side(in.o, *v[e], *v[(e + 1) % 3]);
    sides.push_back({sg[0], sg[1], sg[2]});
    if (opposite()) {
      ++culled;
      if (!in.checked_nondegenerate) {
        if (!proven_nondegenerate(*v[0], *v[1], *v[2])) return decided(decision::triangle_degenerate, false);
        ++proven_area;
      }
      continue;
    }
    const int zeros = (sg[0] == 0) + (sg[1] == 0) + (sg[2] == 0);
    if (zeros > 2 || sg[0] == 2 || sg[1] == 2 || sg[2] == 2) return decided(decision::triangle_crossing, false);
    // Crossed: t = N·w / N·d, w = v0 − o. One zero side: on that edge;
    // two: at the vertex where their edges meet (edges e and e + 1 at
    // vertex e + 1), as quick_triangle names them.
    Crossing c;
    c.tri = i;
    if (zeros == 1) c.edge = sg[0] == 0 ? 0 : sg[1] == 0 ? 1 : 2;
    if (zeros == 2) c.vertex = sg[0] != 0 ? 2 : sg[1] != 0 ? 0 : 1;
    triangle_plane(in.o, in.d, *v[0], *v[1], *v[2], c);
    const int sn = sign(c.num), sd = sign(c.den);
    if (sd != 1 && sd != -1) return decided(decision::triangle_crossing, false);
    if (sn != 1 && sn != -1) return decided(decision::triangle_crossing, false);  // t = 0 or unsigned
    count(decision::triangle_crossing, true);
    if (sn != sd) continue;  // behind the origin
    c.t = div(c.num, c.den);
    hits.push_back(c);
  }
  // Counted only now: on a failure the exact stage culls them again, and counts them there.
  count(decision::triangle_cull, true, culled);
  count(decision::triangle_degenerate, true, proven_area);
  if (hits.empty()) return true;  // a miss (r as constructed)
  // The mesh edge of an edge crossing, as the pair of its vertex indices.
  auto edge_of = [&](const Crossing& c) {
    const auto& t = in.triangles[c.tri];
    const long long a = t[c.edge], b = t[(c.edge + 1) % 3];
    return std::pair<long long, long long>{std::min(a, b), std::max(a, b)};
  };
  auto same_point = [&](const Crossing& x, const Crossing& y) {
    if (x.vertex >= 0 && y.vertex >= 0) return in.triangles[x.tri][x.vertex] == in.triangles[y.tri][y.vertex];
    return x.edge >= 0 && y.edge >= 0 && edge_of(x) == edge_of(y);
  };
  // The first hit, by disjoint enclosures (or one point of one edge); the
  // first of equal t in triangle order, as the exact stage has it.
  std::size_t best = 0;
  for (std::size_t i = 1; i < hits.size(); ++i) {
    if (same_point(hits[i], hits[best])) continue;
    const int c = sign(sub(hits[i].t, hits[best].t));
    if (c == 2 || c == 0) return decided(decision::mesh_first, false);
    if (c < 0) best = i;
  }
  const Crossing& h = hits[best];
  MeshResult out;
  // t, the cancellation and the grazing label of the hit point and the
  // vertices projected on N's dominant axis, as the exact stage gives them
  // (a point on an edge or at a vertex is inside the closed triangle; at a
  // vertex it is that vertex): from the bounded plane, else from the exact
  // one.
  const std::array<double, 3>* vs[3] = {&in.vertices[in.triangles[h.tri][0]], &in.vertices[in.triangles[h.tri][1]],
                                        &in.vertices[in.triangles[h.tri][2]]};
  const std::array<double, 3>* at = h.vertex >= 0 ? vs[h.vertex] : nullptr;
  if (!(round_all(h.t, formats, out.t) && max_cancellation(h.nw, 3, h.num, h.nd, 3, h.den, out.cancellation_bits) &&
        triangle_grazing(in.o, in.d, vs, h, h.t, at, out.grazing)) &&
      !exact_plane_figures(in.o, in.d, vs, at, formats, out))
    return decided(decision::mesh_first, false);
  out.hit = true;
  out.triangle = h.tri;
  for (const auto& x : hits)
    if (&x == &h || same_point(x, h)) out.first_hits.push_back(x.tri);
  if (h.edge >= 0) {
    out.on = Contact::edge;
    // The edge's uses, and for two the third vertices' fold sides, in
    // triangle order.
    const auto e = edge_of(h);
    long long third[2];
    const int uses = edge_thirds(in, e, third);
    int fold[2] = {0, 0};
    if (uses == 2)
      for (int k = 0; k < 2; ++k) fold[k] = fold_side(in.vertices[e.first], in.vertices[e.second], in.vertices[third[k]], in.d);
    if (fold[0] == 2 || fold[1] == 2) return decided(decision::mesh_first, false);
    out.border = uses == 1;
    out.crossing = uses == 2 && fold[0] * fold[1] < 0;
  } else if (h.vertex >= 0) {
    out.on = Contact::vertex;
    // On the border when an edge at the vertex has one use; crossed when
    // not and the triangles around it wind once (filtered_vertex_crossing).
    const long long vtx = in.triangles[h.tri][h.vertex];
    out.border = vertex_on_border(in, vtx);
    const int crossing = out.border ? 0 : filtered_vertex_crossing(in, vtx);
    if (crossing == 2) return decided(decision::mesh_first, false);
    out.crossing = crossing == 1;
  } else {
    out.on = Contact::face;
  }
  count(decision::mesh_first, true);
  r = std::move(out);
  return true;
}


}  // namespace graze::exact::polygon_stage
