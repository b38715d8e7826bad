// float/vec.hpp — the minimal 3-vector the float routines are written on.
#pragma once

#include <cmath>

namespace graze::fp {

template <class T>
struct Vec3 {
  T x, y, z;
};

template <class T> inline Vec3<T> operator+(Vec3<T> a, Vec3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> inline Vec3<T> operator-(Vec3<T> a, Vec3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T> inline Vec3<T> operator*(T s, Vec3<T> a) { return {s * a.x, s * a.y, s * a.z}; }
// Evaluated left to right, no FMA: (a.x b.x + a.y b.y) + a.z b.z.
template <class T> inline T dot(Vec3<T> a, Vec3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> inline T length(Vec3<T> a) { using std::sqrt; return sqrt(dot(a, a)); }
template <class T> inline Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class T>
struct Ray {
  Vec3<T> o, d;  // o + t d, t ≥ 0; d need not be unit
};

}  // namespace graze::fp
