// float/quadric.hpp — ray against quadric and sphere, in floating point.
//
// Every routine returns the first t ≥ 0 where o + t d meets the surface, or
// nothing. They are templates on T and run on the case's inputs rounded to T.
// Names match the registry: sphere_geometric here is sphere/geometric/<type>.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "float/kernels.hpp"
#include "float/quadratic.hpp"
#include "float/vec.hpp"

namespace graze::fp {

template <class T>
struct Sphere {
  Vec3<T> center;
  T radius;
};

// A x² + B xy + C xz + D y² + E yz + F z² + G x + H y + J z + K = 0
// (C is the xz term), the order of the case format.
template <class T>
struct Quadric {
  std::array<T, 10> coef;  // A B C D E F G H J K
};

// The first root t ≥ 0 of a solver's roots.
template <class T>
inline std::optional<T> first_nonnegative(const Roots<T>& r) {
  if (r.count == 0) return std::nullopt;
  if (r.count == 1) return r.root[0] >= T(0) ? std::optional<T>(r.root[0]) : std::nullopt;
  return first_nonnegative(r.root[0], r.root[1]);
}

// ---------------------------------------------------------------- quadric

// The ray's quadratic a t² + b t + c, expanded term by term in T (no FMA).
template <class T>
struct RayQuadratic {
  T a, b, c;
};

template <class T>
inline RayQuadratic<T> quadric_coefficients(const Ray<T>& r, const Quadric<T>& q) {
  const auto& [A, B, C, D, E, F, G, H, J, K] = q.coef;
  const T ox = r.o.x, oy = r.o.y, oz = r.o.z, dx = r.d.x, dy = r.d.y, dz = r.d.z;
  RayQuadratic<T> k;
  k.a = A * dx * dx + B * dx * dy + C * dx * dz + D * dy * dy + E * dy * dz + F * dz * dz;
  k.b = T(2) * (A * ox * dx + D * oy * dy + F * oz * dz) + B * (ox * dy + oy * dx) +
        C * (ox * dz + oz * dx) + E * (oy * dz + oz * dy) + G * dx + H * dy + J * dz;
  k.c = A * ox * ox + B * ox * oy + C * ox * oz + D * oy * oy + E * oy * oz + F * oz * oz +
        G * ox + H * oy + J * oz + K;
  return k;
}

// The ray's quadratic when a = 0 and b = 0: c = 0 means the whole ray lies
// on the surface (reported as a hit at t = 0), else no root.
template <class T>
inline std::optional<T> degenerate_ray(T c) {
  return c == T(0) ? std::optional<T>(T(0)) : std::nullopt;
}

// quadric/textbook: expand a, b, c; Δ = b² − 4ac; t = (−b ± √Δ)/2a.
// Fails where the textbook quadratic fails (float/quadratic.hpp), and where
// the expansion of c cancels (an origin near the surface).
template <class T>
inline std::optional<T> quadric_textbook(const Ray<T>& r, const Quadric<T>& q) {
  auto k = quadric_coefficients(r, q);
  if (k.a == T(0) && k.b == T(0)) return degenerate_ray(k.c);
  return first_nonnegative(quadratic_textbook(k.a, k.b, k.c));
}

// quadric/stable: the naive Δ, the stable roots q/a and c/q.
template <class T>
inline std::optional<T> quadric_stable(const Ray<T>& r, const Quadric<T>& q) {
  auto k = quadric_coefficients(r, q);
  if (k.a == T(0) && k.b == T(0)) return degenerate_ray(k.c);
  return first_nonnegative(quadratic_stable(k.a, k.b, k.c));
}

// quadric/fma: Kahan's FMA discriminant, the stable roots.
template <class T>
inline std::optional<T> quadric_fma(const Ray<T>& r, const Quadric<T>& q) {
  auto k = quadric_coefficients(r, q);
  if (k.a == T(0) && k.b == T(0)) return degenerate_ray(k.c);
  return first_nonnegative(quadratic_fma(k.a, k.b, k.c));
}

// quadric/half-b: b/2 formed directly (the 2 never multiplied in),
// Δ/4 = (b/2)² − ac, t = (−b/2 ∓ √(Δ/4))/a, as ray tracers commonly write it
// (Ray Tracing in One Weekend). Saves the factors 2 and 4, not the
// cancellations.
template <class T>
inline std::optional<T> quadric_half_b(const Ray<T>& r, const Quadric<T>& q) {
  using std::sqrt;
  const auto& [A, B, C, D, E, F, G, H, J, K] = q.coef;
  const T ox = r.o.x, oy = r.o.y, oz = r.o.z, dx = r.d.x, dy = r.d.y, dz = r.d.z;
  auto k = quadric_coefficients(r, q);
  const T hb = (A * ox * dx + D * oy * dy + F * oz * dz) +
               T(0.5) * (B * (ox * dy + oy * dx) + C * (ox * dz + oz * dx) +
                         E * (oy * dz + oz * dy) + G * dx + H * dy + J * dz);
  if (k.a == T(0)) {
    if (hb == T(0)) return degenerate_ray(k.c);
    T t = -k.c / (T(2) * hb);
    return t >= T(0) ? std::optional<T>(t) : std::nullopt;
  }
  const T disc = hb * hb - k.a * k.c;
  if (disc < T(0)) return std::nullopt;
  const T s = sqrt(disc);
  return first_nonnegative((-hb - s) / k.a, (-hb + s) / k.a);
}

// ---------------------------------------------------------------- sphere

// a = d·d, b = 2 d·f, c = f·f − r², with f = o − center.
template <class T>
inline RayQuadratic<T> sphere_coefficients(const Ray<T>& r, const Sphere<T>& s) {
  const Vec3<T> f = r.o - s.center;
  return {dot(r.d, r.d), T(2) * dot(r.d, f), dot(f, f) - s.radius * s.radius};
}

// sphere/textbook: Δ = b² − 4ac, t = (−b ± √Δ)/2a. Known to fail: far
// spheres (|f| ≫ r: b² and 4ac agree in their leading bits and Δ is
// rounding noise), grazing rays, and the near root when b² ≫ 4ac.
template <class T>
inline std::optional<T> sphere_textbook(const Ray<T>& r, const Sphere<T>& s) {
  auto k = sphere_coefficients(r, s);
  return first_nonnegative(quadratic_textbook(k.a, k.b, k.c));
}

// sphere/stable: naive Δ, stable roots q/a and c/q. Fixes the near root,
// not the far-sphere discriminant.
template <class T>
inline std::optional<T> sphere_stable(const Ray<T>& r, const Sphere<T>& s) {
  auto k = sphere_coefficients(r, s);
  return first_nonnegative(quadratic_stable(k.a, k.b, k.c));
}

// The geometric discriminant (Ray Tracing Gems ch. 7; pbrt-v4
// Sphere::BasicIntersect): v = f − (b/2a) d is the vector from the centre to
// the foot of the perpendicular, and Δ = 4a (r − |v|)(r + |v|) =
// 4a (r² − |f − (f·d̂)d̂|²): the cancellation happens between r and |v|, two
// lengths of the sphere's own size, not between b² and 4ac.
template <class T>
inline T sphere_geometric_discriminant(const Ray<T>& r, const Sphere<T>& s, const RayQuadratic<T>& k) {
  const Vec3<T> f = r.o - s.center;
  const Vec3<T> v = f - (k.b / (T(2) * k.a)) * r.d;
  const T len = length(v);
  return T(4) * k.a * (s.radius + len) * (s.radius - len);
}

// sphere/geometric: the geometric Δ, textbook roots (−b ± √Δ)/2a.
template <class T>
inline std::optional<T> sphere_geometric(const Ray<T>& r, const Sphere<T>& s) {
  auto k = sphere_coefficients(r, s);
  const T disc = sphere_geometric_discriminant(r, s, k);
  if (disc < T(0)) return std::nullopt;
  return first_nonnegative(detail::textbook_from_discriminant(k.a, k.b, disc));
}

// sphere/geometric-stable: the geometric Δ and the stable roots — pbrt-v4's
// combination (without pbrt's conservative intervals: point values here).
template <class T>
inline std::optional<T> sphere_geometric_stable(const Ray<T>& r, const Sphere<T>& s) {
  auto k = sphere_coefficients(r, s);
  const T disc = sphere_geometric_discriminant(r, s, k);
  if (disc < T(0)) return std::nullopt;
  return first_nonnegative(detail::stable_from_discriminant(k.a, k.b, k.c, disc));
}

}  // namespace graze::fp
