// plugins/common/convex.hpp — graze's polyhedra (halfspaces a x + b y + c z
// + d <= 0) in the forms physics engines take: a box (centre and half
// extents) when the halfspaces are one pair per axis, or a hull (vertices,
// and per face its vertices in order). Adapter code, not measured code: it
// computes in long double from the values graze gives the routine, so that
// what it adds (one rounding of each vertex, centre and extent to the
// library's type) stays below the library's own error; plugins/README.md
// says so beside the figures.
#ifndef GRAZE_PLUGINS_CONVEX_HPP
#define GRAZE_PLUGINS_CONVEX_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "num/vec3.hpp"

namespace graze_plugins {

using V3 = std::array<long double, 3>;

inline V3 cross(const V3& a, const V3& b) { return graze::num::cross3(a, b); }
inline long double dot(const V3& a, const V3& b) { return graze::num::dot3(a, b); }

// How far (in L1, a bound on the distance) the farthest of n points is from
// o: a ray cast's segment of length 2·reach/|d| + 1 holds every hit.
template <class T> long double reach(const T* o, const V3* p, std::size_t n) {
  long double far = 0;
  for (std::size_t i = 0; i < n; ++i) {
    long double s = 0;
    for (int k = 0; k < 3; ++k) s += std::fabs(p[i][k] - o[k]);
    far = std::max(far, s);
  }
  return far;
}

// An axis-aligned box: the halfspaces are exactly one x <= hi and one
// -x <= -lo (any positive scale) per axis, nothing else.
struct Box {
  V3 lo{}, hi{};
};
template <class T> bool as_box(const T* h, int count, Box& box) {
  if (count != 6) return false;
  bool seen_lo[3] = {false, false, false}, seen_hi[3] = {false, false, false};
  for (int i = 0; i < count; ++i) {
    const T* p = h + 4 * i;
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (p[k] != 0) {
        if (axis >= 0) return false;
        axis = k;
      }
    if (axis < 0) return false;
    const long double bound = -static_cast<long double>(p[3]) / p[axis];
    if (p[axis] > 0) {
      if (seen_hi[axis]) return false;
      seen_hi[axis] = true, box.hi[axis] = bound;
    } else {
      if (seen_lo[axis]) return false;
      seen_lo[axis] = true, box.lo[axis] = bound;
    }
  }
  for (int k = 0; k < 3; ++k)
    if (!(box.lo[k] < box.hi[k])) return false;
  return true;
}

// The vertices of a bounded polyhedron, and per halfspace the vertices on
// its plane in counter-clockwise order seen from outside (an empty list for
// a redundant halfspace). False when it is unbounded, empty or flat.
struct Hull {
  std::vector<V3> points;
  std::vector<std::vector<unsigned>> faces;  // per halfspace
};
template <class T> bool as_hull(const T* h, int count, Hull& hull) {
  std::vector<V3> n(count);
  std::vector<long double> d(count);
  long double scale = 0;
  for (int i = 0; i < count; ++i) {
    n[i] = {h[4 * i], h[4 * i + 1], h[4 * i + 2]};
    const long double len = std::sqrt(dot(n[i], n[i]));
    if (len == 0) return false;
    for (auto& x : n[i]) x /= len;
    d[i] = h[4 * i + 3] / len;
    scale = std::max(scale, std::fabs(d[i]));
  }
  // Bounded: no direction u != 0 with n_i·u <= 0 for all i. When the
  // polyhedron has a vertex, its recession cone is pointed and, if not {0},
  // has an extreme ray along some n_i × n_j.
  const long double eps = 64 * std::numeric_limits<long double>::epsilon();
  for (int i = 0; i < count; ++i)
    for (int j = i + 1; j < count; ++j) {
      V3 u = cross(n[i], n[j]);
      const long double len = std::sqrt(dot(u, u));
      if (len == 0) continue;
      for (auto& x : u) x /= len;
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        bool recedes = true;
        for (int k = 0; k < count && recedes; ++k) recedes = sgn * dot(n[k], u) <= eps;
        if (recedes) return false;
      }
    }
  const long double tol = eps * std::max<long double>(1, scale) * 16;
  auto inside = [&](const V3& x) {
    for (int k = 0; k < count; ++k)
      if (dot(n[k], x) + d[k] > tol) return false;
    return true;
  };
  hull.points.clear();
  for (int i = 0; i < count; ++i)
    for (int j = i + 1; j < count; ++j)
      for (int k = j + 1; k < count; ++k) {
        const V3 jk = cross(n[j], n[k]), ki = cross(n[k], n[i]), ij = cross(n[i], n[j]);
        const long double det = dot(n[i], jk);
        if (det == 0) continue;
        V3 x;
        for (int c = 0; c < 3; ++c) x[c] = -(d[i] * jk[c] + d[j] * ki[c] + d[k] * ij[c]) / det;
        if (!inside(x)) continue;
        bool dup = false;
        for (const auto& p : hull.points) {
          const V3 e{p[0] - x[0], p[1] - x[1], p[2] - x[2]};
          dup = dup || std::sqrt(dot(e, e)) <= tol;
        }
        if (!dup) hull.points.push_back(x);
      }
  if (hull.points.size() < 4) return false;
  hull.faces.assign(count, {});
  for (int i = 0; i < count; ++i) {
    auto& f = hull.faces[i];
    V3 centre{0, 0, 0};
    for (unsigned v = 0; v < hull.points.size(); ++v)
      if (std::fabs(dot(n[i], hull.points[v]) + d[i]) <= tol) {
        f.push_back(v);
        for (int c = 0; c < 3; ++c) centre[c] += hull.points[v][c];
      }
    if (f.size() < 3) {
      f.clear();
      continue;
    }
    for (auto& c : centre) c /= f.size();
    // Counter-clockwise about the outward normal n_i.
    const V3 e0{hull.points[f[0]][0] - centre[0], hull.points[f[0]][1] - centre[1], hull.points[f[0]][2] - centre[2]};
    const V3 e1 = cross(n[i], e0);
    auto angle = [&](unsigned v) {
      const V3 e{hull.points[v][0] - centre[0], hull.points[v][1] - centre[1], hull.points[v][2] - centre[2]};
      return std::atan2(dot(e, e1), dot(e, e0));
    };
    std::sort(f.begin(), f.end(), [&](unsigned a, unsigned b) { return angle(a) < angle(b); });
  }
  return true;
}

}  // namespace graze_plugins

#endif
