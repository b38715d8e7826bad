// src/families/polyhedron.hpp — the polyhedron family (a ray and a convex polyhedron (an intersection of halfspaces)): its case struct.
// Everything else of the family is in src/families/polyhedron.cpp.
#pragma once

#include <array>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct PolyhedronCase {
  Ray ray;
  std::vector<std::array<double, 4>> halfspaces;  // a b c d: a x + b y + c z + d ≤ 0
  static const Family& family();
};

// The oracle's plain-struct input (pointing into c).
exact::PolyhedronInput polyhedron_input(const PolyhedronCase& c);

}  // namespace graze
