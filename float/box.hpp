// float/box.hpp — ray against an axis-aligned box [lo, hi], the test a BVH
// runs at every node. Each routine answers the box family's contract (as a
// polyhedron's): miss; hit at t0 > 0, leaving at t1; inside (the origin in
// the closed box), leaving at t1. Each names its source and where it fails
// in its comment; registry: box_slab_naive here is box/slab-naive/<type>.
//
// The failure regions they share: a zero direction component makes 1/d
// infinite, and an origin exactly in that slab's plane makes (lo − o)·(1/d)
// = 0·∞ = NaN, which comparisons then drop or keep depending on the order of
// their operands; and the rounded slab distances can put t0 just past t1 on
// a ray through an edge or a corner (t0 = t1 exactly), which a BVH turns
// into a hole unless t1 is widened (Ize; pbrt-v4).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "float/polyhedron.hpp"
#include "float/vec.hpp"

namespace graze::fp {

// fp::Box (lo, hi) is float/polyhedron.hpp's, which reads one off six halfspaces.

namespace box_detail {

template <class T> T get(const Vec3<T>& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

// The slab interval [t0, t1] clipped to [0, ∞) as the contract's answer.
template <class T> PolyAnswer<T> answer(T t0, T t1) {
  PolyAnswer<T> a;
  if (!(t1 >= t0) || !(t1 >= T(0))) return a;  // also false for NaN: a miss
  if (t0 <= T(0)) {
    a.kind = PolyAnswer<T>::inside;
    a.t0 = T(0);
    a.t1 = t1;
  } else {
    a.kind = PolyAnswer<T>::hit;
    a.t0 = t0;
    a.t1 = t1;
  }
  return a;
}

// 2^(1 − p): one ulp of 1 in T.
template <class T> constexpr T ulp1() { return std::numeric_limits<T>::epsilon(); }
// pbrt-v4's gamma(n) = n ε / (1 − n ε), ε = 2^−p (half an ulp of 1).
template <class T> T gamma(int n) {
  const T e = std::numeric_limits<T>::epsilon() / 2;
  return (n * e) / (1 - n * e);
}

}  // namespace box_detail

// The slab test as written first: per axis t = (lo − o)/d and (hi − o)/d,
// swapped into order, the intervals intersected with std::max/std::min.
// Fails: d_i = 0 with o_i in the slab's plane gives 0/0 = NaN, and
// std::max(t0, NaN) keeps t0 but std::max(NaN, t) keeps NaN: the answer
// depends on the axis order; t1 unwidened, rays through edges lose their
// hit to rounding.
template <class T> PolyAnswer<T> box_slab_naive(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  T t0 = -std::numeric_limits<T>::infinity(), t1 = std::numeric_limits<T>::infinity();
  for (int i = 0; i < 3; ++i) {
    T a = (get(b.lo, i) - get(r.o, i)) / get(r.d, i), c = (get(b.hi, i) - get(r.o, i)) / get(r.d, i);
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return box_detail::answer(t0, t1);
}

// Kay and Kajiya (SIGGRAPH 1986) with the parallel case tested first: d_i =
// 0 is a miss unless lo_i ≤ o_i ≤ hi_i, and that slab is skipped. No NaN;
// t1 unwidened (edges and corners as naive).
template <class T> PolyAnswer<T> box_kay_kajiya(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  T t0 = -std::numeric_limits<T>::infinity(), t1 = std::numeric_limits<T>::infinity();
  for (int i = 0; i < 3; ++i) {
    const T o = get(r.o, i), d = get(r.d, i), lo = get(b.lo, i), hi = get(b.hi, i);
    if (d == T(0)) {
      if (o < lo || o > hi) return {};
      continue;
    }
    T a = (lo - o) / d, c = (hi - o) / d;
    if (a > c) std::swap(a, c);
    if (a > t0) t0 = a;
    if (c < t1) t1 = c;
    if (t0 > t1) return {};
  }
  return box_detail::answer(t0, t1);
}

// Williams, Barrus, Morley and Shirley, "An efficient and robust ray-box
// intersection algorithm" (JGT 10(1), 2005): 1/d precomputed (±∞ for a
// zero component, IEEE division), the near and far planes chosen by the
// sign of 1/d, products instead of quotients. Fails: o_i in the plane with
// d_i = 0 gives 0·∞ = NaN, and its comparisons (t > tmax) are then false:
// that slab is ignored, so a ray in a face's plane counts as inside it.
template <class T> PolyAnswer<T> box_williams(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  const Vec3<T> inv{T(1) / r.d.x, T(1) / r.d.y, T(1) / r.d.z};
  const Box<T>& bounds = b;
  auto near_far = [&](int i, T& n, T& f) {
    const T iv = get(inv, i), o = get(r.o, i);
    const bool neg = iv < T(0);
    n = ((neg ? get(bounds.hi, i) : get(bounds.lo, i)) - o) * iv;
    f = ((neg ? get(bounds.lo, i) : get(bounds.hi, i)) - o) * iv;
  };
  T tmin, tmax, tymin, tymax, tzmin, tzmax;
  near_far(0, tmin, tmax);
  near_far(1, tymin, tymax);
  if (tmin > tymax || tymin > tmax) return {};
  if (tymin > tmin) tmin = tymin;
  if (tymax < tmax) tmax = tymax;
  near_far(2, tzmin, tzmax);
  if (tmin > tzmax || tzmin > tmax) return {};
  if (tzmin > tmin) tmin = tzmin;
  if (tzmax < tmax) tmax = tzmax;
  return box_detail::answer(tmin, tmax);
}

// Tavian Barnes, "Fast, branchless ray/bounding box intersections" (2011):
// t = (lo − o)·(1/d), (hi − o)·(1/d), tmin = max(tmin, min(t1, t2)), tmax =
// min(tmax, max(t1, t2)) with std::min/std::max. Fails: 0·∞ = NaN when o_i
// is in a slab plane with d_i = 0; std::min(t1, NaN) keeps t1, so whether
// the NaN is dropped depends on which slab distance it is.
template <class T> PolyAnswer<T> box_barnes(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  T tmin = -std::numeric_limits<T>::infinity(), tmax = std::numeric_limits<T>::infinity();
  for (int i = 0; i < 3; ++i) {
    const T inv = T(1) / get(r.d, i);
    const T t1 = (get(b.lo, i) - get(r.o, i)) * inv, t2 = (get(b.hi, i) - get(r.o, i)) * inv;
    tmin = std::max(tmin, std::min(t1, t2));
    tmax = std::min(tmax, std::max(t1, t2));
  }
  return box_detail::answer(tmin, tmax);
}

// Barnes's NaN-safe form (2022, "Fast, Branchless Ray/Bounding Box
// Intersections, Part 3"): tmin = min(max(t1, tmin), max(t2, tmin)), tmax =
// max(min(t1, tmax), min(t2, tmax)) with max(a, b) = a > b ? a : b, so a NaN
// slab distance is always the dropped operand: a ray in a face's plane
// counts as inside that slab (the boundary is in the box).
template <class T> PolyAnswer<T> box_barnes_nan_safe(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  auto mx = [](T a, T c) { return a > c ? a : c; };
  auto mn = [](T a, T c) { return a < c ? a : c; };
  T tmin = -std::numeric_limits<T>::infinity(), tmax = std::numeric_limits<T>::infinity();
  for (int i = 0; i < 3; ++i) {
    const T inv = T(1) / get(r.d, i);
    const T t1 = (get(b.lo, i) - get(r.o, i)) * inv, t2 = (get(b.hi, i) - get(r.o, i)) * inv;
    tmin = mn(mx(t1, tmin), mx(t2, tmin));
    tmax = mx(mn(t1, tmax), mn(t2, tmax));
  }
  return box_detail::answer(tmin, tmax);
}

// pbrt-v4 Bounds3::IntersectP (util/vecmath.h): per axis 1/d, tNear and
// tFar, swapped into order, tFar *= 1 + 2 γ(3) (the slab distances' error
// bound, so that a ray through an edge keeps its hit), then t0 = tNear > t0
// ? tNear : t0 and t1 = tFar < t1 ? tFar : t1 (a NaN distance keeps t0 and
// t1). Conservative by construction: may report a hit a hair outside.
template <class T> PolyAnswer<T> box_pbrt(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  T t0 = 0, t1 = std::numeric_limits<T>::infinity();
  const T widen = 1 + 2 * box_detail::gamma<T>(3);
  // pbrt starts from t0 = 0: an origin inside answers t0 = 0, as the contract's inside.
  for (int i = 0; i < 3; ++i) {
    const T inv = T(1) / get(r.d, i);
    T tNear = (get(b.lo, i) - get(r.o, i)) * inv, tFar = (get(b.hi, i) - get(r.o, i)) * inv;
    if (tNear > tFar) std::swap(tNear, tFar);
    tFar *= widen;
    t0 = tNear > t0 ? tNear : t0;
    t1 = tFar < t1 ? tFar : t1;
    if (t0 > t1) return {};
  }
  PolyAnswer<T> a;
  a.kind = t0 > T(0) ? PolyAnswer<T>::hit : PolyAnswer<T>::inside;
  a.t0 = t0;
  a.t1 = t1;
  return a;
}

// Ize, "Robust BVH Ray Traversal" (JCGT 2(2), 2013): the naive slab test
// with tmax multiplied by 1 + k ulps of 1 before the intervals are
// compared; he finds 1 ulp closes most holes and 2 close all.
template <class T> PolyAnswer<T> box_ize(const Ray<T>& r, const Box<T>& b, int ulps) {
  using box_detail::get;
  const T widen = 1 + ulps * box_detail::ulp1<T>();
  T t0 = -std::numeric_limits<T>::infinity(), t1 = std::numeric_limits<T>::infinity();
  for (int i = 0; i < 3; ++i) {
    const T inv = T(1) / get(r.d, i);
    T a = (get(b.lo, i) - get(r.o, i)) * inv, c = (get(b.hi, i) - get(r.o, i)) * inv;
    if (a > c) std::swap(a, c);
    c *= widen;
    t0 = a > t0 ? a : t0;
    t1 = c < t1 ? c : t1;
  }
  return box_detail::answer(t0, t1);
}

// Majercik, Crassin, Shirley and McGuire, "A Ray-Box Intersection Algorithm
// and Efficient Dynamic Voxel Rendering" (JCGT 7(3), 2018), its slab test:
// t0 = (lo − o)·(1/d), t1 = (hi − o)·(1/d) as vectors, tmin = min(t0, t1),
// tmax = max(t0, t1) per component (std::min/max: the NaN behaviour of
// Barnes's first form), hit when max(tmin) ≤ min(tmax).
template <class T> PolyAnswer<T> box_majercik(const Ray<T>& r, const Box<T>& b) {
  using box_detail::get;
  T lo_t = -std::numeric_limits<T>::infinity(), hi_t = std::numeric_limits<T>::infinity();
  std::array<T, 3> mn{}, mx{};
  for (int i = 0; i < 3; ++i) {
    const T inv = T(1) / get(r.d, i);
    const T a = (get(b.lo, i) - get(r.o, i)) * inv, c = (get(b.hi, i) - get(r.o, i)) * inv;
    mn[i] = std::min(a, c);
    mx[i] = std::max(a, c);
  }
  lo_t = std::max(std::max(mn[0], mn[1]), mn[2]);
  hi_t = std::min(std::min(mx[0], mx[1]), mx[2]);
  return box_detail::answer(lo_t, hi_t);
}

// The box as six halfspaces, for the polyhedron family's routines.
template <class T> std::vector<Halfspace<T>> box_halfspaces(const Box<T>& b) {
  return {{T(-1), T(0), T(0), b.lo.x}, {T(1), T(0), T(0), -b.hi.x}, {T(0), T(-1), T(0), b.lo.y},
          {T(0), T(1), T(0), -b.hi.y}, {T(0), T(0), T(-1), b.lo.z}, {T(0), T(0), T(1), -b.hi.z}};
}

}  // namespace graze::fp
