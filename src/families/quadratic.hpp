// src/families/quadratic.hpp — the quadratic family (the bare quadratic a x² + b x + c): its case struct.
// Everything else of the family is in src/families/quadratic.cpp.
#pragma once

#include <array>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct QuadraticCase {
  std::array<double, 3> coef{};  // a b c of a x² + b x + c
  static const Family& family();
};

}  // namespace graze
