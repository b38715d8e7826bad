// src/families/polygon.hpp — the polygon family (a ray and a planar polygon): its case struct.
// Everything else of the family is in src/families/polygon.cpp.
#pragma once

#include <array>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct PolygonCase {
  Ray ray;
  std::vector<Vec3d> vertices;
  static const Family& family();
};

// The oracle's plain-struct input (pointing into c).
exact::PolygonInput polygon_input(const PolygonCase& c);

}  // namespace graze
