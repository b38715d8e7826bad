// float/polyhedron.hpp — ray against a convex polyhedron (an intersection of
// closed halfspaces a x + b y + c z + d ≤ 0), in floating point.
//
// Every routine answers miss, hit (enters at t0 > 0, leaves at t1, which may
// be +inf), or inside (the origin is inside; leaves at t1, +inf when the
// polyhedron is unbounded that way), as PolyAnswer<T>. Names match the
// registry: polyhedron_lecture here is polyhedron/lecture/<type>.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "float/vec.hpp"

namespace graze::fp {

template <class T>
using Halfspace = std::array<T, 4>;  // a, b, c, d

template <class T>
struct PolyAnswer {
  enum Kind { miss, hit, inside } kind = miss;
  T t0 = T(0), t1 = T(0);
};

namespace detail {

// Along the ray, a x + b y + c z + d = num + t den.
template <class T>
inline T plane_num(const Halfspace<T>& h, const Ray<T>& r) {
  return h[0] * r.o.x + h[1] * r.o.y + h[2] * r.o.z + h[3];
}
template <class T>
inline T plane_den(const Halfspace<T>& h, const Ray<T>& r) {
  return h[0] * r.d.x + h[1] * r.d.y + h[2] * r.d.z;
}

// The classification shared by the clipping routines: [t0, t1] ∩ [0, ∞),
// with t0 raised above 0 only by an entering plane.
template <class T>
inline PolyAnswer<T> classify_interval(bool empty, T t0, T t1) {
  PolyAnswer<T> a;
  if (empty || !(t0 <= t1)) return a;  // also catches NaN
  a.kind = t0 > T(0) ? PolyAnswer<T>::hit : PolyAnswer<T>::inside;
  a.t0 = t0;
  a.t1 = t1;
  return a;
}

}  // namespace detail

// The lecture's clipping loop, shared by the variants that differ only in
// when a halfspace counts as parallel and in how t* trims [t0, t1]:
// [t0, t1] = [0, ∞); for each halfspace, num + t den ≤ 0 along the ray;
// a parallel one tests the origin (num > 0: empty); otherwise
// t* = −num/den trims the interval.
template <class T, class Parallel, class Trim>
inline PolyAnswer<T> clip(const Ray<T>& r, const std::vector<Halfspace<T>>& hs, Parallel parallel, Trim trim) {
  T t0 = T(0), t1 = std::numeric_limits<T>::infinity();
  for (const auto& h : hs) {
    const T num = detail::plane_num(h, r), den = detail::plane_den(h, r);
    if (parallel(den)) {
      if (num > T(0)) return {};
      continue;
    }
    trim(den, -num / den, t0, t1);
    if (t0 > t1) return {};
  }
  return detail::classify_interval(false, t0, t1);
}

// polyhedron/lecture: the lecture's clipping as it is meant: H·u > 0 trims
// the high end, t1 = min(t1, t*); H·u < 0 the low end, t0 = max(t0, t*);
// H·u = 0 tests the origin. Known to fail: H·u ≈ 0 (t* huge, and on the
// wrong side when H·u rounds to the wrong sign), rays through edges and
// vertices, origins on a face (H·P rounding either way).
template <class T>
inline PolyAnswer<T> polyhedron_lecture(const Ray<T>& r, const std::vector<Halfspace<T>>& hs) {
  return clip(r, hs, [](T den) { return den == T(0); },
              [](T den, T t, T& t0, T& t1) {
                if (den > T(0)) t1 = std::min(t1, t);
                else t0 = std::max(t0, t);
              });
}

// polyhedron/lecture-as-printed: the lecture's text as printed, whose
// H·u < 0 case trims to [t0, min(t1, t*)] — a typo kept on purpose as a
// known-bad routine, so that the fuzzers show they catch an algorithmic bug.
template <class T>
inline PolyAnswer<T> polyhedron_lecture_as_printed(const Ray<T>& r, const std::vector<Halfspace<T>>& hs) {
  return clip(r, hs, [](T den) { return den == T(0); },
              [](T, T t, T&, T& t1) { t1 = std::min(t1, t); });  // both cases, as printed
}

// The tolerance used by polyhedron/tolerance: the constants most often
// seen in published code, 1e-6 for float and 1e-9 for double (and f80).
template <class T> constexpr T parallel_epsilon() { return T(1e-9); }
template <> constexpr float parallel_epsilon<float>() { return 1e-6f; }

// polyhedron/tolerance: as lecture, but |H·u| < ε (absolute) is taken as
// parallel, as commonly written. Known to fail: any ray at an angle below ε
// to a face plane is classified by its origin alone; ε is absolute, so it
// means different angles for differently scaled planes.
template <class T>
inline PolyAnswer<T> polyhedron_tolerance(const Ray<T>& r, const std::vector<Halfspace<T>>& hs) {
  return clip(r, hs, [](T den) { return std::fabs(den) < parallel_epsilon<T>(); },
              [](T den, T t, T& t0, T& t1) {
                if (den > T(0)) t1 = std::min(t1, t);
                else t0 = std::max(t0, t);
              });
}

// polyhedron/division-free: in the style of Haines' ray/convex polyhedron
// test (Graphics Gems II): the bounds are kept as fractions n/d with d > 0
// and compared by cross-multiplied products, one division per bound at the
// end. The products round differently from the quotients; huge or tiny
// coefficients overflow or underflow the products.
template <class T>
inline PolyAnswer<T> polyhedron_division_free(const Ray<T>& r, const std::vector<Halfspace<T>>& hs) {
  T n0 = T(0), d0 = T(1);  // t0 = n0/d0, d0 > 0
  T n1 = T(0), d1 = T(0);  // t1 = n1/d1, d1 = 0: +inf
  bool bounded = false;
  for (const auto& h : hs) {
    const T num = detail::plane_num(h, r), den = detail::plane_den(h, r);
    if (den == T(0)) {
      if (num > T(0)) return {};
      continue;
    }
    // t* = −num/den = tn/td with td = |den| > 0.
    const T tn = den > T(0) ? -num : num, td = std::fabs(den);
    if (den > T(0)) {
      if (!bounded || tn * d1 < n1 * td) n1 = tn, d1 = td, bounded = true;
    } else if (tn * d0 > n0 * td) {
      n0 = tn, d0 = td;
    }
    if (bounded && n0 * d1 > n1 * d0) return {};
  }
  const T t0 = n0 / d0;
  const T t1 = bounded ? n1 / d1 : std::numeric_limits<T>::infinity();
  return detail::classify_interval(false, t0, t1);
}

// An axis-aligned box read off six halfspaces ±x + d ≤ 0 (one nonzero
// normal component each, one lower and one upper per axis); nothing for any
// other polyhedron, where the slab routines do not apply.
template <class T>
struct Box {
  Vec3<T> lo, hi;
};
template <class T>
inline std::optional<Box<T>> as_box(const std::vector<Halfspace<T>>& hs) {
  if (hs.size() != 6) return std::nullopt;
  T lo[3], hi[3];
  bool has_lo[3] = {}, has_hi[3] = {};
  for (const auto& h : hs) {
    int axis = -1, nonzero = 0;
    for (int k = 0; k < 3; ++k)
      if (h[k] != T(0)) axis = k, ++nonzero;
    if (nonzero != 1) return std::nullopt;
    const T bound = -h[3] / h[axis];  // a x + d ≤ 0 ⇔ x ≤ −d/a (a > 0) or x ≥ −d/a (a < 0)
    if (h[axis] > T(0)) {
      if (has_hi[axis]) return std::nullopt;
      hi[axis] = bound, has_hi[axis] = true;
    } else {
      if (has_lo[axis]) return std::nullopt;
      lo[axis] = bound, has_lo[axis] = true;
    }
  }
  for (int k = 0; k < 3; ++k)
    if (!has_lo[k] || !has_hi[k]) return std::nullopt;
  return Box<T>{{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
}

namespace detail {
// The ray and the box as per-axis arrays, for the slab loops; nothing for a
// polyhedron that is not an axis-aligned box.
template <class T>
inline std::optional<std::array<std::array<T, 3>, 4>> slab_arrays(const Ray<T>& r,
                                                                  const std::vector<Halfspace<T>>& hs) {
  auto box = as_box(hs);
  if (!box) return std::nullopt;
  return std::array<std::array<T, 3>, 4>{{{r.o.x, r.o.y, r.o.z},
                                          {r.d.x, r.d.y, r.d.z},
                                          {box->lo.x, box->lo.y, box->lo.z},
                                          {box->hi.x, box->hi.y, box->hi.z}}};
}
}  // namespace detail

// polyhedron/slabs: Kay–Kajiya slabs as written in most BVH traversals:
// inv = 1/u (IEEE: ±inf for u = 0), per axis ta = (lo − o)·inv,
// tb = (hi − o)·inv, t0 = max(t0, min(ta, tb)), t1 = min(t1, max(ta, tb)),
// with std::min/std::max. Known to fail: a ray lying in a face plane
// (u_i = 0, o_i = lo_i or hi_i) gives 0·inf = NaN, which std::min/std::max
// pass on or drop depending on the argument order.
template <class T>
inline std::optional<PolyAnswer<T>> polyhedron_slabs(const Ray<T>& r, const std::vector<Halfspace<T>>& hs) {
  const auto b = detail::slab_arrays(r, hs);
  if (!b) return std::nullopt;
  const auto& [o, u, lo, hi] = *b;
  T t0 = T(0), t1 = std::numeric_limits<T>::infinity();
  for (int k = 0; k < 3; ++k) {
    const T inv = T(1) / u[k];
    const T ta = (lo[k] - o[k]) * inv, tb = (hi[k] - o[k]) * inv;
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return detail::classify_interval(false, t0, t1);
}

// polyhedron/slabs-robust: slabs with the parallel axes handled: u_i = 0 is
// tested on the origin (inside the slab, closed, or miss) instead of going
// through 0·inf, and the comparisons are ordered so that no NaN can arise
// (Williams et al., "An efficient and robust ray-box intersection
// algorithm", JGT 2005, handle the signs; this also handles the zeros).
template <class T>
inline std::optional<PolyAnswer<T>> polyhedron_slabs_robust(const Ray<T>& r,
                                                            const std::vector<Halfspace<T>>& hs) {
  const auto b = detail::slab_arrays(r, hs);
  if (!b) return std::nullopt;
  const auto& [o, u, lo, hi] = *b;
  T t0 = T(0), t1 = std::numeric_limits<T>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (u[k] == T(0)) {
      if (o[k] < lo[k] || o[k] > hi[k]) return PolyAnswer<T>{};
      continue;
    }
    const T inv = T(1) / u[k];
    T ta = (lo[k] - o[k]) * inv, tb = (hi[k] - o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  return detail::classify_interval(false, t0, t1);
}

}  // namespace graze::fp
