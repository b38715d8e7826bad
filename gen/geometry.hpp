// gen/geometry.hpp — double-precision vector helpers for the generators
// (only IEEE-exact operations, so that cases are the same on every machine).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "gen/rng.hpp"
#include "num/vec3.hpp"
#include "src/family.hpp"

namespace graze::gen::geom {

using V = Vec3d;
inline V add(V a, V b) { return num::add3(a, b); }
inline V sub(V a, V b) { return num::sub3(a, b); }
inline V scale(double s, V a) { return num::scale3(s, a); }
inline double dot(V a, V b) { return num::dot3(a, b); }
inline V cross(V a, V b) { return num::cross3(a, b); }
inline V normalize(V a) { return scale(1.0 / std::sqrt(dot(a, a)), a); }
inline V box(Rng& g, double h) { return {g.uniform(-h, h), g.uniform(-h, h), g.uniform(-h, h)}; }

// A unit vector perpendicular to the unit vector u.
inline V perpendicular(Rng& g, V u) {
  for (;;) {
    V w = cross(u, g.unit3());
    double n2 = dot(w, w);
    if (n2 > 0x1p-10) return scale(1.0 / std::sqrt(n2), w);
  }
}

// Step x by n ulps (n may be negative).
inline double ulp_step(double x, long n) {
  for (; n > 0; --n) x = std::nextafter(x, INFINITY);
  for (; n < 0; ++n) x = std::nextafter(x, -INFINITY);
  return x;
}

// An octahedron subdivided `levels` times, vertices pushed to the unit
// sphere (rounded), scaled by r about centre. Closed: no border.
// (gen/generators_polygon.cpp)
void sphere_mesh(int levels, double r, V centre, std::vector<V>& vs, std::vector<std::array<long long, 3>>& ts);

// ---- the 2^-15 grid the polygon, mesh and point-in-polygon generators share

// A fine grid coordinate: a multiple of 2^-15 in [−4, 4] (18 bits), so that
// seam points P = a + (b − a) j/16 still fit in a float's 24 bits while the
// routines' products round.
inline double fine(Rng& g) { return g.range(-131072, 131072) / 32768.0; }
// A uniform value in [lo, hi) rounded to the 2^-15 grid (exact: a power-of-two scaling and a rounding).
inline double on_grid(Rng& g, double lo, double hi) { return std::round(g.uniform(lo, hi) * 32768.0) / 32768.0; }

// ---- 2D: grid points, hulls and star-shaped rings (the polygon and
// point-in-polygon generators)
using P2 = std::array<double, 2>;

inline double cross2(P2 o, P2 a, P2 b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }

// Convex hull of grid points (Andrew's monotone chain; exact on the grid).
inline std::vector<P2> hull(std::vector<P2> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Points sorted by angle around the origin (exact: half-plane, then cross
// product): a simple, in general concave, polygon.
inline std::vector<P2> star(std::vector<P2> p) {
  auto half = [](P2 a) { return a[1] < 0 || (a[1] == 0 && a[0] < 0); };
  std::sort(p.begin(), p.end(), [&](P2 a, P2 b) {
    if (half(a) != half(b)) return half(a) < half(b);
    return cross2({0, 0}, a, b) > 0;
  });
  return p;
}

}  // namespace graze::gen::geom
