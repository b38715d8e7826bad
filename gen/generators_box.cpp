// gen/generators_box.cpp — axis-aligned boxes and rays: the cases a BVH's
// node test meets. Boxes on a 2^-8 grid (so that corners, edge points and
// face points are representable and rays through them are exact: o = p −
// 2^j d with d a small integer vector), and the regions the slab tests are
// known to fail in: zero direction components with the origin in a slab
// plane (0·∞), rays exactly through edges and corners (t0 = t1), flat and
// thin boxes, grazing rays, far boxes.
#include <cmath>

#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/families/box.hpp"

namespace graze::gen {

namespace {

using namespace geom;

Case box_case(V o, V d, V lo, V hi) { return Case::of(BoxCase{{o, d}, lo, hi}); }

struct GridBox {
  V lo, hi;
};
// A box on the 2^-8 grid: corners within ±8, sides 1/256 to 4, `flat`
// axes of side 0 (a flat box: the node of an axis-aligned quad).
GridBox grid_box(Rng& g, int flat_axes = 0) {
  GridBox b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = g.range(-2048, 2048) / 256.0;
    b.hi[k] = b.lo[k] + (k < flat_axes ? 0.0 : g.range(1, 1024) / 256.0);
  }
  return b;
}
V mid(const GridBox& b) { return scale(0.5, add(b.lo, b.hi)); }
V int_dir(Rng& g, long m) {
  for (;;) {
    V d = {static_cast<double>(g.range(-m, m)), static_cast<double>(g.range(-m, m)), static_cast<double>(g.range(-m, m))};
    if (d[0] != 0 || d[1] != 0 || d[2] != 0) return d;
  }
}
// A ray exactly through p: o = p − 2^j d (exact on the grid).
Case through(Rng& g, V p, const GridBox& b) {
  const V d = int_dir(g, 4);
  const V o = sub(p, scale(std::ldexp(1.0, static_cast<int>(g.range(0, 4))), d));
  return box_case(o, d, b.lo, b.hi);
}

Case box_uniform(Rng& g) {
  const GridBox b = grid_box(g);
  const V m = mid(b);
  const bool inside = g.below(5) == 0;
  const V size = sub(b.hi, b.lo);
  const V o = inside ? V{b.lo[0] + g.uniform01() * size[0], b.lo[1] + g.uniform01() * size[1], b.lo[2] + g.uniform01() * size[2]}
                     : add(m, scale(20, g.unit3()));
  const V t = add(m, {g.uniform(-1, 1) * size[0], g.uniform(-1, 1) * size[1], g.uniform(-1, 1) * size[2]});
  return box_case(o, inside ? g.unit3() : sub(t, o), b.lo, b.hi);
}

// Exactly through a corner or a point of an edge, and 1-16 ulps off it.
Case box_edges(Rng& g) {
  const GridBox b = grid_box(g);
  V p = {g.coin() ? b.lo[0] : b.hi[0], g.coin() ? b.lo[1] : b.hi[1], g.coin() ? b.lo[2] : b.hi[2]};
  const bool corner = g.coin();
  if (!corner) {
    const int k = static_cast<int>(g.below(3));
    p[k] = b.lo[k] + (b.hi[k] - b.lo[k]) * (g.range(1, 7) / 8.0);
  }
  static const long offsets[] = {0, 0, 1, 2, 16};
  const long n = offsets[g.below(5)];
  if (n) {
    const int k = static_cast<int>(g.below(3));
    p[k] = ulp_step(p[k], g.coin() ? n : -n);
  }
  Case c = through(g, p, b);
  c.sweep_name = "ulps_off";
  c.sweep = static_cast<double>(n);
  return c;
}

// Zero direction components, the origin exactly in a slab's plane (a face
// of the box, or its extension), beside, on and through the box: 0·∞.
Case box_axis_parallel(Rng& g) {
  const GridBox b = grid_box(g);
  const int zeros = static_cast<int>(g.range(1, 2));
  V o = add(mid(b), scale(20, g.unit3()));
  V d = sub(add(mid(b), {g.uniform(-0.6, 0.6) * (b.hi[0] - b.lo[0]), g.uniform(-0.6, 0.6) * (b.hi[1] - b.lo[1]),
                          g.uniform(-0.6, 0.6) * (b.hi[2] - b.lo[2])}),
            o);
  const int first = static_cast<int>(g.below(3));
  for (int z = 0; z < zeros; ++z) {
    const int k = (first + z) % 3;
    d[k] = 0;
    const long where = static_cast<long>(g.below(4));  // lo, hi, inside the slab, outside it
    o[k] = where == 0 ? b.lo[k] : where == 1 ? b.hi[k] : where == 2 ? mid(b)[k] : b.hi[k] + 1;
  }
  Case c = box_case(o, d, b.lo, b.hi);
  c.sweep_name = "zero_components";
  c.sweep = zeros;
  return c;
}

// Origins exactly on a face, an edge or a corner, and inside; rays in every
// direction.
Case box_origin_on(Rng& g) {
  const GridBox b = grid_box(g);
  V o;
  const long on = static_cast<long>(g.below(4));  // 0 inside, 1 a face, 2 an edge, 3 a corner
  for (int k = 0; k < 3; ++k) o[k] = b.lo[k] + (b.hi[k] - b.lo[k]) * (g.range(1, 7) / 8.0);
  for (long j = 0; j < on; ++j) o[j] = g.coin() ? b.lo[j] : b.hi[j];
  Case c = box_case(o, int_dir(g, 4), b.lo, b.hi);
  c.sweep_name = "origin_on";  // 0 inside, 1 a face, 2 an edge, 3 a corner
  c.sweep = static_cast<double>(on);
  return c;
}

// Flat boxes (side 0 on one or two axes: the bounds of an axis-aligned quad
// or segment) and thin ones (side 2^-k, k = 1..40), crossed and grazed.
Case box_flat(Rng& g) {
  const int flat = static_cast<int>(g.range(0, 2));
  GridBox b = grid_box(g, flat);
  const int k = static_cast<int>(g.range(1, 40));
  if (flat == 0) b.hi[0] = b.lo[0] + std::ldexp(1.0, -k);
  const V m = mid(b);
  const V o = add(m, scale(20, g.unit3()));
  Case c = box_case(o, sub(m, o), b.lo, b.hi);
  c.sweep_name = "flat_axes";  // 0: a thin box, side 2^-k on x
  c.sweep = flat;
  return c;
}

// Rays passing an edge at 2^-k of the box's size (k = 1..52), on either side.
Case box_grazing(Rng& g) {
  const GridBox b = grid_box(g);
  const int k = static_cast<int>(g.range(1, 52));
  // An edge along z: x = hi_x, y = hi_y; the ray crosses that edge's line
  // moved outward (or inward) by 2^-k of the box along (1, 1, 0).
  const double s = (g.coin() ? 1 : -1) * std::ldexp(std::max(b.hi[0] - b.lo[0], b.hi[1] - b.lo[1]), -k);
  const V p = {b.hi[0] + s, b.hi[1] + s, b.lo[2] + (b.hi[2] - b.lo[2]) * (g.range(1, 7) / 8.0)};
  const V d = {1, -1, static_cast<double>(g.range(-2, 2))};
  const V o = sub(p, scale(std::ldexp(1.0, static_cast<int>(g.range(2, 5))), d));
  Case c = box_case(o, d, b.lo, b.hi);
  c.grazing = std::ldexp(1.0, -k);
  c.sweep_name = "log2_offset";
  c.sweep = -k;
  return c;
}

// Boxes 2^k (k = 20..60) from the origin, rays from an eye near the origin.
Case box_far(Rng& g) {
  const int k = static_cast<int>(g.range(20, 60));
  const V centre = scale(std::ldexp(1.0, k), g.unit3());
  const double half = std::ldexp(1.0, k - static_cast<int>(g.range(4, 20)));
  const V lo = {centre[0] - half, centre[1] - half, centre[2] - half}, hi = {centre[0] + half, centre[1] + half, centre[2] + half};
  const V o = scale(g.uniform(0, 8), g.unit3());
  const V t = add(centre, scale(half * 1.5, g.in_ball3()));
  Case c = box_case(o, sub(t, o), lo, hi);
  c.sweep_name = "log2_distance";
  c.sweep = k;
  return c;
}

}  // namespace

std::vector<Generator> box_generators() {
  const Family* f = &BoxCase::family();
  return {
      {"box/uniform", f, "grid boxes, rays aimed near them (a fifth from inside)", box_uniform},
      {"box/edges", f, "rays exactly through corners and edge points, and 1-16 ulps off", box_edges},
      {"box/axis-parallel", f, "zero direction components, the origin in a slab plane (0 * inf), beside and through",
       box_axis_parallel},
      {"box/origin-on", f, "origins exactly on a face, an edge, a corner, or inside", box_origin_on},
      {"box/flat", f, "flat boxes (side 0 on one or two axes) and thin ones (2^-k, k = 1..40)", box_flat},
      {"box/grazing", f, "rays passing an edge at 2^-k of the box (k = 1..52), both sides", box_grazing},
      {"box/far", f, "boxes 2^k (k = 20..60) from the origin, rays from near it", box_far},
  };
}

}  // namespace graze::gen
