// float/glm_adapters.hpp — third-party routines from GLM 0.9.9.8, adapted.
//
// The adapters do what a GLM user must do, and no more; what they do is part
// of what is measured:
//  - glm::intersectRaySphere(orig, dir, center, radius², distance) wants a
//    unit direction: the adapter passes glm::normalize(d) (d · 1/√(d·d),
//    rounded in T) and the radius squared rounded in T, and converts the
//    returned distance along the unit direction back to the ray parameter,
//    t = distance / glm::length(d). GLM compares against an absolute
//    epsilon (machine epsilon of T): hits at distance ≤ ε are reported as
//    misses, and where the near root is within ε it returns the far one.
#pragma once

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/geometric.hpp>
#include <glm/gtx/intersect.hpp>
#include <glm/vec3.hpp>
#include <optional>

#include "float/quadric.hpp"

namespace graze::fp {

template <class T>
inline glm::vec<3, T, glm::defaultp> to_glm(Vec3<T> v) {
  return glm::vec<3, T, glm::defaultp>(v.x, v.y, v.z);
}

// sphere/glm
template <class T>
inline std::optional<T> sphere_glm(const Ray<T>& r, const Sphere<T>& s) {
  const auto d = to_glm(r.d);
  const auto dir = glm::normalize(d);
  T distance = T(0);
  if (!glm::intersectRaySphere(to_glm(r.o), dir, to_glm(s.center), s.radius * s.radius, distance))
    return std::nullopt;
  return distance / glm::length(d);
}

}  // namespace graze::fp

namespace graze::fp {

// triangle/glm-ray: glm::intersectRayTriangle(orig, dir, v0, v1, v2, bary,
// distance). In 0.9.9.8 `distance` is the parameter along dir (not a unit
// distance) and is returned whatever its sign: hits behind the origin come
// back as hits with t < 0. The adapter passes that on (a routine named "Ray"
// should not need the caller to check), so they count as false hits. |det| ≤
// machine ε (absolute) is taken as parallel: small triangles are missed.
template <class T>
inline std::optional<T> triangle_glm_ray(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2) {
  glm::vec<2, T, glm::defaultp> bary;
  T distance = T(0);
  if (!glm::intersectRayTriangle(to_glm(r.o), to_glm(r.d), to_glm(v0), to_glm(v1), to_glm(v2), bary, distance))
    return std::nullopt;
  return distance;
}

// triangle/glm-line: glm::intersectLineTriangle(orig, dir, v0, v1, v2,
// position), which returns (t, u, v) in `position` for the whole line; the
// adapter keeps t ≥ 0, as a user of a line test for a ray must. In 0.9.9.8
// the determinant is stored in a `float` whatever T is, so for f64 and f80
// it is rounded to single precision (and underflows for tiny triangles).
template <class T>
inline std::optional<T> triangle_glm_line(const Ray<T>& r, Vec3<T> v0, Vec3<T> v1, Vec3<T> v2) {
  glm::vec<3, T, glm::defaultp> position;
  if (!glm::intersectLineTriangle(to_glm(r.o), to_glm(r.d), to_glm(v0), to_glm(v1), to_glm(v2), position))
    return std::nullopt;
  if (!(position.x >= T(0))) return std::nullopt;
  return position.x;
}

}  // namespace graze::fp
