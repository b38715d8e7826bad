// exact/polygon.cpp — the exact oracle for planar polygons: its integer
// stage (the mesh oracle, exact/mesh.cpp, shares it; the filtered stages
// are exact/polygon_filtered.cpp).
//
// All coordinates (vertices, origin, direction) become integers over one
// power of two 2^E. Newell's normal N = Σ v_i × v_i+1 is then an integer
// vector (twice the area vector), the plane parameter t = N·(v0 − o) / N·u
// a ratio of integers p/q, and the hit point P = o + (p/q) u is handled as
// the integer vector P q = o q + p u. Every test on it — on an edge, at a
// vertex, inside — is an integer orientation sign in the dominant-axis
// projection, which is exact and one-to-one on the polygon's plane.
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

namespace graze::exact {

std::string_view to_string(PolygonVerdict v) {
  switch (v) {
    case PolygonVerdict::miss: return "miss";
    case PolygonVerdict::hit: return "hit";
    case PolygonVerdict::edge: return "edge";
    case PolygonVerdict::vertex: return "vertex";
    case PolygonVerdict::in_plane: return "in-plane";
  }
  return "?";
}

namespace polygon_stage {





ScaledGeometry scale_all(const double o[3], const double d[3], const std::array<double, 3>* vs, int n) {
  std::vector<double> points = {o[0], o[1], o[2]};
  for (int i = 0; i < n; ++i) points.insert(points.end(), vs[i].begin(), vs[i].end());
  ScaledGeometry s;
  s.E = detail::common_exponent(points.begin(), points.end());
  s.Eu = detail::common_exponent({d[0], d[1], d[2]});
  for (int k = 0; k < 3; ++k) {
    s.o[k] = detail::scaled(o[k], s.E);
    s.u[k] = detail::scaled(d[k], s.Eu);
  }
  s.src = vs;
  s.cache.resize(static_cast<std::size_t>(n));
  return s;
}
ScaledGeometry scale_indexed(const double o[3], const double d[3], const MeshIndex& index) {
  ScaledGeometry s;
  // scale_all's E: the least low-bit exponent over o's and the vertices'
  // nonzero coordinates (0 where all are zero), the vertices' from the index.
  bool any = index.any_nonzero;
  s.E = index.low_exponent;
  for (int k = 0; k < 3; ++k)
    if (o[k] != 0) {
      const long e = detail::low_exponent(o[k]);
      s.E = any ? std::min(s.E, e) : e;
      any = true;
    }
  s.Eu = detail::common_exponent({d[0], d[1], d[2]});
  for (int k = 0; k < 3; ++k) {
    s.o[k] = detail::scaled(o[k], s.E);
    s.u[k] = detail::scaled(d[k], s.Eu);
  }
  s.src = index.vertices;
  s.sparse = true;
  return s;
}
// Under a transform (exact/affine.hpp): the model path's ray adj(o − b),
// adj d against the vertices det·v, or the world path's ray against A v + b,
// every vertex made integers at once, over the points' power of two (the
// direction over its own, as in scale_all).
ScaledGeometry scale_transformed(const double o[3], const double d[3], const std::array<double, 3>* vs, int n,
                         const detail::ExactAffine& X, Space space) {
  detail::D3 O, U;
  std::vector<detail::D3> V(static_cast<std::size_t>(n));
  if (space == Space::model) {
    detail::model_ray(X, o, d, O, U);
    for (int i = 0; i < n; ++i) V[i] = detail::times_det(X, vs[i].data());
  } else {
    O = detail::d3(o), U = detail::d3(d);
    for (int i = 0; i < n; ++i) V[i] = detail::apply(X, vs[i].data());
  }
  std::vector<detail::Dyadic> points(O.begin(), O.end());
  for (const auto& v : V) points.insert(points.end(), v.begin(), v.end());
  ScaledGeometry s;
  s.E = detail::common_exponent(points.begin(), points.end());
  s.Eu = detail::common_exponent(U.begin(), U.end());
  auto z3 = [](const detail::D3& v, long E) {
    return Z3{detail::scaled(v[0], E), detail::scaled(v[1], E), detail::scaled(v[2], E)};
  };
  s.o = z3(O, s.E), s.u = z3(U, s.Eu);
  s.cache.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) s.cache[i] = z3(V[i], s.E);
  return s;
}
// The world normal of a face whose normal in the space computed in is N
// (Newell's, or a triangle's cross product): the inverse transpose of the
// model normal, s adjᵀ N on the model path; on the world path N is already
// cof(A) N_model = adjᵀ N_model, turned by s = sign det (a mirroring map
// reverses the winding, not the normal).
Normal face_normal(const Z3& N, const detail::ExactAffine* X, Space space, unsigned formats) {
  if (!X) return detail::unit_normal(N.data(), formats);
  Z3 w = N;
  if (space == Space::model) {
    const detail::D3 n{detail::Dyadic{N[0], 0}, detail::Dyadic{N[1], 0}, detail::Dyadic{N[2], 0}};
    const detail::D3 m = detail::inverse_transpose(*X, n);
    const long E = detail::common_exponent(m.begin(), m.end());
    for (int k = 0; k < 3; ++k) w[k] = detail::scaled(m[k], E);
  } else if (X->det_sign < 0) {
    for (auto& x : w) x = -x;
  }
  return detail::unit_normal(w.data(), formats);
}

// The plane parameter t = (p/q) 2^(E − Eu) of a shot's p/q, rounded to
// the formats (and exact, with kExactT).
void round_t(const ScaledGeometry& s, const Z& p, const Z& q, unsigned formats, Rounded& t, ExactRealPtr& t_exact) {
  Z tp = p, tq = q;
  if (s.E > s.Eu) mpz_mul_2exp(tp.get_mpz_t(), tp.get_mpz_t(), static_cast<mp_bitcnt_t>(s.E - s.Eu));
  if (s.Eu > s.E) mpz_mul_2exp(tq.get_mpz_t(), tq.get_mpz_t(), static_cast<mp_bitcnt_t>(s.Eu - s.E));
  t = detail::round_ratio(tp, tq, formats);
  if (formats & kExactT) t_exact = detail::rational_real(tp, tq, t);
}

std::vector<Z3> all_vertices(const ScaledGeometry& s) {
  std::vector<Z3> v;
  for (std::size_t i = 0; i < s.cache.size(); ++i) v.push_back(s.vertex(static_cast<long long>(i)));
  return v;
}


Location locate(const std::vector<ZPoint2>& poly, const ZPoint2& pq, const Z& q) {
  const int n = static_cast<int>(poly.size());
  int winding = 0;
  for (int i = 0; i < n; ++i) {
    const ZPoint2 a{poly[i].x * q, poly[i].y * q}, b{poly[(i + 1) % n].x * q, poly[(i + 1) % n].y * q};
    const Z o = orient(a, b, pq);
    if (sgn(o) == 0 && on_segment(a, b, pq)) {
      if (a.x == pq.x && a.y == pq.y) return {PolygonVerdict::vertex, i};
      if (b.x == pq.x && b.y == pq.y) return {PolygonVerdict::vertex, (i + 1) % n};
      return {PolygonVerdict::edge, i};
    }
    // Sunday's winding number: upward crossings with P left of the edge,
    // downward crossings with P right of it.
    if (a.y <= pq.y) {
      if (b.y > pq.y && sgn(o) > 0) ++winding;
    } else if (b.y <= pq.y && sgn(o) < 0) {
      --winding;
    }
  }
  return {winding != 0 ? PolygonVerdict::hit : PolygonVerdict::miss, -1};
}


// Signed distance of the point from the polygon's boundary relative to its
// longest edge, in double from the exact point (a label for plots).
// The same from the point and the projected vertices in double (the
// filtered stage's: binary scaling of every input commutes with each
// rounding here, so scaled and unscaled inputs in range give the same bits).
double grazing_of(const std::array<double, 2>* poly, int n, double px, double py, bool inside) {
  double best = INFINITY, longest = 0;
  for (int i = 0; i < n; ++i) {
    const double ax = poly[i][0], ay = poly[i][1];
    const double bx = poly[(i + 1) % n][0], by = poly[(i + 1) % n][1];
    const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
    longest = std::max(longest, std::sqrt(l2));
    double s = l2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / l2 : 0;
    s = std::min(1.0, std::max(0.0, s));
    const double dx = px - (ax + s * ex), dy = py - (ay + s * ey);
    best = std::min(best, std::sqrt(dx * dx + dy * dy));
  }
  if (!(longest > 0) || !std::isfinite(longest)) return std::numeric_limits<double>::quiet_NaN();
  return (inside ? -best : best) / longest;
}
double grazing_of(const std::vector<ZPoint2>& poly, const ZPoint2& pq, const Z& q, bool inside) {
  std::vector<std::array<double, 2>> p(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) p[i] = {poly[i].x.get_d(), poly[i].y.get_d()};
  return grazing_of(p.data(), static_cast<int>(p.size()), to_d(pq.x, q),
                    to_d(pq.y, q), inside);
}




Prepared prepare(const std::vector<Z3>& v) {
  IntegerVertices k{v};
  return prepare_with(k);
}
// A polygon already found valid by the same checks on its doubles
// (filtered_polygon; CGAL's exact predicates decide what the integer ones
// do): only what the exact stage uses — Newell's normal in integers, the
// projections on its dominant axis, and the convexity found there (the
// validity checks, pairs of edges among them, are not run twice).
Prepared prepare_valid(const std::vector<Z3>& v, bool convex) {
  IntegerVertices k{v};
  Prepared p;
  p.axis = k.newell(p.normal);  // ≥ 0: a valid polygon's Newell normal is nonzero
  for (int i = 0; i < k.n; ++i) p.proj.push_back(k.proj(i, p.axis));
  p.convex = convex;
  return p;
}

// A polygon's: the plane point located by its projection (locate()).
PlaneHit shoot(const ScaledGeometry& s, const std::vector<Z3>& v, const Prepared& pr) {
  PlaneHit sh;
  const Z3 w = sub3(v[0], s.o);
  const Z3& n = pr.normal;
  const Z num = dot3(n, w), den = dot3(n, s.u);
  if (sgn(den) == 0) {
    sh.verdict = sgn(num) == 0 ? PolygonVerdict::in_plane : PolygonVerdict::miss;
    return sh;
  }
  sh.p = sgn(den) > 0 ? num : Z(-num);
  sh.q = abs(den);
  if (sgn(sh.p) < 0) return sh;  // behind the origin
  const Z3 pq = {s.o[0] * sh.q + s.u[0] * sh.p, s.o[1] * sh.q + s.u[1] * sh.p, s.o[2] * sh.q + s.u[2] * sh.p};
  const Location w2 = locate(pr.proj, project(pq, pr.axis), sh.q);
  sh.verdict = w2.verdict;
  sh.where = w2.index;
  sh.has_t = w2.verdict != PolygonVerdict::miss;
  return sh;
}

// A mesh triangle in the exact stage, where most candidates miss: what
// shoot() answers for it, from its normal N = (v1 − v0) × (v2 − v0), the
// plane parameter p / q and where the line meets the plane, located by the
// signs of the line's Plücker side products [u, a − o, b − o] with the
// edges a → b (degree 3, against the plane point P q's degree 4 and its
// orientations' degree 8), most of them known from the cull's filter
// (`known`, 2 where not). Their sum is u·N ≠ 0, so not all three vanish;
// one zero side is P on that edge's line, two are P at their common
// vertex; P is in the closed triangle when the nonzero sides share a sign —
// the answers, edge and vertex indices included, that locate() gives (a
// test compares the mesh oracle with its triangles as polygons). Without
// prepare()'s projections and copies, in integers of the thread's kept
// between calls: the temporaries of prepare() and shoot(), one heap
// allocation each, dominate a mesh's cost (docs/performance.md). False where N = 0 (prepare() names
// the degeneracy) or the ray lies in the plane (the in-plane test needs the
// prepared triangle): the caller takes prepare() and shoot() there.
bool quick_triangle(const ScaledGeometry& s, const Z3* v[3], const int known[3], PlaneHit& sh) {
  struct Ints {
    mpz_class a[3], b[3], n[3], r[3][3], num, den, c, side;
  };
  thread_local Ints z;
  for (int k = 0; k < 3; ++k) {
    mpz_sub(z.a[k].get_mpz_t(), (*v[1])[k].get_mpz_t(), (*v[0])[k].get_mpz_t());
    mpz_sub(z.b[k].get_mpz_t(), (*v[2])[k].get_mpz_t(), (*v[0])[k].get_mpz_t());
  }
  for (int k = 0; k < 3; ++k) {  // n_k = a_{k+1} b_{k+2} − a_{k+2} b_{k+1}
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    mpz_mul(z.n[k].get_mpz_t(), z.a[i].get_mpz_t(), z.b[j].get_mpz_t());
    mpz_submul(z.n[k].get_mpz_t(), z.a[j].get_mpz_t(), z.b[i].get_mpz_t());
  }
  if (sgn(z.n[0]) == 0 && sgn(z.n[1]) == 0 && sgn(z.n[2]) == 0) return false;
  for (int e = 0; e < 3; ++e)
    for (int k = 0; k < 3; ++k) mpz_sub(z.r[e][k].get_mpz_t(), (*v[e])[k].get_mpz_t(), s.o[k].get_mpz_t());
  mpz_mul(z.num.get_mpz_t(), z.n[0].get_mpz_t(), z.r[0][0].get_mpz_t());
  mpz_mul(z.den.get_mpz_t(), z.n[0].get_mpz_t(), s.u[0].get_mpz_t());
  for (int k = 1; k < 3; ++k) {
    mpz_addmul(z.num.get_mpz_t(), z.n[k].get_mpz_t(), z.r[0][k].get_mpz_t());
    mpz_addmul(z.den.get_mpz_t(), z.n[k].get_mpz_t(), s.u[k].get_mpz_t());
  }
  const int ds = sgn(z.den), ns = sgn(z.num);
  if (ds == 0) {
    if (ns == 0) return false;  // in the plane
    sh.verdict = PolygonVerdict::miss;
    return true;
  }
  if (ns != 0 && ns != ds) return true;  // behind the origin: a miss
  int sg[3], zeros = 0, pos = 0, neg = 0;
  for (int e = 0; e < 3; ++e) {
    if (known[e] != 2) {
      sg[e] = known[e];
    } else {  // u · ((v_e − o) × (v_{e+1} − o))
      const auto& x = z.r[e];
      const auto& y = z.r[(e + 1) % 3];
      mpz_set_ui(z.side.get_mpz_t(), 0);
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        mpz_mul(z.c.get_mpz_t(), x[i].get_mpz_t(), y[j].get_mpz_t());
        mpz_submul(z.c.get_mpz_t(), x[j].get_mpz_t(), y[i].get_mpz_t());
        mpz_addmul(z.side.get_mpz_t(), s.u[k].get_mpz_t(), z.c.get_mpz_t());
      }
      sg[e] = sgn(z.side);
    }
    zeros += sg[e] == 0, pos += sg[e] > 0, neg += sg[e] < 0;
  }
  if (pos > 0 && neg > 0) return true;  // outside
  if (zeros == 0) {
    sh.verdict = PolygonVerdict::hit;
  } else if (zeros == 1) {
    sh.verdict = PolygonVerdict::edge;
    sh.where = sg[0] == 0 ? 0 : sg[1] == 0 ? 1 : 2;
  } else {  // edges e and e + 1 meet at vertex e + 1
    sh.verdict = PolygonVerdict::vertex;
    sh.where = sg[0] != 0 ? 2 : sg[1] != 0 ? 0 : 1;
  }
  sh.has_t = true;
  sh.p = ds > 0 ? z.num : mpz_class(-z.num);
  sh.q = abs(z.den);
  return true;
}

// The reported figures of a shot (MPFR work: only for the answer given):
// the cancellation of the plane numerator and denominator, the grazing
// parameter of the plane point.
void annotate(const ScaledGeometry& s, const std::vector<Z3>& v, const Prepared& pr, PlaneHit& sh) {
  const Z3 w = sub3(v[0], s.o);
  const Z3& n = pr.normal;
  sh.cancellation = std::max(detail::sum_cancellation({n[0] * w[0], n[1] * w[1], n[2] * w[2]}),
                             detail::sum_cancellation({n[0] * s.u[0], n[1] * s.u[1], n[2] * s.u[2]}));
  if (sgn(sh.q) == 0) return;  // parallel: no plane point
  const Z3 pq = {s.o[0] * sh.q + s.u[0] * sh.p, s.o[1] * sh.q + s.u[1] * sh.p, s.o[2] * sh.q + s.u[2] * sh.p};
  const ZPoint2 p2 = project(pq, pr.axis);
  const bool inside = locate(pr.proj, p2, sh.q).verdict != PolygonVerdict::miss;
  sh.grazing = grazing_of(pr.proj, p2, sh.q, inside);
}

}  // namespace polygon_stage

// Does the ray, lying in the polygon's plane, meet the (closed) polygon?
// Its projected segment [o, o + K u], K beyond every vertex (a bound from
// sizes; the projected u is a nonzero integer vector), against each edge,
// or its origin inside.
bool polygon_stage::in_plane_ray_meets(const ScaledGeometry& s, const Prepared& pr) {
  const ZPoint2 o2 = project(s.o, pr.axis), u2 = project(s.u, pr.axis);
  if (locate(pr.proj, o2, Z(1)).verdict != PolygonVerdict::miss) return true;
  Z K = 1;
  for (const auto& x : pr.proj) K += abs(x.x) + abs(x.y) + abs(o2.x) + abs(o2.y);
  const ZPoint2 far{o2.x + K * u2.x, o2.y + K * u2.y};
  const std::size_t n = pr.proj.size();
  for (std::size_t e = 0; e < n; ++e)
    if (segments_meet(o2, far, pr.proj[e], pr.proj[(e + 1) % n])) return true;
  return false;
}
using namespace polygon_stage;

PolygonResult polygon(const PolygonInput& in, unsigned formats, Method m) {
  pre::ray(in.o, in.d);
  if (in.count < 3) throw BadInput("field \"vertices\": a polygon needs at least 3 vertices");
  for (int i = 0; i < in.count; ++i) pre::finite3(in.vertices[i].data(), "vertices");
  PolygonResult r;
  std::optional<bool> valid_convex;
  // The filtered stage: a triangle by its Plücker sides, a larger polygon
  // by exact predicates on the doubles and its bounded plane point.
  // Inputs beyond the filter's range are scaled into it by a power of two
  // first (filter::RangeShift), where their exponents allow.
  if (m == Method::filtered && !in.transform) {
    filter::RangeShift range;
    for (int k = 0; k < 3; ++k) range.add(in.o[k]), range.add(in.d[k]);
    for (int i = 0; i < in.count; ++i)
      for (double x : in.vertices[i]) range.add(x);
    int shift = 0;
    PolygonInput fin = in;
    std::vector<std::array<double, 3>> scaled;
    if (range.shift(shift) && shift != 0) {
      for (int k = 0; k < 3; ++k) fin.o[k] = std::ldexp(in.o[k], shift), fin.d[k] = std::ldexp(in.d[k], shift);
      scaled.resize(static_cast<std::size_t>(in.count));
      for (int i = 0; i < in.count; ++i)
        for (int k = 0; k < 3; ++k) scaled[i][k] = std::ldexp(in.vertices[i][k], shift);
      fin.vertices = scaled.data();
    }
    if (fin.count == 3 ? filtered_triangle(fin, formats, r) : filtered_polygon(fin, formats, r, valid_convex))
      return r;
  }
  std::optional<detail::ExactAffine> X;
  if (in.transform) X = detail::checked_affine(*in.transform);
  const ScaledGeometry s = X ? scale_transformed(in.o, in.d, in.vertices, in.count, *X, in.space)
                     : scale_all(in.o, in.d, in.vertices, in.count);
  const std::vector<Z3> verts = all_vertices(s);
  const Prepared pr = valid_convex ? prepare_valid(verts, *valid_convex) : prepare(verts);
  if (!pr.error.empty()) {
    r.valid = false;
    r.error = pr.error;
    return r;
  }
  r.convex = pr.convex;
  PlaneHit sh = shoot(s, verts, pr);
  // A ray in the polygon's plane that does not meet it is a miss (as for a
  // mesh's triangle); one that does is the boundary verdict in-plane.
  if (sh.verdict == PolygonVerdict::in_plane && !in_plane_ray_meets(s, pr)) sh.verdict = PolygonVerdict::miss;
  annotate(s, verts, pr, sh);
  r.verdict = sh.verdict;
  r.where = sh.where;
  r.cancellation_bits = sh.cancellation;
  r.grazing = sh.grazing;
  if (sh.has_t) {
    r.has_t = true;
    round_t(s, sh.p, sh.q, formats, r.t, r.t_exact);
    if (formats & kNormal) r.normal = face_normal(pr.normal, X ? &*X : nullptr, in.space, formats);
  }
  return r;
}

bool polygon_valid(const std::array<double, 3>* vertices, int count, std::string* error) {
  if (count < 3) {
    if (error) *error = "a polygon needs at least 3 vertices";
    return false;
  }
  for (int i = 0; i < count; ++i) pre::finite3(vertices[i].data(), "vertices");
  bool decided = false;
  const bool valid = valid_by_doubles(vertices, count, error, decided);
  if (decided) return valid;
  const double o[3] = {0, 0, 0}, d[3] = {0, 0, 1};
  const ScaledGeometry s = scale_all(o, d, vertices, count);
  const Prepared pr = prepare(all_vertices(s));
  if (error) *error = pr.error;
  return pr.error.empty();
}

}  // namespace graze::exact
