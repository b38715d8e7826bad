// src/families/ray_quadric.hpp — what the quadratic, sphere and quadric
// families share: the oracle's ray × quadric result in common terms, and
// replay's a, b, c and discriminant quantities in a floating-point type.
#pragma once

#include <vector>

#include "exact/oracle.hpp"
#include "float/kernels.hpp"
#include "src/family.hpp"

namespace graze::ray_quadric {

inline ExactAnswer answer(const exact::RayQuadricResult& r) {
  ExactAnswer e;
  e.verdict = std::string(exact::to_string(r.verdict));
  e.boundary = exact::is_boundary(r.verdict);
  e.has_t = r.has_t;
  e.t = r.t;
  e.root_count = r.root_count;
  e.roots[0] = r.roots[0];
  e.roots[1] = r.roots[1];
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  e.normal = r.normal;
  if (r.has_t && r.t_exact) e.has_surface = true, e.surface_t = r.t, e.surface_exact = r.t_exact;
  return e;
}

// a, b, c, b², 4ac and the discriminant naive and with an FMA, in T.
template <class T>
void abc(std::vector<FloatQuantity>& out, T a, T b, T c) {
  out.push_back({"a", a});
  out.push_back({"b", b});
  out.push_back({"c", c});
  out.push_back({"b^2", b * b});
  out.push_back({"4ac", T(4) * a * c});
  out.push_back({"discriminant", b * b - T(4) * a * c});
  out.push_back({"discriminant (fma)", fp::difference_of_products(b, b, T(4) * a, c)});
}

}  // namespace graze::ray_quadric
