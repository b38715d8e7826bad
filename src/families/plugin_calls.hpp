// src/families/plugin_calls.hpp — what the families' plugin adapters share
// (include/graze/plugin.h): dispatch on the routine's type, the case's
// doubles rounded to it, and the ABI's return values as an Answer.
#pragma once

#include <string>
#include <vector>

#include "graze/plugin.h"
#include "src/families/adapters.hpp"
#include "src/routines.hpp"

namespace graze::plugin_abi {

// The ABI's scalar type as graze's (checked by the loader: one of the three).
inline Scalar scalar_of(graze_scalar s) {
  return s == GRAZE_F32 ? Scalar::f32 : s == GRAZE_F64 ? Scalar::f64 : Scalar::f80;
}

template <class F>
auto with_type(graze_scalar s, F&& f) {
  return adapt::with_type(scalar_of(s), std::forward<F>(f));
}

// The doubles rounded to T (to nearest, as the built-in routines see them).
template <class T>
std::vector<T> as(const std::vector<double>& v) {
  std::vector<T> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<T>(v[i]);
  return out;
}

inline Answer outside_range() {
  Answer a;
  a.outside_range = true;
  return a;
}

inline Answer bad_return(int k) {
  Answer a;
  a.fault = "return:" + std::to_string(k);
  return a;
}

// 1: a hit at t; 0: a miss; GRAZE_NOT_APPLICABLE; GRAZE_OUTSIDE_RANGE.
template <class T>
Answer ray_result(int k, T t) {
  Answer a;
  if (k == GRAZE_HIT) {
    a.hit = true;
    a.t = t;
  } else if (k == GRAZE_NOT_APPLICABLE) {
    a.applicable = false;
  } else if (k == GRAZE_OUTSIDE_RANGE) {
    a.outside_range = true;
  } else if (k != GRAZE_MISS) {
    return bad_return(k);
  }
  return a;
}

// A polyhedron's or a box's return (GRAZE_MISS, GRAZE_HIT entering at t0 and
// leaving at t1, GRAZE_INSIDE leaving at t1, GRAZE_NOT_APPLICABLE,
// GRAZE_OUTSIDE_RANGE) as an Answer.
template <class T>
Answer interval_result(int k, T t0, T t1) {
  if (k == GRAZE_NOT_APPLICABLE) return adapt::not_applicable();
  if (k == GRAZE_OUTSIDE_RANGE) return outside_range();
  if (k != GRAZE_MISS && k != GRAZE_HIT && k != GRAZE_INSIDE) return bad_return(k);
  Answer a;
  a.hit = k != GRAZE_MISS;
  a.inside = k == GRAZE_INSIDE;
  if (a.hit) {
    a.t = t0;
    a.t1 = t1;
  }
  return a;
}

// The case as a plugin routine of type `type` sees it: the family's own
// numbers (Family::plugin_encode), then, under a transform strategy, the
// strategy's view in their place — the model-space ray, or the object
// carried into world space (src/families/strategies.cpp). The ABI's reals
// are doubles, which hold f32 and f64 values exactly: an f80 routine has
// no view to be given (false), nor one whose object has another shape than
// the view's (a sphere's centre and radius cannot take a world quadric).
inline bool encode_seen(const Family& f, Scalar type, const Case& c, PluginCase& p) {
  if (!f.plugin_encode(c, p)) return false;
  if (!c.view) return true;
  if (type == Scalar::f80) return false;
  const TypedView& v = *c.view;
  constexpr std::size_t kRay = 6;
  if (v.has_ray)
    for (int k = 0; k < 3; ++k) p.reals[k] = static_cast<double>(v.o[k]), p.reals[3 + k] = static_cast<double>(v.d[k]);
  auto place = [&](std::size_t n, auto&& at) {
    if (p.reals.size() != kRay + n) return false;
    for (std::size_t i = 0; i < n; ++i) p.reals[kRay + i] = static_cast<double>(at(i));
    return true;
  };
  if (!v.points.empty()) return place(3 * v.points.size(), [&](std::size_t i) { return v.points[i / 3][i % 3]; });
  if (!v.planes.empty()) return place(4 * v.planes.size(), [&](std::size_t i) { return v.planes[i / 4][i % 4]; });
  if (v.has_quadric) return place(v.quadric.size(), [&](std::size_t i) { return v.quadric[i]; });
  return true;
}

// The function of a routine, as the family's signature.
template <class Fn>
Fn function_of(const graze_routine& r) {
  return reinterpret_cast<Fn>(r.function);
}

// The ABI shape int f(const T o[3], const T d[3], const T object[], T* t):
// the reals are o, d and the object's numbers (quadric, plane).
inline Answer call_ray_object(const graze_routine& r, const PluginCase& in) {
  return with_type(r.type, [&]<class T>() {
    const auto v = as<T>(in.reals);
    T t = 0;
    const int k = function_of<int (*)(const T*, const T*, const T*, T*)>(r)(v.data(), v.data() + 3, v.data() + 6, &t);
    return ray_result(k, t);
  });
}

}  // namespace graze::plugin_abi
