// float/polygon.hpp — ray against a planar polygon or a triangle, in
// floating point.
//
// Every routine returns the plane parameter t of the hit (t ≥ 0), or
// nothing. Polygon routines first intersect the polygon's plane, then test
// the point; triangle routines (Möller–Trumbore, Woop–Benthin–Wald, Plücker)
// do both at once. Names match the registry: polygon_lecture_best here is
// polygon/lecture-best/<type>; triangle_watertight is polygon/watertight
// and mesh/watertight.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "float/point_in_polygon.hpp"
#include "float/vec.hpp"

namespace graze::fp {

template <class T>
using Polygon = std::vector<Vec3<T>>;

namespace detail {

// t of the plane n·x + D = 0 along the ray, D = −n·p for a point p of the
// plane; nothing when the ray is parallel (n·u = 0) or t < 0.
template <class T>
inline std::optional<T> plane_t(const Ray<T>& r, Vec3<T> n, Vec3<T> p) {
  const T den = dot(n, r.d);
  if (den == T(0)) return std::nullopt;
  const T t = dot(n, p - r.o) / den;
  if (!(t >= T(0))) return std::nullopt;
  return t;
}

// The dominant axis of n (largest |component|): the axis dropped when the
// polygon is projected.
template <class T>
inline int dominant_axis(Vec3<T> n) {
  const T ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  return ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
}
template <class T>
inline std::array<T, 2> drop(Vec3<T> p, int k) {
  return k == 0 ? std::array<T, 2>{p.y, p.z} : k == 1 ? std::array<T, 2>{p.z, p.x} : std::array<T, 2>{p.x, p.y};
}

// Newell's normal: Σ (y_i − y_j)(z_i + z_j), … over the edges (i, j).
template <class T>
inline Vec3<T> newell_normal(const Polygon<T>& v) {
  Vec3<T> n{0, 0, 0};
  const std::size_t m = v.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3<T>& a = v[i];
    const Vec3<T>& b = v[(i + 1) % m];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

// Newell's plane, the ray's point in it, and that point on the dominant-axis
// projection (the start of the crossing, winding and edge-function tests).
template <class T>
struct PlanePoint {
  T t;
  int axis;
  std::array<T, 2> p;
};
template <class T>
inline std::optional<PlanePoint<T>> newell_plane_point(const Ray<T>& r, const Polygon<T>& v) {
  const Vec3<T> n = newell_normal(v);
  auto t = plane_t(r, n, v[0]);
  if (!t) return std::nullopt;
  const int k = dominant_axis(n);
  return PlanePoint<T>{*t, k, drop(r.o + (*t) * r.d, k)};
}

// The lecture's method after its plane is chosen: the normal n and a vertex
// p of the plane give t; the point and the vertices go to planar
// coordinates on the basis b0 = the edge from v[i] to v[i+1] (normalised),
// b1 = n × b0 (normalised); the point is clipped against each edge's half
// plane (inside: on the same side as the polygon's orientation, closed).
// Correct for convex polygons only, as in the lecture.
template <class T>
inline std::optional<T> lecture_with_plane(const Ray<T>& r, const Polygon<T>& v, Vec3<T> n, std::size_t i0) {
  auto t = plane_t(r, n, v[i0]);
  if (!t) return std::nullopt;
  const Vec3<T> p = r.o + (*t) * r.d;
  const std::size_t m = v.size();
  const Vec3<T> e = v[(i0 + 1) % m] - v[i0];
  const Vec3<T> b0 = (T(1) / length(e)) * e;
  Vec3<T> b1 = cross(n, b0);
  b1 = (T(1) / length(b1)) * b1;
  auto planar = [&](Vec3<T> x) {
    const Vec3<T> w = x - v[i0];
    return std::array<T, 2>{dot(w, b0), dot(w, b1)};
  };
  std::vector<std::array<T, 2>> q(m);
  for (std::size_t k = 0; k < m; ++k) q[k] = planar(v[k]);
  const auto pp = planar(p);
  // Orientation of the polygon in these coordinates (its signed area).
  T area = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const auto &a = q[k], &b = q[(k + 1) % m];
    area += a[0] * b[1] - a[1] * b[0];
  }
  const T s = area >= T(0) ? T(1) : T(-1);
  for (std::size_t k = 0; k < m; ++k) {
    const auto &a = q[k], &b = q[(k + 1) % m];
    const T side = (b[0] - a[0]) * (pp[1] - a[1]) - (b[1] - a[1]) * (pp[0] - a[0]);
    if (s * side < T(0)) return std::nullopt;
  }
  return t;
}

}  // namespace detail

// polygon/lecture: the plane from the first three vertices (normal = the
// cross product of the two edges at the middle vertex v1, D from v1), then
// the lecture's planar clipping. Known to fail: the lecture's own warning —
// when the angle at v1 is near 0 or 180° the normal is mostly rounding
// error; concave polygons (the clipping assumes convexity).
template <class T>
inline std::optional<T> polygon_lecture(const Ray<T>& r, const Polygon<T>& v) {
  const Vec3<T> n = cross(v[2] - v[1], v[0] - v[1]);
  return detail::lecture_with_plane(r, v, n, 1);
}

// polygon/lecture-best: the same, with the triple of successive vertices
// whose angle is best conditioned (largest |sin| of the angle at the middle
// vertex).
template <class T>
inline std::optional<T> polygon_lecture_best(const Ray<T>& r, const Polygon<T>& v) {
  const std::size_t m = v.size();
  std::size_t best = 1;
  T best_sin = -1;
  Vec3<T> best_n{0, 0, 0};
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3<T> a = v[(i + m - 1) % m] - v[i], b = v[(i + 1) % m] - v[i];
    const Vec3<T> n = cross(b, a);
    const T s = length(n) / (length(a) * length(b));
    if (s > best_sin) best_sin = s, best = i, best_n = n;
  }
  return detail::lecture_with_plane(r, v, best_n, best);
}

// polygon/lecture-newell: the same, with Newell's normal (every vertex
// contributes; exact for planar polygons up to rounding).
template <class T>
inline std::optional<T> polygon_lecture_newell(const Ray<T>& r, const Polygon<T>& v) {
  return detail::lecture_with_plane(r, v, detail::newell_normal(v), 0);
}

// polygon/crossing: Newell's plane, then the even–odd crossing test on the
// dominant-axis projection (the half-open rule of Franklin's pnpoly): a
// point on the boundary may be in or out, consistently for a shared edge.
template <class T>
inline std::optional<T> polygon_crossing(const Ray<T>& r, const Polygon<T>& v) {
  const auto hit = detail::newell_plane_point(r, v);
  if (!hit) return std::nullopt;
  const auto [t, k, p] = *hit;
  bool in = false;
  crossing_flips<T>(p, v.size(), [&, k = k](std::size_t i) { return detail::drop(v[i], k); }, in);
  return in ? std::optional<T>(t) : std::nullopt;
}

// polygon/winding: Newell's plane, then Sunday's winding number on the
// dominant-axis projection (isLeft tests, no division).
template <class T>
inline std::optional<T> polygon_winding(const Ray<T>& r, const Polygon<T>& v) {
  const auto hit = detail::newell_plane_point(r, v);
  if (!hit) return std::nullopt;
  const auto [t, k, p] = *hit;
  int wn = 0;
  winding_add<T>(p, v.size(), [&, k = k](std::size_t i) { return detail::drop(v[i], k); }, wn);
  return wn != 0 ? std::optional<T>(t) : std::nullopt;
}

// polygon/edge-function: Newell's plane, then the edge functions of the
// dominant-axis projection, all ≥ 0 or all ≤ 0 (closed half planes; convex
// polygons only).
template <class T>
inline std::optional<T> polygon_edge_function(const Ray<T>& r, const Polygon<T>& v) {
  const auto hit = detail::newell_plane_point(r, v);
  if (!hit) return std::nullopt;
  const auto [t, k, p] = *hit;
  const bool in = edge_function_inside<T>(p, v.size(), [&, k = k](std::size_t i) { return detail::drop(v[i], k); });
  return in ? std::optional<T>(t) : std::nullopt;
}

// ---------------------------------------------------------------- triangles

namespace detail {

// Möller & Trumbore (1997): e1 = v1 − v0, e2 = v2 − v0, p = d × e2,
// det = e1·p; u, v barycentric by Cramer's rule, t = e2·q / det. `reject`
// decides which determinants count as parallel.
template <class T, class Reject>
inline std::optional<T> moller_trumbore(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2, Reject reject) {
  const Vec3<T> e1 = v1 - v0, e2 = v2 - v0;
  const Vec3<T> p = cross(r.d, e2);
  const T det = dot(e1, p);
  if (reject(det)) return std::nullopt;
  const T inv = T(1) / det;
  const Vec3<T> s = r.o - v0;
  const T u = dot(s, p) * inv;
  if (u < T(0) || u > T(1)) return std::nullopt;
  const Vec3<T> q = cross(s, e1);
  const T w = dot(r.d, q) * inv;
  if (w < T(0) || u + w > T(1)) return std::nullopt;
  const T t = dot(e2, q) * inv;
  if (!(t >= T(0))) return std::nullopt;
  return t;
}

}  // namespace detail

// triangle/moller-trumbore: with no epsilon, only det = 0 rejected. Not
// watertight: the barycentric tests of two triangles sharing an edge round
// independently, so a ray through the edge can miss both (a crack) or hit
// both.
template <class T>
inline std::optional<T> triangle_moller_trumbore(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2) {
  return detail::moller_trumbore(r, v0, v1, v2, [](T det) { return det == T(0); });
}

// triangle/moller-trumbore-eps: as commonly written, |det| < ε = 1e-6 (the
// paper's EPSILON 0.000001, absolute) taken as parallel: small or thin
// triangles are missed altogether.
template <class T>
inline std::optional<T> triangle_moller_trumbore_eps(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2) {
  return detail::moller_trumbore(r, v0, v1, v2, [](T det) { return std::fabs(det) < T(0.000001); });
}

// The wider type the watertight test falls back to when an edge function
// is exactly 0 (the paper: float → double). long double has none wider.
template <class T> struct wider { using type = long double; };
template <> struct wider<float> { using type = double; };

// triangle/watertight: Woop, Benthin, Wald, "Watertight ray/triangle
// intersection", JCGT 2(1), 2013. Translate to the origin, permute so that
// the largest |d| component is z, shear so that the ray is the z axis, then
// 2D edge functions U, V, W; an edge function that is exactly 0 is
// recomputed in the wider type, so that a shared edge is classified the
// same way from both sides. Edges are inclusive: no cracks, but a ray
// through a shared edge can hit both triangles.
template <class T>
inline std::optional<T> triangle_watertight(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2) {
  const T dv[3] = {r.d.x, r.d.y, r.d.z};
  // kz: the dimension where |d| is largest; kx, ky the others, swapped to
  // keep the winding when d[kz] < 0.
  int kz = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(dv[k]) > std::fabs(dv[kz])) kz = k;
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (dv[kz] < T(0)) std::swap(kx, ky);
  const T Sx = dv[kx] / dv[kz], Sy = dv[ky] / dv[kz], Sz = T(1) / dv[kz];
  auto comp = [](Vec3<T> a, int k) { return k == 0 ? a.x : k == 1 ? a.y : a.z; };
  const Vec3<T> A = v0 - r.o, B = v1 - r.o, C = v2 - r.o;
  const T Ax = comp(A, kx) - Sx * comp(A, kz), Ay = comp(A, ky) - Sy * comp(A, kz);
  const T Bx = comp(B, kx) - Sx * comp(B, kz), By = comp(B, ky) - Sy * comp(B, kz);
  const T Cx = comp(C, kx) - Sx * comp(C, kz), Cy = comp(C, ky) - Sy * comp(C, kz);
  T U = Cx * By - Cy * Bx, V = Ax * Cy - Ay * Cx, W = Bx * Ay - By * Ax;
  if (U == T(0) || V == T(0) || W == T(0)) {
    using D = typename wider<T>::type;
    U = static_cast<T>(static_cast<D>(Cx) * By - static_cast<D>(Cy) * Bx);
    V = static_cast<T>(static_cast<D>(Ax) * Cy - static_cast<D>(Ay) * Cx);
    W = static_cast<T>(static_cast<D>(Bx) * Ay - static_cast<D>(By) * Ax);
  }
  if ((U < T(0) || V < T(0) || W < T(0)) && (U > T(0) || V > T(0) || W > T(0))) return std::nullopt;
  const T det = U + V + W;
  if (det == T(0)) return std::nullopt;
  const T Az = Sz * comp(A, kz), Bz = Sz * comp(B, kz), Cz = Sz * comp(C, kz);
  const T tn = U * Az + V * Bz + W * Cz;
  if ((det > T(0) && tn < T(0)) || (det < T(0) && tn > T(0))) return std::nullopt;
  return tn / det;
}

// triangle/plucker: the Plücker side products of the ray with the three
// edges, all ≥ 0 or all ≤ 0 (inclusive), then t from the plane. The side
// products of a shared edge are computed from the same two vertices in
// opposite orders, so they are exact negatives: consistent across the edge
// whenever the rounding of (o × d) is shared.
template <class T>
inline std::optional<T> triangle_plucker(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2) {
  const Vec3<T> m = cross(r.o, r.d);  // the ray's moment
  auto side = [&](Vec3<T> a, Vec3<T> b) { return dot(r.d, cross(a, b)) + dot(m, b - a); };
  const T s0 = side(v0, v1), s1 = side(v1, v2), s2 = side(v2, v0);
  if ((s0 < T(0) || s1 < T(0) || s2 < T(0)) && (s0 > T(0) || s1 > T(0) || s2 > T(0))) return std::nullopt;
  if (s0 == T(0) && s1 == T(0) && s2 == T(0)) return std::nullopt;  // in the plane
  return detail::plane_t(r, cross(v1 - v0, v2 - v0), v0);
}

}  // namespace graze::fp
