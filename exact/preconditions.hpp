// exact/preconditions.hpp — the oracle's entry points check the contract's
// preconditions (docs/reference.md, "Contract: cases") the same way: a violation throws
// exact::BadInput naming the field. (The case reader checks them first, so
// that a bad line is an error and never reaches the oracle.)
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "exact/oracle.hpp"

namespace graze::exact::pre {

inline void finite(double x, const char* field) {
  if (!std::isfinite(x)) throw BadInput(std::string("field \"") + field + "\": not finite (NaN or infinity)");
}
inline void finite3(const double* v, const char* field) {
  for (int i = 0; i < 3; ++i) finite(v[i], field);
}
inline void ray(const double o[3], const double d[3]) {
  finite3(o, "ray.o");
  finite3(d, "ray.d");
  if (d[0] == 0 && d[1] == 0 && d[2] == 0) throw BadInput("field \"ray.d\": the direction is zero");
}

}  // namespace graze::exact::pre
