// float/kernels.hpp — small arithmetic kernels shared by the float routines.
//
// Each kernel is a few lines and names its source. All are templates on the
// scalar type T (float, double, long double, or a user type with std::fma,
// std::sqrt, std::copysign found by ADL or in std).
#pragma once

#include <cmath>
#include <optional>
#include <utility>

namespace graze::fp {

// Kahan's difference of products a*b - c*d with one FMA for the error of c*d
// (Kahan, "On the cost of floating-point computation without extra-precise
// arithmetic", 2004; pbrt-v4 DifferenceOfProducts). Error ≤ 1.5 ulp of the
// result, unlike the naive a*b - c*d, whose relative error is unbounded when
// a*b ≈ c*d.
template <class T>
inline T difference_of_products(T a, T b, T c, T d) {
  using std::fma;
  T cd = c * d;
  T err = fma(-c, d, cd);   // exact: cd - c*d
  T dop = fma(a, b, -cd);   // a*b - cd, one rounding
  return dop + err;
}

// 1 or -1 by the sign bit of x (so -0 gives -1): what "sign(b)" means in the
// stable root q = -(b + sign(b) sqrt(Δ)) / 2.
template <class T>
inline T sign_of(T x) {
  using std::copysign;
  return copysign(T(1), x);
}

// The two values, smaller first.
template <class T>
inline std::pair<T, T> ordered(T x, T y) {
  return x <= y ? std::pair<T, T>{x, y} : std::pair<T, T>{y, x};
}

// The first of the two roots t0 ≤ t1 with t ≥ 0 (the ray is closed at its
// origin), or nothing.
template <class T>
inline std::optional<T> first_nonnegative(T t0, T t1) {
  auto [lo, hi] = ordered(t0, t1);
  if (lo >= T(0)) return lo;
  if (hi >= T(0)) return hi;
  return std::nullopt;
}

}  // namespace graze::fp
