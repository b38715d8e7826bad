// src/families/implicit.hpp — the implicit family (a ray and a polynomial
// surface of degree ≤ 6, as monomials or a named shape): its case struct.
// Everything else of the family is in src/families/implicit.cpp.
#pragma once

#include <array>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct ImplicitCase {
  Ray ray;
  exact::ImplicitShape shape = exact::ImplicitShape::terms;
  std::vector<exact::ImplicitTerm> terms;  // terms
  Vec3d bound_center{};                    // terms: the ball the routines search
  double bound_radius = 0;
  Vec3d center{};   // named shapes
  int axis = 2;     // torus: 0 x, 1 y, 2 z
  double R = 0, r = 0;
  double scale = 1;           // tanglecube
  Vec3d radii{1, 1, 1};       // superellipsoid
  int exponent = 4;           // superellipsoid
  static const Family& family();
};

// The oracle's plain-struct input (pointing into c.terms).
exact::ImplicitInput implicit_input(const ImplicitCase& c);

}  // namespace graze
