// float/point_in_polygon.hpp — a 2D point against rings (an outer ring and
// its holes, each closed implicitly), in floating point: the inside tests
// that map, CAD, game and GIS code calls alone, and that the polygon
// family's routines run on a polygon's projection (float/polygon.hpp calls
// the ring tests here, so that both families measure one piece of code).
//
// Every test reads one ring through `at(i)` (its i-th vertex as
// std::array<T, 2>) so that a projected 3D polygon and a 2D ring share it.
// Names match the registry: pip_crossing here is
// point-in-polygon/crossing/<type>.
//
// The failure regions they share: a point on an edge or at a vertex (the
// boundary, where a two-valued test may answer either way), a point level
// with a vertex (the crossing test's classic degenerate case, which the
// half-open rule y_i > y != y_j > y settles consistently), and a point a
// hair beside an edge, where the edge's side is a rounded difference of
// products — at map coordinates (UTM eastings near 5·10^5) the last bits
// decide.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace graze::fp {

template <class T> using P2 = std::array<T, 2>;
template <class T> using Ring = std::vector<P2<T>>;

// Where a three-valued test puts the point.
enum class Location { outside, inside, boundary };

namespace pip_detail {

// (b − a) × (p − a): positive when p is left of the directed edge a → b.
template <class T> T is_left(const P2<T>& a, const P2<T>& b, const P2<T>& p) {
  return (b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1]);
}

}  // namespace pip_detail

// Franklin's pnpoly (W. R. Franklin, "PNPOLY — Point Inclusion in Polygon
// Test", 1970s, wrf.ecse.rpi.edu/Research/Short_Notes/pnpoly.html): the
// even–odd crossing number of a ray to +x, an edge counted where
// (y_i > y) != (y_j > y) (the half-open rule) and x < the edge's x at y,
// computed with one division. Flips the parity of `in` for each crossing
// of this ring. Known to fail: a point beside an edge (the division and
// the product round), a point on the boundary (either answer).
template <class T, class At> void crossing_flips(const P2<T>& p, std::size_t m, At at, bool& in) {
  for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
    const P2<T> a = at(i), b = at(j);
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
  }
}

// Sunday's winding number (D. Sunday, "Inclusion of a Point in a Polygon",
// geomalgorithms.com, 2001): upward edges with the point strictly left count
// +1, downward edges with it strictly right −1, by the sign of a rounded
// cross product (isLeft; no division). Adds this ring's winding to `wn`.
// Known to fail: a point beside an edge (the cross product's rounding).
template <class T, class At> void winding_add(const P2<T>& p, std::size_t m, At at, int& wn) {
  for (std::size_t i = 0; i < m; ++i) {
    const P2<T> a = at(i), b = at((i + 1) % m);
    const T left = pip_detail::is_left(a, b, p);
    if (a[1] <= p[1]) {
      if (b[1] > p[1] && left > T(0)) ++wn;
    } else if (b[1] <= p[1] && left < T(0)) {
      --wn;
    }
  }
}

// The edge functions (closed half planes): all ≥ 0 or all ≤ 0 — the inside
// test of a convex ring (a triangle rasteriser's). Correct for convex rings
// only; on the boundary it answers inside.
template <class T, class At> bool edge_function_inside(const P2<T>& p, std::size_t m, At at) {
  bool pos = false, neg = false;
  for (std::size_t i = 0; i < m; ++i) {
    const P2<T> a = at(i), b = at((i + 1) % m);
    const T e = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    pos = pos || e > T(0);
    neg = neg || e < T(0);
  }
  return !(pos && neg);
}

// Hormann and Agathos, "The point in polygon problem for arbitrary
// polygons", Computational Geometry 20 (2001), Algorithm 7: the winding
// number by quadrant-free crossings of the ray to +x, with the boundary
// detected — a vertex equal to the point, a horizontal edge through it, an
// edge whose determinant with the point is 0 — and reported. Adds this
// ring's winding to `wn`; returns false when it finds the point on the ring.
// Known to fail: the determinant's rounding beside an edge (an edge point
// missed, or a point beside it taken for one).
template <class T, class At> bool hormann_agathos_add(const P2<T>& r, std::size_t m, At at, int& wn) {
  const P2<T> first = at(0);
  if (first[0] == r[0] && first[1] == r[1]) return false;
  for (std::size_t i = 0; i < m; ++i) {
    const P2<T> pi = at(i), pj = at((i + 1) % m);
    if (pj[1] == r[1]) {
      if (pj[0] == r[0]) return false;
      if (pi[1] == r[1] && ((pj[0] > r[0]) == (pi[0] < r[0]))) return false;
    }
    if ((pi[1] < r[1]) != (pj[1] < r[1])) {
      const int step = pj[1] > pi[1] ? 1 : -1;
      if (pi[0] >= r[0]) {
        if (pj[0] > r[0]) {
          wn += step;
        } else {
          const T d = (pi[0] - r[0]) * (pj[1] - r[1]) - (pj[0] - r[0]) * (pi[1] - r[1]);
          if (d == T(0)) return false;
          if ((d > T(0)) == (pj[1] > pi[1])) wn += step;
        }
      } else if (pj[0] > r[0]) {
        const T d = (pi[0] - r[0]) * (pj[1] - r[1]) - (pj[0] - r[0]) * (pi[1] - r[1]);
        if (d == T(0)) return false;
        if ((d > T(0)) == (pj[1] > pi[1])) wn += step;
      }
    }
  }
  return true;
}

// The angle sum: Σ atan2(cross, dot) of the angles the edges subtend at the
// point, 2π times the winding number (rounded to the nearest integer). The
// textbook's second method; slow (one atan2 an edge) and, at a point on or
// near an edge, an angle near ±π whose sign rounding decides.
template <class T, class At> int angle_winding(const P2<T>& p, std::size_t m, At at) {
  T sum = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const P2<T> a = at(i), b = at((i + 1) % m);
    const T ax = a[0] - p[0], ay = a[1] - p[1], bx = b[0] - p[0], by = b[1] - p[1];
    sum += std::atan2(ax * by - ay * bx, ax * bx + ay * by);
  }
  // sum is near 2πk; k = round(sum / 2π).
  const T two_pi = T(2) * std::acos(T(-1));
  return static_cast<int>(std::lround(sum / two_pi));
}

}  // namespace graze::fp
