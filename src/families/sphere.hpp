// src/families/sphere.hpp — the sphere family (a ray and a sphere): its case struct.
// Everything else of the family is in src/families/sphere.cpp.
#pragma once

#include <array>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct SphereCase {
  Ray ray;
  Vec3d center{};
  double radius = 0;
  static const Family& family();
};

// The oracle's plain-struct input.
exact::SphereInput sphere_input(const SphereCase& c);

}  // namespace graze
