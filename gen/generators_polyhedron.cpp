// gen/generators_polyhedron.cpp — convex polyhedra and rays.
//
// Two constructions. Random polyhedra: planes tangent to a sphere around a
// centre at random normals (four near-tetrahedral ones first, so that the
// polyhedron is bounded). Grid polyhedra: integer normals through a vertex p
// on a 2^-4 grid, cut by a box, so that vertices, edges and faces contain
// representable points and rays through them are exact.
#include <cmath>

#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/families/polyhedron.hpp"

namespace graze::gen {

namespace {

using namespace geom;
using H = std::array<double, 4>;

H halfspace(V n, V point_on_plane) { return {n[0], n[1], n[2], -dot(n, point_on_plane)}; }

Case poly_case(V o, V d, std::vector<H> hs) { return Case::of(PolyhedronCase{{o, d}, std::move(hs)}); }

// ---------------------------------------------------------------- random

struct RandomPoly {
  V centre;
  double radius;
  std::vector<H> hs;
  std::vector<V> normals;
  std::vector<double> dist;  // distance of each plane from the centre
};

RandomPoly random_poly(Rng& g) {
  RandomPoly p;
  p.centre = box(g, 5);
  p.radius = g.uniform(0.5, 3);
  const V tetra[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const int m = static_cast<int>(g.range(4, 12));
  for (int i = 0; i < m; ++i) {
    const V n = i < 4 ? normalize(add(normalize(tetra[i]), scale(0.2, g.in_ball3()))) : g.unit3();
    const double r = p.radius * g.uniform(0.7, 1.3);
    p.normals.push_back(n);
    p.dist.push_back(r);
    p.hs.push_back({n[0], n[1], n[2], -(dot(n, p.centre) + r)});
  }
  return p;
}

// A ray from a random origin (outside, sometimes inside) aimed near the centre.
Case aimed_ray(Rng& g, const RandomPoly& p, std::vector<H> hs) {
  const bool inside = g.below(5) == 0;
  const V o = inside ? add(p.centre, scale(0.3 * p.radius, g.in_ball3()))
                     : add(p.centre, scale(p.radius * g.uniform(2, 6), g.unit3()));
  const V target = add(p.centre, scale(2 * p.radius, g.in_ball3()));
  V d = sub(target, o);
  if (inside) d = g.unit3();
  return poly_case(o, d, std::move(hs));
}

Case poly_uniform(Rng& g) {
  RandomPoly p = random_poly(g);
  return aimed_ray(g, p, p.hs);
}

Case poly_far(Rng& g) {
  const long k = g.range(1, 40);
  RandomPoly p = random_poly(g);
  const V shift = scale(std::ldexp(p.radius, static_cast<int>(k)), g.unit3());
  p.centre = add(p.centre, shift);
  for (std::size_t i = 0; i < p.hs.size(); ++i) p.hs[i][3] -= dot(p.normals[i], shift);
  const V o = box(g, 0.25 * p.radius);
  const V target = add(p.centre, scale(1.5 * p.radius, g.in_ball3()));
  Case c = poly_case(o, sub(target, o), p.hs);
  c.sweep_name = "log2_L_over_r";
  c.sweep = static_cast<double>(k);
  return c;
}

Case poly_near_parallel(Rng& g) {
  const long k = g.range(1, 52);
  RandomPoly p = random_poly(g);
  const std::size_t i = g.below(p.hs.size());
  const V n = p.normals[i];
  // u = w + σ 2^-k n with w ⟂ n: H·u ≈ σ 2^-k (|n| = 1).
  const V u = add(perpendicular(g, n), scale(g.sign() * std::ldexp(1.0, static_cast<int>(-k)), n));
  // The origin at relative distance ±2^-m (m = 1..52) from the face plane,
  // inside or outside, so that t* = −N/D has both N and D small.
  const double off = g.sign() * std::ldexp(p.dist[i], -static_cast<int>(g.range(1, 52)));
  const V o = add(add(p.centre, scale(p.dist[i] + off, n)), scale(0.2 * p.radius, perpendicular(g, n)));
  Case c = poly_case(o, u, p.hs);
  c.sweep_name = "log2_Hu";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case poly_thin(Rng& g) {
  const long j = g.range(1, 40);  // thickness 2^-j
  const long k = g.range(10, 52);  // the planes 2^-k from parallel
  const V c = box(g, 4);
  const double R = g.uniform(1, 4);
  const V n = g.unit3();
  const V n2 = normalize(add(n, scale(std::ldexp(1.0, static_cast<int>(-k)), g.unit3())));
  const double w = std::ldexp(R, static_cast<int>(-j));
  const V t1 = perpendicular(g, n), t2 = cross(n, t1);
  std::vector<H> hs = {
      {n[0], n[1], n[2], -(dot(n, c) + w / 2)},
      {-n2[0], -n2[1], -n2[2], dot(n2, c) - w / 2},
  };
  for (V s : {t1, scale(-1, t1), t2, scale(-1, t2)}) hs.push_back({s[0], s[1], s[2], -(dot(s, c) + R)});
  const V o = add(c, scale(R * g.uniform(2, 5), g.unit3()));
  const V target = add(c, add(scale(0.8 * R * g.uniform(-1, 1), t1), scale(0.8 * R * g.uniform(-1, 1), t2)));
  Case cs = poly_case(o, sub(target, o), hs);
  cs.sweep_name = "log2_thickness";
  cs.sweep = static_cast<double>(-j);
  return cs;
}

Case poly_unbounded(Rng& g) {
  const V apex = box(g, 4), a = g.unit3();
  const int m = static_cast<int>(g.range(1, 5));  // 1: a halfspace, 2: a wedge, 3-5: a cone
  std::vector<H> hs;
  const V w0 = perpendicular(g, a), w1 = cross(a, w0);
  for (int i = 0; i < m; ++i) {
    // Normals spread around the axis, tilted back along −a so that the
    // cone opens along +a (pointed for m ≥ 3).
    const double ang = (i + g.uniform(-0.2, 0.2)) / m;  // fraction of a turn
    const double cs = 1 - 2 * ang * ang * 9.8696044010893586, sn = 2 * ang * 3.1415926535897931;
    // A rough cos/sin from + − × only (not accurate, need not be).
    const V wi = normalize(add(scale(cs, w0), scale(sn, w1)));
    const V n = normalize(sub(wi, scale(g.uniform(0.2, 1.5), a)));
    hs.push_back(halfspace(n, apex));
  }
  const bool from_inside = g.coin();
  const V o = from_inside ? add(apex, add(scale(g.uniform(0.5, 5), a), scale(0.1, g.in_ball3())))
                          : add(apex, scale(g.uniform(2, 8), g.unit3()));
  const V d = from_inside ? g.unit3() : sub(add(apex, scale(g.uniform(1, 6), a)), o);
  return poly_case(o, d, hs);
}

// ---------------------------------------------------------------- grid

// An integer vector with components in [−m, m], not zero.
V int_vector(Rng& g, long m) {
  for (;;) {
    V v{static_cast<double>(g.range(-m, m)), static_cast<double>(g.range(-m, m)),
        static_cast<double>(g.range(-m, m))};
    if (v[0] != 0 || v[1] != 0 || v[2] != 0) return v;
  }
}
double det3(V a, V b, V c) { return dot(a, cross(b, c)); }

// A grid point: multiples of 2^-4 in [−4, 4].
V grid_point(Rng& g) {
  return {g.range(-64, 64) / 16.0, g.range(-64, 64) / 16.0, g.range(-64, 64) / 16.0};
}

struct GridPoly {
  V p;                  // the vertex
  V n[3];               // integer normals of the planes through p
  std::vector<H> hs;    // planes through p (2 or 3), then the box
};

GridPoly grid_poly(Rng& g, int through) {
  GridPoly q;
  q.p = grid_point(g);
  do {
    for (auto& n : q.n) n = int_vector(g, 3);
  } while (det3(q.n[0], q.n[1], q.n[2]) == 0);
  for (int i = 0; i < through; ++i) q.hs.push_back(halfspace(q.n[i], q.p));
  const double B = 8;
  for (int k = 0; k < 3; ++k) {
    V e{0, 0, 0};
    e[k] = 1;
    q.hs.push_back({e[0], e[1], e[2], -(q.p[k] + B)});
    q.hs.push_back({-e[0], -e[1], -e[2], q.p[k] - B});
  }
  return q;
}

// A ray through `target` exactly: o = target − 2^j d with integer d.
Case exact_ray_through(Rng& g, V target, std::vector<H> hs) {
  const V d = int_vector(g, 4);
  const V o = sub(target, scale(std::ldexp(1.0, static_cast<int>(g.range(0, 3))), d));
  return poly_case(o, d, std::move(hs));
}

Case poly_edges(Rng& g) {
  const bool vertex = g.coin();
  GridPoly q = grid_poly(g, vertex ? 3 : 2);
  V target = q.p;
  if (!vertex) {
    // A grid point on the edge line through p, direction n0 × n1.
    const V e = cross(q.n[0], q.n[1]);
    target = add(q.p, scale(g.range(-4, 4) / 16.0, e));
  }
  static const long offsets[] = {0, 0, 1, 2, 16};
  const long n = offsets[g.below(5)];
  if (n) {
    const int k = static_cast<int>(g.below(3));
    target[k] = ulp_step(target[k], g.coin() ? n : -n);
  }
  Case c = exact_ray_through(g, target, q.hs);
  c.sweep_name = "ulps_off";
  c.sweep = static_cast<double>(n);
  return c;
}

// Orient v so that it points into the cone of plane `i` (n_i · v ≤ 0).
V into(const V& v, const V& n) { return dot(v, n) <= 0 ? v : scale(-1, v); }

Case poly_origin_on(Rng& g) {
  GridPoly q = grid_poly(g, 3);
  V o = q.p;
  const int where = static_cast<int>(g.below(3));  // 0 vertex, 1 edge, 2 face
  const double s = std::ldexp(1.0, -static_cast<int>(g.range(2, 6)));
  if (where >= 1) {
    // Along the edge of planes 0 and 1, into the cone of plane 2.
    const V e = into(cross(q.n[0], q.n[1]), q.n[2]);
    o = add(o, scale(s, e));
  }
  if (where == 2) {
    // And along the face of plane 0, into the cone of plane 1.
    const V f = into(cross(q.n[0], q.n[2]), q.n[1]);
    o = add(o, scale(s, f));
  }
  V d = g.unit3();
  if (g.coin()) d = into(d, q.n[0]);  // half of them going in through plane 0
  Case c = poly_case(o, d, q.hs);
  c.sweep_name = "origin_on";  // 0 vertex, 1 edge, 2 face
  c.sweep = where;
  return c;
}

Case poly_boxes(Rng& g) {
  V lo = {g.range(-2048, 2048) / 256.0, g.range(-2048, 2048) / 256.0, g.range(-2048, 2048) / 256.0};
  V hi = lo;
  for (double& x : hi) x += g.range(1, 1024) / 256.0;
  std::vector<H> hs = {{1, 0, 0, -hi[0]}, {-1, 0, 0, lo[0]}, {0, 1, 0, -hi[1]},
                       {0, -1, 0, lo[1]}, {0, 0, 1, -hi[2]}, {0, 0, -1, lo[2]}};
  const V mid = scale(0.5, add(lo, hi));
  const int kind = static_cast<int>(g.below(4));
  Case c;
  switch (kind) {
    case 0: {  // aimed at random
      const V o = add(mid, scale(20, g.unit3()));
      const V t = add(mid, {g.uniform(-1, 1) * (hi[0] - lo[0]), g.uniform(-1, 1) * (hi[1] - lo[1]),
                            g.uniform(-1, 1) * (hi[2] - lo[2])});
      c = poly_case(o, sub(t, o), hs);
      break;
    }
    case 1: {  // in a face plane: u_k = 0, o_k on the face (0·inf in slabs)
      const int k = static_cast<int>(g.below(3));
      V o = add(mid, scale(20, g.unit3()));
      o[k] = g.coin() ? lo[k] : hi[k];
      V t = mid;
      t[k] = o[k];
      V d = sub(t, o);
      d[k] = 0;
      c = poly_case(o, d, hs);
      break;
    }
    case 2: {  // exactly through a corner or an edge point
      V t = {g.coin() ? lo[0] : hi[0], g.coin() ? lo[1] : hi[1], g.coin() ? lo[2] : hi[2]};
      if (g.coin()) {
        const int k = static_cast<int>(g.below(3));
        t[k] = lo[k] + (hi[k] - lo[k]) * (g.range(1, 7) / 8.0);
      }
      c = exact_ray_through(g, t, hs);
      break;
    }
    default: {  // axis-parallel, beside or through
      const int k = static_cast<int>(g.below(3));
      V o = {g.uniform(lo[0] - 1, hi[0] + 1), g.uniform(lo[1] - 1, hi[1] + 1), g.uniform(lo[2] - 1, hi[2] + 1)};
      o[k] = lo[k] - 5;
      V d = {0, 0, 0};
      d[k] = 1;
      c = poly_case(o, d, hs);
    }
  }
  c.sweep_name = "ray_kind";  // 0 aimed, 1 in a face plane, 2 through a corner or edge, 3 axis-parallel
  c.sweep = kind;
  return c;
}

}  // namespace

std::vector<Generator> polyhedron_generators() {
  const Family* f = &PolyhedronCase::family();
  return {
      {"polyhedron/uniform", f, "random bounded convex polyhedra (4-12 planes), aimed rays",
       poly_uniform},
      {"polyhedron/edges", f,
       "rays exactly through grid edges and vertices of integer-normal polyhedra, and 1-16 ulps off",
       poly_edges},
      {"polyhedron/near-parallel", f, "rays at H·u ≈ ±2^-k (k = 1..52) to a face", poly_near_parallel},
      {"polyhedron/origin-on", f, "origins exactly on a vertex, an edge or a face", poly_origin_on},
      {"polyhedron/thin", f, "slabs of thickness 2^-j between planes 2^-k from parallel", poly_thin},
      {"polyhedron/unbounded", f, "halfspaces, wedges and cones; rays from inside and outside",
       poly_unbounded},
      {"polyhedron/far", f, "random polyhedra at L/r = 2^k (k = 1..40) from the origin", poly_far},
      {"polyhedron/boxes", f,
       "axis-aligned boxes; rays aimed, in face planes, through corners and edges, axis-parallel", poly_boxes},
  };
}

}  // namespace graze::gen
