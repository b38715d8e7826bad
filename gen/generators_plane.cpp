// gen/generators_plane.cpp — the plane family's generators: planes and
// rays, uniform, nearly parallel, far, and spawned on the plane they leave.
//
// The spawn generator builds exactly representable planes (small integer
// normals, points on a 2^-8 grid, d = −n·P exact), so that an origin on the
// plane is exactly on it, and then moves it 1–16 ulps off.
#include <cmath>

#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/families/plane.hpp"

namespace graze::gen {

namespace {

using namespace geom;

Case plane_case(V o, V u, V n, double d) { return Case::of(PlaneCase{{o, u}, {n[0], n[1], n[2], d}}); }

Case plane_uniform(Rng& g) {
  const V n = scale(g.uniform(0.25, 4), g.unit3());
  const V p = box(g, 4);  // a point near the plane (d from it, rounded)
  const V o = box(g, 10);
  const V target = add(p, scale(2, g.in_ball3()));
  return plane_case(o, sub(target, o), n, -dot(n, p));
}

// A ray at an angle ~2^-k (k = 1..52) to the plane, from a height h = 1..8
// above it; both sides of parallel.
Case plane_near_parallel(Rng& g) {
  const long k = g.range(1, 52);
  const V n = g.unit3();
  const V p = box(g, 2);
  const V along = perpendicular(g, n);
  const double h = g.uniform(1, 8);
  const V o = add(p, scale(h, n));
  const double tilt = g.sign() * std::ldexp(1.0, static_cast<int>(-k));
  Case c = plane_case(o, add(along, scale(tilt, n)), n, -dot(n, p));
  c.grazing = tilt;
  c.sweep_name = "log2_angle";
  c.sweep = static_cast<double>(-k);
  return c;
}

// The plane 2^k (k = 1..40) from the origin, rays aimed near its foot point.
Case plane_far(Rng& g) {
  const long k = g.range(1, 40);
  const V n = g.unit3();
  const double L = std::ldexp(g.uniform(1, 2), static_cast<int>(k));
  const V foot = scale(L, n);
  const V o = box(g, 1);
  const V target = add(foot, scale(0.5 * L, box(g, 1)));
  Case c = plane_case(o, sub(target, o), n, -L);
  c.sweep_name = "log2_distance";
  c.sweep = static_cast<double>(k);
  return c;
}

// A secondary ray: its origin on the plane (exactly) or 1–16 ulps off it, in
// any direction, leaving or re-entering. The ulps are double's, or with
// `in_float` float's (a double ulp off rounds back onto the plane in f32).
Case spawn(Rng& g, bool in_float) {
  V n;
  do n = {static_cast<double>(g.range(-4, 4)), static_cast<double>(g.range(-4, 4)), static_cast<double>(g.range(-4, 4))};
  while (n[0] == 0 && n[1] == 0 && n[2] == 0);
  V P = {g.range(-2048, 2048) / 256.0, g.range(-2048, 2048) / 256.0, g.range(-2048, 2048) / 256.0};
  const double d = -dot(n, P);  // exact: small integers times a 2^-8 grid
  static const long offsets[] = {0, 0, 1, 2, 16};
  const long off = offsets[g.below(5)];
  if (off) {
    const int k = static_cast<int>(g.below(3));
    const bool up = g.coin();
    if (in_float) {
      float x = static_cast<float>(P[k]);  // exact: a 2^-8 grid point within ±8
      for (long i = 0; i < off; ++i) x = std::nextafter(x, up ? INFINITY : -INFINITY);
      P[k] = x;
    } else {
      P[k] = ulp_step(P[k], up ? off : -off);
    }
  }
  Case c = plane_case(P, g.unit3(), n, d);
  c.sweep_name = "ulps_off";
  c.sweep = static_cast<double>(off);
  return c;
}
Case plane_spawn(Rng& g) { return spawn(g, false); }
Case plane_spawn32(Rng& g) { return spawn(g, true); }

}  // namespace

std::vector<Generator> plane_generators() {
  const Family* f = &PlaneCase::family();
  return {
      {"plane/uniform", f, "random planes, rays aimed within 2 of a point near them", plane_uniform},
      {"plane/near-parallel", f, "rays at an angle ±2^-k (k = 1..52) to the plane, from 1-8 above it",
       plane_near_parallel},
      {"plane/far", f, "planes 2^k (k = 1..40) from the origin", plane_far},
      {"plane/spawn", f, "secondary rays: origins exactly on the plane or 1-16 ulps (of double) off, any direction",
       plane_spawn},
      {"plane/spawn32", f, "as plane/spawn, 1-16 ulps of float off (what f32 routines see off the plane)",
       plane_spawn32},
  };
}

}  // namespace graze::gen
