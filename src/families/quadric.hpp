// src/families/quadric.hpp — the quadric family (a ray and a general quadric): its case struct.
// Everything else of the family is in src/families/quadric.cpp.
#pragma once

#include <array>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct QuadricCase {
  Ray ray;
  std::array<double, 10> coef{};  // A B C D E F G H J K: A x² + B xy + C xz + D y² + E yz + F z² + G x + H y + J z + K
  static const Family& family();
};

// The oracle's plain-struct input.
exact::QuadricInput quadric_input(const QuadricCase& c);

}  // namespace graze
