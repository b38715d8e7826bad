// gen/generators_polygon.cpp — planar polygons, triangles and triangle
// meshes, with rays through their interiors, edges, vertices and seams.
//
// Polygons are exactly planar in the given doubles: their 2D vertices lie
// on a 2^-6 grid, and the third coordinate is a x + b y + c with a, b on a
// 2^-3 grid (all exact in double and, for the ordinary cases, in float).
// Points on edges are affine combinations with dyadic weights, and rays
// through them start at o = P − 2^j d with a small integer d, so that they
// pass through P exactly.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/families/mesh.hpp"
#include "src/families/polygon.hpp"

namespace graze::gen {

namespace {

using namespace geom;

// A plane "height = a x + b y + c" with the axes permuted so that any axis
// can be the height: the map from 2D to 3D, and its exact normal.
struct GridPlane {
  double a, b, c;
  int h;  // which 3D axis is the height
  V embed(P2 p) const {
    const double z = a * p[0] + b * p[1] + c;
    V v{};
    v[h] = z;
    v[(h + 1) % 3] = p[0];
    v[(h + 2) % 3] = p[1];
    return v;
  }
  V normal() const {
    V n{};
    n[h] = 1;
    n[(h + 1) % 3] = -a;
    n[(h + 2) % 3] = -b;
    return n;
  }
  V along_x() const { return sub(embed({1, 0}), embed({0, 0})); }
  V along_y() const { return sub(embed({0, 1}), embed({0, 0})); }
};

GridPlane grid_plane(Rng& g) {
  return {g.range(-8, 8) / 8.0, g.range(-8, 8) / 8.0, g.range(-64, 64) / 16.0, static_cast<int>(g.below(3))};
}

P2 grid2(Rng& g, long half = 256) { return {g.range(-half, half) / 64.0, g.range(-half, half) / 64.0}; }

bool valid_polygon(const std::vector<V>& vs) {
  return exact::polygon_valid(vs.data(), static_cast<int>(vs.size()));
}

// A grid polygon of 3-8 vertices, convex or star-shaped, in a grid plane.
struct GridPolygon {
  GridPlane plane;
  std::vector<P2> p2;
  std::vector<V> v;
};
GridPolygon grid_polygon(Rng& g, bool convex) {
  for (;;) {
    GridPolygon q;
    q.plane = grid_plane(g);
    const int n = static_cast<int>(g.range(3, 8));
    std::vector<P2> pts;
    for (int i = 0; i < (convex ? 2 * n : n); ++i) {
      P2 p = grid2(g);
      if (std::fabs(p[0]) + std::fabs(p[1]) < 0.25) continue;
      pts.push_back(p);
    }
    q.p2 = convex ? hull(pts) : star(pts);
    if (q.p2.size() < 3) continue;
    for (auto p : q.p2) q.v.push_back(q.plane.embed(p));
    if (valid_polygon(q.v)) return q;
  }
}

Case polygon_case(V o, V d, std::vector<V> vs) { return Case::of(PolygonCase{{o, d}, std::move(vs)}); }

// A ray at a plane point from a random origin 1 to 10 away.
Case aimed_at(Rng& g, V target, std::vector<V> vs) {
  const V o = add(target, scale(g.uniform(1, 10), g.unit3()));
  return polygon_case(o, sub(target, o), std::move(vs));
}

// A ray through the plane point P (exact), from a random side; o = P − 2^j d
// with j ≤ max_shift (0 keeps o within the bits of P).
Ray ray_through(Rng& g, V P, int max_shift) {
  V d = {static_cast<double>(g.range(-4, 4)), static_cast<double>(g.range(-4, 4)), static_cast<double>(g.range(1, 4))};
  if (g.coin()) d[2] = -d[2];
  std::swap(d[2], d[g.below(3)]);
  const V o = sub(P, scale(std::ldexp(1.0, static_cast<int>(g.range(0, max_shift))), d));
  return {o, d};
}
Case through(Rng& g, V P, std::vector<V> vs) { return Case::of(PolygonCase{ray_through(g, P, 3), std::move(vs)}); }

Case polygon_uniform(Rng& g) {
  if (g.below(10) < 3) {  // an arbitrary triangle of doubles
    const V c = box(g, 5);
    std::vector<V> v = {add(c, box(g, 2)), add(c, box(g, 2)), add(c, box(g, 2))};
    const V o = add(c, scale(g.uniform(3, 10), g.unit3()));
    const V target = add(c, box(g, 1.5));
    return polygon_case(o, sub(target, o), v);
  }
  GridPolygon q = grid_polygon(g, g.coin());
  const V target = q.plane.embed({g.uniform(-5, 5), g.uniform(-5, 5)});
  return aimed_at(g, target, q.v);
}

Case polygon_edges(Rng& g) {
  GridPolygon q = grid_polygon(g, g.coin());
  const std::size_t n = q.v.size(), i = g.below(n);
  const bool vertex = g.below(3) == 0;
  V P = q.v[i];
  if (!vertex) P = add(q.v[i], scale(g.range(1, 15) / 16.0, sub(q.v[(i + 1) % n], q.v[i])));
  static const long offsets[] = {0, 0, 1, 2, 16};
  const long off = offsets[g.below(5)];
  if (off) {
    const int k = static_cast<int>(g.below(3));
    P[k] = ulp_step(P[k], g.coin() ? off : -off);
  }
  Case c = through(g, P, q.v);
  c.sweep_name = "ulps_off";
  c.sweep = static_cast<double>(off);
  return c;
}

// A target in the plane: inside-ish, near an edge, or beyond.
V plane_target(Rng& g, const GridPolygon& q) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (auto p : q.p2)
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  return q.plane.embed({g.uniform(lo[0], hi[0]), g.uniform(lo[1], hi[1])});
}

// A random dyadic affine map of the plane (entries multiples of 2^-10, a
// translation on a 2^-20 grid): it keeps the shape's near-degeneracy within
// a constant factor and gives the coordinates enough bits that the routines'
// products round, while the embedding stays exact.
struct Affine {
  double m[2][2], t[2];
  P2 operator()(P2 p) const { return {m[0][0] * p[0] + m[0][1] * p[1] + t[0], m[1][0] * p[0] + m[1][1] * p[1] + t[1]}; }
};
Affine random_affine(Rng& g) {
  for (;;) {
    Affine a;
    for (auto& row : a.m)
      for (double& x : row) x = g.range(-1024, 1024) / 1024.0;
    const double det = a.m[0][0] * a.m[1][1] - a.m[0][1] * a.m[1][0];
    if (std::fabs(det) < 0.25) continue;
    a.t[0] = g.range(-1 << 21, 1 << 21) / 1048576.0;
    a.t[1] = g.range(-1 << 21, 1 << 21) / 1048576.0;
    return a;
  }
}
// A plane with coefficients on a 2^-10 grid (more bits than grid_plane).
GridPlane fine_plane(Rng& g) {
  return {g.range(-1024, 1024) / 1024.0, g.range(-1024, 1024) / 1024.0, g.range(-1 << 20, 1 << 20) / 262144.0,
          static_cast<int>(g.below(3))};
}

Case polygon_near_degenerate(Rng& g) {
  const long k = g.range(1, 30);
  GridPolygon q;
  for (;;) {
    q.plane = fine_plane(g);
    const Affine A = random_affine(g);
    const double s = 2.0, h = std::ldexp(s, static_cast<int>(-k));
    // v0, v1, v2 at an angle ~2^-k from collinear (v1 bulges outward), then
    // a convex tail: the lecture's plane from the first three is
    // ill-conditioned.
    std::vector<P2> shape = {{-s, 0}, {0, h}, {s, 0}, {0.75 * s, -s}, {-0.75 * s, -s}};
    if (g.coin()) shape = {{-s, 0}, {0, h}, {s, 0}, {0, -s}};
    q.p2.clear();
    q.v.clear();
    for (auto p : shape) q.p2.push_back(A(p));
    for (auto p : q.p2) q.v.push_back(q.plane.embed(p));
    if (valid_polygon(q.v)) break;  // exactly planar and simple (almost always at once)
  }
  // Half the rays at a point just off an edge (in the plane, at relative
  // distance ±2^-m from it), where a tilted plane shows as a wrong answer.
  V target = plane_target(g, q);
  if (g.coin()) {
    const std::size_t n = q.p2.size(), i = g.below(n);
    const P2 a = q.p2[i], b = q.p2[(i + 1) % n];
    const double s = g.uniform(0.1, 0.9), off = g.sign() * std::ldexp(1.0, -static_cast<int>(g.range(8, 40)));
    const P2 e = {b[0] - a[0], b[1] - a[1]};
    target = q.plane.embed({a[0] + s * e[0] - off * e[1], a[1] + s * e[1] + off * e[0]});
  }
  Case c = aimed_at(g, target, q.v);
  c.sweep_name = "log2_angle";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case polygon_skinny(Rng& g) {
  const long k = g.range(1, 40);
  GridPolygon q;
  q.plane = grid_plane(g);
  const double L = 4, w = std::ldexp(L, static_cast<int>(-k));
  q.p2 = {{-L / 2, 0}, {L / 2, 0}, {g.range(-16, 16) / 16.0, w}};
  for (auto p : q.p2) q.v.push_back(q.plane.embed(p));
  // Aim across the sliver: a target within a few widths of it.
  const V target = q.plane.embed({g.uniform(-L / 2, L / 2), w * g.uniform(-1, 2)});
  Case c = aimed_at(g, target, q.v);
  c.sweep_name = "log2_aspect";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case polygon_near_parallel(Rng& g) {
  const long k = g.range(1, 52);
  GridPolygon q = grid_polygon(g, g.coin());
  const V n = q.plane.normal();
  const V w = add(scale(g.uniform(-1, 1), q.plane.along_x()), scale(g.uniform(-1, 1), q.plane.along_y()));
  const V u = add(w, scale(g.sign() * std::ldexp(1.0, static_cast<int>(-k)), n));
  const V target = plane_target(g, q);
  const V o = sub(target, scale(std::ldexp(1.0, static_cast<int>(g.range(0, 6))), u));
  Case c = polygon_case(o, u, q.v);
  c.sweep_name = "log2_angle";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case polygon_far(Rng& g) {
  const long k = g.range(1, 40);
  GridPolygon q = grid_polygon(g, g.coin());
  const V T = {g.sign() * std::ldexp(1.0, static_cast<int>(k)), g.sign() * std::ldexp(1.0, static_cast<int>(k)),
               g.sign() * std::ldexp(1.0, static_cast<int>(k))};
  for (auto& v : q.v) v = add(v, T);
  const V target = add(plane_target(g, q), T);
  const V o = box(g, 1);
  Case c = polygon_case(o, sub(target, o), q.v);
  c.sweep_name = "log2_distance";
  c.sweep = static_cast<double>(k);
  return c;
}

Case polygon_scale(Rng& g) {
  const long s = g.range(-300, 300);
  Case c = polygon_uniform(g);
  auto sc = [&](V& v) {
    for (double& x : v) x = std::ldexp(x, static_cast<int>(s));
  };
  auto& p = c.as<PolygonCase>();
  sc(p.ray.o);
  sc(p.ray.d);
  for (auto& v : p.vertices) sc(v);
  c.sweep_name = "log2_scale";
  c.sweep = static_cast<double>(s);
  return c;
}

// ---------------------------------------------------------------- meshes

Case mesh_case(Ray r, std::vector<V> vs, std::vector<std::array<long long, 3>> tris) {
  return Case::of(MeshCase{r, std::move(vs), std::move(tris), {}});
}


V fine3(Rng& g) { return {fine(g), fine(g), fine(g)}; }

Case mesh_seams(Rng& g) {
  const int kind = static_cast<int>(g.below(5));
  static const long offsets[] = {0, 0, 0, 1, 4};
  const long off = offsets[g.below(5)];
  auto nudge = [&](V P) {
    if (off) {
      const int k = static_cast<int>(g.below(3));
      P[k] = ulp_step(P[k], g.coin() ? off : -off);
    }
    return P;
  };
  Case c;
  switch (kind) {
    case 0: {  // a quad split along its diagonal 0-2 (not necessarily planar)
      // Corners jittered around a square so that the quad stays simple.
      std::vector<V> v = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
      for (auto& x : v) x = add(x, scale(0.25, fine3(g)));
      const V P = add(v[0], scale(g.range(1, 15) / 16.0, sub(v[2], v[0])));
      c = mesh_case(ray_through(g, nudge(P), 0), v, {{0, 1, 2}, {0, 2, 3}});
      break;
    }
    case 1:
    case 2: {  // a closed fan around a centre vertex: spokes and the centre are seams
      const V centre = {0, 0, 0.25 * fine(g)};
      std::vector<P2> rim;
      const int m = static_cast<int>(g.range(3, 8));
      while (static_cast<int>(rim.size()) < m) {
        P2 p = {fine(g), fine(g)};
        if (std::fabs(p[0]) + std::fabs(p[1]) >= 0.5) rim.push_back(p);
      }
      rim = star(rim);
      std::vector<V> v = {centre};
      for (auto p : rim) v.push_back({p[0], p[1], 0.25 * fine(g)});
      std::vector<std::array<long long, 3>> t;
      for (int i = 0; i < m; ++i) t.push_back({0, 1 + i, 1 + (i + 1) % m});
      V P = centre;
      if (kind == 1) P = add(centre, scale(g.range(1, 15) / 16.0, sub(v[1 + g.below(m)], centre)));
      c = mesh_case(ray_through(g, nudge(P), 0), v, t);
      break;
    }
    default: {  // a tessellated sphere: through a vertex from outside, or near an edge from the centre
      std::vector<V> v;
      std::vector<std::array<long long, 3>> t;
      const V centre = {g.range(-16, 16) / 4.0, g.range(-16, 16) / 4.0, g.range(-16, 16) / 4.0};
      sphere_mesh(static_cast<int>(g.range(1, 2)), std::ldexp(1.0, static_cast<int>(g.range(-2, 2))), centre, v, t);
      const std::size_t i = g.below(v.size());
      if (kind == 3) {  // o = centre + 2 (v − centre), d = −(v − centre): exactly through v
        const V w = sub(v[i], centre);
        const V o = add(centre, scale(2, w));
        c = mesh_case({o, scale(-1, nudge(w))}, v, t);
      } else {  // from the centre towards an edge midpoint (rounded: near the seam)
        const auto& tr = t[g.below(t.size())];
        const V dir = add(sub(v[tr[0]], centre), sub(v[tr[1]], centre));
        c = mesh_case({centre, nudge(dir)}, v, t);
      }
    }
  }
  c.sweep_name = "seam_kind";  // 0 quad diagonal, 1 fan spoke, 2 fan centre, 3 sphere vertex, 4 sphere near an edge
  c.sweep = kind;
  return c;
}

// ---------------------------------------------------------------- mesh/node-faces

// Axis-aligned quads (each split into two triangles along a diagonal): a
// flat grid, or a floor and a wall meeting along an edge. Every triangle's
// bounds are flat on the grid's normal axis and touch their neighbours'
// along the grid lines, so a BVH's nodes have faces exactly there — the
// worst case of a slab test that is not widened (Ize 2013): a ray that
// meets the mesh on or beside a grid line has its entry and exit on two
// axes equal, or a hair apart, and the rounded slab distances decide which
// node keeps the hit.
struct QuadMesh {
  std::vector<V> v;
  std::vector<std::array<long long, 3>> t;
  std::map<std::array<double, 3>, long long> index;
  long long at(V p) {
    auto [it, fresh] = index.emplace(p, static_cast<long long>(v.size()));
    if (fresh) v.push_back(p);
    return it->second;
  }
  // The quad a, a + u, a + u + w, a + w, split along its diagonal 0–2 or 1–3.
  void quad(V a, V u, V w, bool other_diagonal) {
    const long long p0 = at(a), p1 = at(add(a, u)), p2 = at(add(add(a, u), w)), p3 = at(add(a, w));
    if (other_diagonal) {
      t.push_back({p0, p1, p3});
      t.push_back({p1, p2, p3});
    } else {
      t.push_back({p0, p1, p2});
      t.push_back({p0, p2, p3});
    }
  }
};

// A coordinate cycle: (x, y, z) → (y, z, x) r times, so each axis is the
// flat one in turn.
V cycle(V p, int r) {
  for (int i = 0; i < r; ++i) p = {p[2], p[0], p[1]};
  return p;
}

Case mesh_node_faces(Rng& g) {
  const bool fold = g.below(3) == 0;  // a floor and a wall; else a flat grid
  const int r = static_cast<int>(g.below(3));
  const int n = static_cast<int>(g.range(2, 8)), m = static_cast<int>(g.range(2, 8));
  const double s = std::ldexp(1.0, -static_cast<int>(g.range(0, 3)));  // the spacing: 1 .. 1/8
  const double x0 = g.range(-8, 8) * 0.125, y0 = g.range(-8, 8) * 0.125, c = fine(g);
  QuadMesh q;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      q.quad({x0 + i * s, y0 + j * s, c}, {s, 0, 0}, {0, s, 0}, g.coin());
  const double xe = x0 + n * s;  // the fold's edge: x = xe, z = c
  if (fold)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < 2; ++k) q.quad({xe, y0 + j * s, c + k * s}, {0, s, 0}, {0, 0, s}, g.coin());
  // The target: on a grid line (or the fold's edge), 2^-k of the spacing
  // beside it (k = 1..52) or exactly on it (k = 0), a sixteenth-step along it.
  const long k = g.below(4) == 0 ? 0 : g.range(1, 52);
  const double along = y0 + (static_cast<double>(g.below(static_cast<std::uint64_t>(m))) + g.range(1, 15) / 16.0) * s;
  V P;
  if (fold && g.coin()) {
    P = {xe, along, c};
    if (k) {  // onto the floor or up the wall
      const double off = std::ldexp(s, -static_cast<int>(k));
      if (g.coin()) P[0] = xe - off; else P[2] = c + off;
    }
  } else {
    const int line = static_cast<int>(g.range(1, n - 1));  // an interior line x = x0 + line·s
    P = {x0 + line * s, along, c};
    if (k) P[0] += g.sign() * std::ldexp(s, -static_cast<int>(k));
  }
  if (g.coin()) {  // or the same along the other axis: the line y = y0 + j·s
    const double across = x0 + (static_cast<double>(g.below(static_cast<std::uint64_t>(n))) + g.range(1, 15) / 16.0) * s;
    if (!fold || P[2] == c) {
      const int line = static_cast<int>(g.range(1, m - 1));
      P = {across, y0 + line * s, c};
      if (k) P[1] += g.sign() * std::ldexp(s, -static_cast<int>(k));
    }
  }
  // The eye: on the grid side of the plane (for the fold, in front of both
  // faces), 2^j away (j = 0..12), on a 2^-15 grid so that d = P − o is exact
  // when P is on a grid line.
  const double dist = std::ldexp(1.0, static_cast<int>(g.range(0, 12)));
  auto coord = [&](double lo, double hi) { return on_grid(g, lo, hi); };
  V o = {coord(x0 - dist, xe + dist), coord(y0 - dist, y0 + m * s + dist), c + coord(dist / 8, dist)};
  if (fold) o[0] = std::min(o[0], xe - coord(dist / 8, dist));
  else if (g.coin()) o[2] = c - (o[2] - c);  // from below
  for (auto& vtx : q.v) vtx = cycle(vtx, r);
  P = cycle(P, r);
  o = cycle(o, r);
  Case cs = mesh_case({o, sub(P, o)}, std::move(q.v), std::move(q.t));
  cs.sweep_name = "offset_k";  // 0: exactly on a grid line; k: 2^-k of the spacing beside it
  cs.sweep = static_cast<double>(k);
  return cs;
}

// ---------------------------------------------------------------- mesh/rim

// The same flat grid of split quads, the ray's target 2^-k of the spacing
// (k = 1..52) beside the grid's outer edge — outside it (an exact miss) or
// inside it (a hit) — or exactly on it (k = 0), a sixteenth-step along it:
// where a tolerant test trades cracks for false hits (a locator's tolerance
// t hits every ray that passes within t of the rim).
Case mesh_rim(Rng& g) {
  const int r = static_cast<int>(g.below(3));
  const int n = static_cast<int>(g.range(2, 8)), m = static_cast<int>(g.range(2, 8));
  const double s = std::ldexp(1.0, -static_cast<int>(g.range(0, 3)));
  const double x0 = g.range(-8, 8) * 0.125, y0 = g.range(-8, 8) * 0.125, c = fine(g);
  QuadMesh q;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      q.quad({x0 + i * s, y0 + j * s, c}, {s, 0, 0}, {0, s, 0}, g.coin());
  const double xe = x0 + n * s, ye = y0 + m * s;
  const long k = g.below(8) == 0 ? 0 : g.range(1, 52);
  const bool outside = g.coin();
  const double off = k ? std::ldexp(s, -static_cast<int>(k)) : 0.0;
  V P;
  switch (g.below(4)) {  // which side of the rim: x = x0, x = xe, y = y0, y = ye
    case 0: P = {x0 + (outside ? -off : off), y0 + (g.below(static_cast<std::uint64_t>(m)) + g.range(1, 15) / 16.0) * s, c}; break;
    case 1: P = {xe + (outside ? off : -off), y0 + (g.below(static_cast<std::uint64_t>(m)) + g.range(1, 15) / 16.0) * s, c}; break;
    case 2: P = {x0 + (g.below(static_cast<std::uint64_t>(n)) + g.range(1, 15) / 16.0) * s, y0 + (outside ? -off : off), c}; break;
    default: P = {x0 + (g.below(static_cast<std::uint64_t>(n)) + g.range(1, 15) / 16.0) * s, ye + (outside ? off : -off), c}; break;
  }
  // The eye above or below the grid, 2^j away (j = 0..12), on a 2^-15 grid.
  const double dist = std::ldexp(1.0, static_cast<int>(g.range(0, 12)));
  V o = {on_grid(g, x0 - dist, xe + dist), on_grid(g, y0 - dist, ye + dist), c + on_grid(g, dist / 8, dist)};
  if (g.coin()) o[2] = c - (o[2] - c);
  for (auto& vtx : q.v) vtx = cycle(vtx, r);
  P = cycle(P, r);
  o = cycle(o, r);
  Case cs = mesh_case({o, sub(P, o)}, std::move(q.v), std::move(q.t));
  cs.sweep_name = "offset_k";  // 0: exactly on the rim; k: 2^-k of the spacing outside or inside it
  cs.sweep = static_cast<double>(k);
  return cs;
}

// ---------------------------------------------------------------- mesh/file

// A ray exactly through P: d0 = −u ⊙ P with u in [1/8, 1] (or, one time in
// four, in [−1, −1/8]: from inside towards P), o = fl(P − d0), d = P − o.
// |d0_k| <= |P_k| makes P_k − o_k exact (Dekker's Fast2Sum: the error of
// fl(P_k − d0_k) is representable), so o + 1·d = P exactly. The ray comes
// to P from the side away from the coordinate origin (the outside of a
// mesh modelled around it).
Ray ray_exactly_through(Rng& g, const V& P) {
  const bool inward = g.below(4) == 0;
  V o{}, d{};
  for (int k = 0; k < 3; ++k) {
    const double u = g.uniform(0.125, 1.0);
    const double d0 = (inward ? -u : u) * P[k];
    o[k] = P[k] + d0;  // beyond P (inward: short of it)
    d[k] = P[k] - o[k];
  }
  if (d[0] == 0 && d[1] == 0 && d[2] == 0) {  // P = 0
    o = {P[0] + 1, P[1], P[2]};
    d = {P[0] - o[0], 0, 0};
  }
  return {o, d};
}

Case mesh_file_case(Rng& g, const std::shared_ptr<const FileMesh>& file) {
  const FileMesh& m = *file;
  int kind = static_cast<int>(g.below(3));
  if (kind == 1 && m.seams.empty()) kind = 0;
  static const long offsets[] = {0, 0, 0, 1, 4};
  const long off = offsets[g.below(5)];
  const auto& vs = m.vertices.get();
  V P{};
  switch (kind) {
    case 0:  // a vertex, exactly
      P = vs[m.used[g.below(m.used.size())]];
      break;
    case 1: {  // a shared edge: the double nearest a + (b − a) j/16
      const auto& e = m.seams[g.below(m.seams.size())];
      P = add(vs[e[0]], scale(g.range(1, 15) / 16.0, sub(vs[e[1]], vs[e[0]])));
      break;
    }
    default: {  // inside a triangle (the control: most routines hit it)
      const auto& t = m.triangles[g.below(m.triangles.size())];
      const double a = g.uniform(0.1, 0.8), b = g.uniform(0.1, 0.9 - a);
      P = add(vs[t[0]], add(scale(a, sub(vs[t[1]], vs[t[0]])), scale(b, sub(vs[t[2]], vs[t[0]]))));
    }
  }
  if (off) {
    const int k = static_cast<int>(g.below(3));
    P[k] = ulp_step(P[k], g.coin() ? off : -off);
  }
  Case c = Case::of(MeshCase{ray_exactly_through(g, P), m.vertices, m.triangles, file});
  c.sweep_name = "seam_kind";  // 0 a vertex, 1 a shared edge, 2 a triangle's interior
  c.sweep = kind;
  return c;
}

}  // namespace

// An octahedron subdivided `levels` times, vertices pushed to the unit
// sphere (rounded), scaled by r about centre. Closed: no border.
void geom::sphere_mesh(int levels, double r, V centre, std::vector<V>& vs, std::vector<std::array<long long, 3>>& ts) {
  vs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  ts = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::vector<std::array<long long, 3>> next;
    std::vector<std::pair<std::pair<long long, long long>, long long>> mids;
    auto mid = [&](long long a, long long b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      for (auto& m : mids)
        if (m.first == key) return m.second;
      vs.push_back(geom::normalize(geom::add(vs[a], vs[b])));
      mids.push_back({key, static_cast<long long>(vs.size() - 1)});
      return mids.back().second;
    };
    for (auto t : ts) {
      const long long a = mid(t[0], t[1]), b = mid(t[1], t[2]), c = mid(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    ts = next;
  }
  for (auto& v : vs) v = geom::add(centre, geom::scale(r, v));
}

std::optional<Generator> mesh_file_generator(const std::string& path, std::string& error) {
  const auto m = load_mesh_file(path, error);
  if (!m) {
    error = "generator mesh/file:" + path + ": " + error;
    return std::nullopt;
  }
  std::string summary = path + ": " + std::to_string(m->triangles.size()) + " triangles";
  if (m->fanned) summary += " (" + std::to_string(m->fanned) + " faces fanned)";
  if (m->degenerate) summary += " (" + std::to_string(m->degenerate) + " zero-area triangles left out)";
  summary += ", " + std::to_string(m->seams.size()) +
             " shared edges; rays exactly through vertices, near shared edges and into triangles, and 1-4 ulps off";
  return Generator{"mesh/file:" + path, &MeshCase::family(), summary, [m](Rng& g) { return mesh_file_case(g, m); }};
}

std::vector<Generator> polygon_generators() {
  const Family* f = &PolygonCase::family();
  return {
      {"polygon/uniform", f, "arbitrary triangles; convex and star-shaped grid polygons in tilted planes",
       polygon_uniform},
      {"polygon/edges", f, "rays exactly through edge points and vertices, and 1-16 ulps off", polygon_edges},
      {"polygon/near-degenerate", f,
       "v0, v1, v2 at an angle ~2^-k (k = 1..30) from collinear, full-bit coordinates in an exact plane",
       polygon_near_degenerate},
      {"polygon/skinny", f, "triangles of aspect ratio 2^k (k = 1..40), rays across them", polygon_skinny},
      {"polygon/near-parallel", f, "rays at an angle ~2^-k (k = 1..52) to the plane", polygon_near_parallel},
      {"polygon/far", f, "polygons translated 2^k (k = 1..40) from the origin", polygon_far},
      {"polygon/scale", f, "polygon/uniform scaled by 2^s, s = -300..300", polygon_scale},
  };
}

std::vector<Generator> mesh_generators() {
  return {
      {"mesh/seams", &MeshCase::family(),
       "split quads, closed vertex fans, tessellated spheres; rays exactly through shared edges and vertices, "
       "and 1-4 ulps off",
       mesh_seams},
      {"mesh/node-faces", &MeshCase::family(),
       "axis-aligned split quads (a flat grid, or a floor meeting a wall): rays exactly on the grid lines where a "
       "BVH's flat node boxes touch, and 2^-k (k = 1..52) of the spacing beside them; sweep offset_k (0: on a line)",
       mesh_node_faces},
      {"mesh/rim", &MeshCase::family(),
       "a flat grid of split quads: rays exactly on its outer edge, and 2^-k (k = 1..52) of the spacing outside it "
       "(misses) or inside it (hits); sweep offset_k (0: on the rim)",
       mesh_rim},
  };
}

}  // namespace graze::gen
