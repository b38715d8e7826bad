// float/plane.hpp — a ray against the plane n·x + d = 0, in floating point.
//
// Every routine returns t ≥ 0 of the hit, or nothing. Names match the
// registry: plane_textbook here is plane/textbook/<type>. The plane's failure
// regions are the near-parallel ray (D = n·u small: t huge and its error
// large; a tolerance on D turns those into false misses), the far plane or
// far origin (N = n·o + d cancels), and the ray spawned on the plane it
// leaves (t ≈ 0: shadow acne, or a false miss under a fixed t tolerance).
#pragma once

#include <cmath>
#include <optional>

#include "float/kernels.hpp"
#include "float/vec.hpp"

namespace graze::fp {

template <class T>
struct Plane {
  Vec3<T> n;
  T d;
};

// The textbook form: D = n·u, N = n·o + d, t = −N / D; D = 0 is parallel.
template <class T>
inline std::optional<T> plane_textbook(const Ray<T>& r, const Plane<T>& p) {
  const T D = dot(p.n, r.d);
  if (D == T(0)) return std::nullopt;
  const T t = -(dot(p.n, r.o) + p.d) / D;
  if (!(t >= T(0))) return std::nullopt;
  return t;
}

// As commonly written: |D| < ε (1e-6 for float, 1e-9 otherwise, an
// absolute threshold) taken as parallel. Misses steep-enough rays against a
// small n, or a tiny u.
template <class T>
inline std::optional<T> plane_epsilon(const Ray<T>& r, const Plane<T>& p) {
  const T eps = sizeof(T) == sizeof(float) ? T(1e-6) : T(1e-9);
  const T D = dot(p.n, r.d);
  using std::fabs;
  if (fabs(D) < eps) return std::nullopt;
  const T t = -(dot(p.n, r.o) + p.d) / D;
  if (!(t >= T(0))) return std::nullopt;
  return t;
}

// A secondary-ray habit: hits below t = 1e-4 rejected, against shadow acne.
// A false miss for every plane within 1e-4 ray lengths of the origin.
template <class T>
inline std::optional<T> plane_t_epsilon(const Ray<T>& r, const Plane<T>& p) {
  const auto t = plane_textbook(r, p);
  if (t && *t < T(1e-4)) return std::nullopt;
  return t;
}

// N and D with compensated dot products (Ogita, Rump and Oishi's Dot2,
// products split exactly by FMA): as if computed in twice the precision,
// then rounded; t = −N / D.
template <class T>
inline T dot2(T a0, T b0, T a1, T b1, T a2, T b2, T c = T(0)) {
  using std::fma;
  auto two_sum = [](T a, T b, T& err) {
    const T s = a + b, bb = s - a;
    err = (a - (s - bb)) + (b - bb);
    return s;
  };
  T p = a0 * b0, e = fma(a0, b0, -p), q, err;
  q = a1 * b1;
  e += fma(a1, b1, -q);
  p = two_sum(p, q, err);
  e += err;
  q = a2 * b2;
  e += fma(a2, b2, -q);
  p = two_sum(p, q, err);
  e += err;
  p = two_sum(p, c, err);
  e += err;
  return p + e;
}
template <class T>
inline std::optional<T> plane_compensated(const Ray<T>& r, const Plane<T>& p) {
  const T D = dot2(p.n.x, r.d.x, p.n.y, r.d.y, p.n.z, r.d.z);
  if (D == T(0)) return std::nullopt;
  const T N = dot2(p.n.x, r.o.x, p.n.y, r.o.y, p.n.z, r.o.z, p.d);
  const T t = -N / D;
  if (!(t >= T(0))) return std::nullopt;
  return t;
}

}  // namespace graze::fp
