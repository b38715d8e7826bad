// src/families/triangles.hpp — the triangle routines, listed once: the
// polygon family registers each as polygon/<variant> (3-vertex polygons
// only), the mesh family as mesh/<variant> (every triangle, closest hit).
#pragma once

#include "float/glm_adapters.hpp"
#include "float/polygon.hpp"

namespace graze::triangles {

// add(variant, summary, fn) with fn(ray, v0, v1, v2) → optional t, generic in T.
template <class Add>
void each_routine(Add&& add) {
  add("moller-trumbore", "Möller–Trumbore, only det = 0 rejected",
      [](const auto& r, auto a, auto b, auto c) { return fp::triangle_moller_trumbore(r, a, b, c); });
  add("moller-trumbore-eps", "Möller–Trumbore with |det| < 1e-6 rejected, as commonly written",
      [](const auto& r, auto a, auto b, auto c) { return fp::triangle_moller_trumbore_eps(r, a, b, c); });
  add("watertight", "Woop–Benthin–Wald (JCGT 2013): shear, edge functions, wider fallback at 0",
      [](const auto& r, auto a, auto b, auto c) { return fp::triangle_watertight(r, a, b, c); });
  add("plucker", "Plücker side products of the ray and the edges, then the plane",
      [](const auto& r, auto a, auto b, auto c) { return fp::triangle_plucker(r, a, b, c); });
  add("glm-ray", "GLM 0.9.9.8 glm::intersectRayTriangle as is (hits behind the origin kept)",
      [](const auto& r, auto a, auto b, auto c) { return fp::triangle_glm_ray(r, a, b, c); });
  add("glm-line", "GLM 0.9.9.8 glm::intersectLineTriangle, t ≥ 0 kept (its det is a float)",
      [](const auto& r, auto a, auto b, auto c) { return fp::triangle_glm_line(r, a, b, c); });
}

}  // namespace graze::triangles
