// src/families/plane.hpp — the plane family (a ray and the plane
// a x + b y + c z + d = 0): its case struct. Everything else of the family is
// in src/families/plane.cpp.
#pragma once

#include <array>
#include <vector>

#include "exact/plane.hpp"
#include "src/family.hpp"

namespace graze {

struct PlaneCase {
  Ray ray;
  std::array<double, 4> plane{};  // a b c d: a x + b y + c z + d = 0
  static const Family& family();
};

// The oracle's plain-struct input.
exact::PlaneInput plane_input(const PlaneCase& c);

}  // namespace graze
