// src/hexfloat.cpp — hex-float text of values.
#include <cmath>
#include <cstdio>
#include <string>

#include "src/case.hpp"

namespace graze {

std::string hex(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

std::string hex(float x) { return hex(static_cast<double>(x)); }

// long double in the same normal form as double's %a: "0x1.xxxp+e", by
// shifting the 64-bit significand so that the leading hex digit is 1.
std::string hex(long double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0) return std::signbit(x) ? "-0x0p+0" : "0x0p+0";
  int e = 0;
  long double m = std::frexp(std::fabs(x), &e);  // [0.5, 1)
  unsigned long long M = static_cast<unsigned long long>(std::ldexp(m, 64));  // bit 63 set
  // x = M 2^(e-64) = 1.f × 2^(e-1), f = the low 63 bits, written as 16 hex
  // digits of (f << 1), trailing zeros removed.
  unsigned long long f = M << 1;
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx", f);
  std::string frac(digits);
  while (!frac.empty() && frac.back() == '0') frac.pop_back();
  std::string s = std::signbit(x) ? "-0x1" : "0x1";
  if (!frac.empty()) s += "." + frac;
  s += 'p';
  if (e - 1 >= 0) s += '+';
  s += std::to_string(e - 1);
  return s;
}

}  // namespace graze
