// num/vec3.hpp — the small vector arithmetic on std::array<T, 3> written
// once, for every T that has + − × (double and long double, GMP integers,
// exact dyadics): the generators, the oracle's integer stages and bounds,
// the judge and the plugin adapters share it. Each operation is evaluated
// in the written order (x, then y, then z; left to right), so that a double
// result is the same bits wherever it is used. The routines under test keep
// their own vector type (float/vec.hpp): their arithmetic is the subject.
#pragma once

#include <array>

namespace graze::num {

template <class T>
std::array<T, 3> add3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class T>
std::array<T, 3> sub3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class T>
std::array<T, 3> scale3(const T& s, const std::array<T, 3>& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
template <class T>
T dot3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
std::array<T, 3> cross3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace graze::num
