// gen/generators_pip.cpp — the point-in-polygon family's generators: star
// rings on a grid, points on their edges and vertices, level with a
// vertex, a hair beside an edge, rings with holes, and rings at map
// magnitudes (UTM, web-Mercator, longitude/latitude), and a coastline's
// size of ring (the Koch snowflake of level 8).
#include <algorithm>
#include <cmath>

#include "exact/point_in_polygon.hpp"
#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/families/point_in_polygon.hpp"

namespace graze::gen {

namespace {

using namespace geom;

// A star ring of 3..max vertices around c: points at radius 0.5..r sorted
// by angle (exact), on the grid; valid (simple, no collinear ring).
std::vector<P2> star_ring(Rng& g, P2 c, double r, int max) {
  for (;;) {
    const int m = static_cast<int>(g.range(3, max));
    std::vector<P2> rim;
    while (static_cast<int>(rim.size()) < m) {
      const P2 p = {on_grid(g, -r, r), on_grid(g, -r, r)};
      if (std::fabs(p[0]) + std::fabs(p[1]) >= 0.25 * r) rim.push_back(p);
    }
    rim = star(rim);
    for (auto& p : rim) p = {p[0] + c[0], p[1] + c[1]};
    if (exact::rings_error({rim}, true).empty()) return rim;
  }
}

Case pip_case(P2 q, std::vector<P2> ring, std::vector<std::vector<P2>> holes = {}) {
  PointInPolygonCase c;
  c.point = q;
  c.polygon = std::move(ring);
  c.holes = std::move(holes);
  return Case::of(c);
}

// A point of edge i: a + (b − a) j/16 (j = 1..15), exactly.
P2 on_edge(Rng& g, const std::vector<P2>& ring, std::size_t i) {
  const P2 a = ring[i], b = ring[(i + 1) % ring.size()];
  const double s = static_cast<double>(g.range(1, 15)) / 16.0;
  return {a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s};
}

Case pip_uniform(Rng& g) {
  auto ring = star_ring(g, {0, 0}, 4, 12);
  return pip_case({g.uniform(-4.5, 4.5), g.uniform(-4.5, 4.5)}, std::move(ring));
}

// Exactly on an edge or at a vertex, and 1, 4 or 16 ulps off in one
// coordinate: ulps of a double, or (one time in two) of a float, so that
// an f32 routine, which sees the point rounded to float, meets them too.
Case pip_edges(Rng& g) {
  auto ring = star_ring(g, {0, 0}, 4, 12);
  const std::size_t i = g.below(ring.size());
  P2 q = g.coin() ? on_edge(g, ring, i) : ring[i];
  static const long offsets[] = {0, 0, 1, 4, 16};
  const long off = offsets[g.below(5)];
  if (off) {
    const int k = static_cast<int>(g.below(2));
    const long n = g.coin() ? off : -off;
    if (g.coin()) {
      q[k] = ulp_step(q[k], n);
    } else {  // q[k] is on the 2^-19 grid within 8: a float, stepped in floats
      float f = static_cast<float>(q[k]);
      for (long s = 0; s < off; ++s) f = std::nextafter(f, n > 0 ? 8.0f : -8.0f);
      q[k] = f;
    }
  }
  Case c = pip_case(q, std::move(ring));
  c.sweep_name = "ulps_off";
  c.sweep = static_cast<double>(off);
  return c;
}

// Level with a vertex (y equal to a vertex's y, exactly), x anywhere across
// the ring: the crossing test's classic degenerate case. One time in two a
// ring with a horizontal edge at that height (two consecutive vertices at
// one y).
Case pip_level(Rng& g) {
  for (;;) {
    auto ring = star_ring(g, {0, 0}, 4, 12);
    const std::size_t i = g.below(ring.size());
    if (g.coin()) ring[(i + 1) % ring.size()][1] = ring[i][1];
    if (!exact::rings_error({ring}, true).empty()) continue;
    const P2 q = {fine(g), ring[i][1]};
    return pip_case(q, std::move(ring));
  }
}

// 2^-k (k = 1..52) of an edge's length beside it, across it: the side a
// rounded cross product decides.
Case pip_beside(Rng& g) {
  auto ring = star_ring(g, {0, 0}, 4, 12);
  const std::size_t i = g.below(ring.size());
  const P2 a = ring[i], b = ring[(i + 1) % ring.size()], p = on_edge(g, ring, i);
  const long k = g.range(1, 52);
  const double s = g.sign() * std::ldexp(1.0, static_cast<int>(-k));
  const P2 q = {p[0] - (b[1] - a[1]) * s, p[1] + (b[0] - a[0]) * s};
  Case c = pip_case(q, std::move(ring));
  c.sweep_name = "log2_offset";
  c.sweep = static_cast<double>(-k);
  return c;
}

// An outer ring with 1-3 holes (stars of radius 0.3..0.6 on a 3 × 3 grid of
// centres, disjoint); the point uniform, on a hole's edge or vertex, or
// inside a hole.
Case pip_holes(Rng& g) {
  for (;;) {
    std::vector<P2> outer = {{-4, -4}, {4, -4}, {4, 4}, {-4, 4}};
    if (g.coin()) outer = star_ring(g, {0, 0}, 8, 10);
    std::vector<std::vector<P2>> holes;
    std::vector<int> used;
    const int n = static_cast<int>(g.range(1, 3));
    while (static_cast<int>(holes.size()) < n) {
      const int cell = static_cast<int>(g.below(9));
      if (std::find(used.begin(), used.end(), cell) != used.end()) continue;
      used.push_back(cell);
      holes.push_back(star_ring(g, {(cell % 3 - 1) * 1.5, (cell / 3 - 1) * 1.5}, g.uniform(0.3, 0.6), 8));
    }
    std::vector<exact::PipRing> rings = {outer};
    rings.insert(rings.end(), holes.begin(), holes.end());
    if (!exact::rings_error(rings, true).empty()) continue;
    const auto& h = holes[g.below(holes.size())];
    P2 q;
    switch (g.below(4)) {
      case 0: q = {g.uniform(-4.5, 4.5), g.uniform(-4.5, 4.5)}; break;
      case 1: q = on_edge(g, h, g.below(h.size())); break;
      case 2: q = h[g.below(h.size())]; break;
      default: {  // the hole's centre region: inside it
        double cx = 0, cy = 0;
        for (const auto& v : h) cx += v[0], cy += v[1];
        q = {cx / static_cast<double>(h.size()), cy / static_cast<double>(h.size())};
      }
    }
    return pip_case(q, std::move(outer), std::move(holes));
  }
}

// Map magnitudes: a star ring of feature size 2^f about a centre where a
// GIS pipeline holds coordinates — UTM (easting ~5·10^5 m, northing
// ~5.4·10^6 m; features 2^-10..2^10 m), web-Mercator (±2·10^7 m; 2^-10..2^10
// m) or longitude/latitude (degrees; 2^-30..2^-10, about 10^-9 to 10^-3) —
// its vertices rounded there; the point on an edge (rounded: beside it by
// the rounding), at a vertex, 2^-k of the feature beside an edge, or uniform.
Case pip_gis(Rng& g) {
  const int kind = static_cast<int>(g.below(3));
  P2 centre;
  long f;
  if (kind == 0) centre = {g.uniform(1.6e5, 8.4e5), g.uniform(1e5, 9.3e6)}, f = g.range(-10, 10);
  else if (kind == 1) centre = {g.uniform(-2e7, 2e7), g.uniform(-2e7, 2e7)}, f = g.range(-10, 10);
  else centre = {g.uniform(-180, 180), g.uniform(-85, 85)}, f = g.range(-30, -10);
  const double size = std::ldexp(1.0, static_cast<int>(f));
  for (;;) {
    auto unit = star_ring(g, {0, 0}, 4, 10);
    std::vector<P2> ring;
    for (const auto& v : unit) ring.push_back({centre[0] + v[0] * size / 4, centre[1] + v[1] * size / 4});
    if (!exact::rings_error({ring}, true).empty()) continue;
    const std::size_t i = g.below(ring.size());
    P2 q;
    switch (g.below(4)) {
      case 0: q = on_edge(g, ring, i); break;
      case 1: q = ring[i]; break;
      case 2: {
        const P2 a = ring[i], b = ring[(i + 1) % ring.size()], p = on_edge(g, ring, i);
        const double s = g.sign() * std::ldexp(1.0, static_cast<int>(-g.range(1, 40)));
        q = {p[0] - (b[1] - a[1]) * s, p[1] + (b[0] - a[0]) * s};
        break;
      }
      default: q = {centre[0] + g.uniform(-0.6, 0.6) * size, centre[1] + g.uniform(-0.6, 0.6) * size};
    }
    Case c = pip_case(q, std::move(ring));
    c.sweep_name = "log2_magnitude";  // of the coordinates: where their last bits are
    c.sweep = static_cast<double>(std::ilogb(std::max(std::fabs(centre[0]), std::fabs(centre[1]))));
    return c;
  }
}

// Near-degenerate rings: a spike (an apex 2^k out, its base 2^-j wide) or
// collinear vertices (an edge's midpoint as a vertex); the point near the
// spike's axis or the straight vertex.
Case pip_spikes(Rng& g) {
  for (;;) {
    auto ring = star_ring(g, {0, 0}, 2, 8);
    const std::size_t i = g.below(ring.size());
    const P2 a = ring[i], b = ring[(i + 1) % ring.size()];
    const P2 m = {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
    P2 q;
    if (g.coin()) {
      // A spike out of edge i's midpoint: base 2^-j (j = 4..40) wide, apex 2^k (k = 0..3) out.
      const double w = std::ldexp(1.0, -static_cast<int>(g.range(4, 40)));
      const P2 u = {b[0] - a[0], b[1] - a[1]}, n = {-(b[1] - a[1]), b[0] - a[0]};
      const double out = std::ldexp(1.0, static_cast<int>(g.range(0, 3)));
      const P2 left = {m[0] - u[0] * w, m[1] - u[1] * w}, right = {m[0] + u[0] * w, m[1] + u[1] * w};
      const P2 apex = {m[0] + n[0] * out, m[1] + n[1] * out};
      ring.insert(ring.begin() + static_cast<long>(i) + 1, {left, apex, right});
      const double s = g.uniform(0, 1);
      q = {m[0] + n[0] * out * s + u[0] * w * g.uniform(-2, 2), m[1] + n[1] * out * s + u[1] * w * g.uniform(-2, 2)};
    } else {
      ring.insert(ring.begin() + static_cast<long>(i) + 1, m);  // collinear: a straight vertex
      q = {m[0] + ulp_step(0.0, g.range(-4, 4)) + (g.coin() ? 0.0 : std::ldexp(1.0, -static_cast<int>(g.range(1, 50)))),
           m[1]};
    }
    if (!exact::rings_error({ring}, true).empty()) continue;
    return pip_case(q, std::move(ring));
  }
}

// Points against the Koch snowflake of level 8 (196 608 vertices, a
// coastline's size; shared by every case, named "koch:8" in the case
// format): uniform over its box, at a vertex, 2^-k (k = 1..52) of an edge's
// length beside the edge's middle, or level with a vertex 2^-k of an edge
// beside it in x. What it measures is the cost of a point against a large
// ring as much as the answers (docs/concepts.md states both).
Case pip_coastline(Rng& g) {
  const NamedRing& koch = *find_named_ring("koch:8");
  const std::vector<P2>& ring = koch.ring;
  const std::size_t n = ring.size(), i = g.below(n);
  const P2 a = ring[i], b = ring[(i + 1) % n];
  PointInPolygonCase c;
  c.polygon = koch.ring;
  Case out;
  switch (g.below(4)) {
    case 0: {
      c.point = {g.uniform(-1, 1), g.uniform(-1.2, 1.2)};
      out = Case::of(c);
      break;
    }
    case 1: {
      c.point = a;
      out = Case::of(c);
      break;
    }
    case 2: {
      const long k = g.range(1, 52);
      const double t = g.sign() * std::ldexp(1.0, static_cast<int>(-k));
      c.point = {(a[0] + b[0]) / 2 + (b[1] - a[1]) * t, (a[1] + b[1]) / 2 - (b[0] - a[0]) * t};
      out = Case::of(c);
      out.sweep_name = "log2_offset";
      out.sweep = static_cast<double>(-k);
      break;
    }
    default: {
      const long k = g.range(1, 52);
      c.point = {a[0] + g.sign() * std::ldexp(std::fabs(b[0] - a[0]) + std::fabs(b[1] - a[1]), static_cast<int>(-k)), a[1]};
      out = Case::of(c);
      break;
    }
  }
  return out;
}

}  // namespace

std::vector<Generator> pip_generators() {
  const Family* f = &PointInPolygonCase::family();
  return {
      {"point-in-polygon/uniform", f, "star rings of 3-12 grid vertices; points uniform over their box", pip_uniform},
      {"point-in-polygon/edges", f, "points exactly on edges and at vertices, and 1-16 ulps off", pip_edges},
      {"point-in-polygon/level", f, "points level with a vertex (its y exactly), some rings with a horizontal edge there",
       pip_level},
      {"point-in-polygon/beside", f, "points 2^-k (k = 1..52) of an edge's length beside it; sweep log2_offset",
       pip_beside},
      {"point-in-polygon/holes", f, "an outer ring with 1-3 star holes; points uniform, on a hole's edges and vertices, "
                                    "inside a hole", pip_holes},
      {"point-in-polygon/gis", f, "rings at UTM, web-Mercator and longitude/latitude magnitudes (features 2^-30..2^10); "
                                  "points on edges (rounded), at vertices, beside, uniform; sweep log2_magnitude", pip_gis},
      {"point-in-polygon/spikes", f, "spikes 2^-4..2^-40 wide and collinear (straight) vertices; points near them",
       pip_spikes},
      {"point-in-polygon/coastline", f, "the Koch snowflake of level 8 (196 608 vertices, \"koch:8\"): points uniform, "
                                        "at vertices, 2^-k of an edge beside it, level with a vertex; sweep log2_offset",
       pip_coastline},
  };
}

}  // namespace graze::gen
