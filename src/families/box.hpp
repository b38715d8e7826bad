// src/families/box.hpp — the box family (a ray and an axis-aligned box, the
// test a BVH runs at every node): its case struct. Everything else of the
// family is in src/families/box.cpp.
#pragma once

#include <array>

#include "src/family.hpp"

namespace graze {

struct BoxCase {
  Ray ray;
  Vec3d lo{}, hi{};  // "min", "max": lo ≤ hi per axis (a flat box, lo = hi on an axis, is valid)
  static const Family& family();
};

// The box as the six halfspaces of the polyhedron family (exact: the
// normals are ±1 and the offsets the bounds themselves).
std::array<std::array<double, 4>, 6> box_halfspaces(const BoxCase& c);

}  // namespace graze
