// gen/geometry.hpp — double-precision vector helpers for the generators
// (only IEEE-exact operations, so that cases are the same on every machine).
#pragma once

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

}  // namespace graze::gen::geom
