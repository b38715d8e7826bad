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
