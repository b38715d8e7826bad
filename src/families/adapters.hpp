// src/families/adapters.hpp — what the families' adapters share: a case's
// doubles rounded to a routine's type T, a routine's optional t as an Answer,
// and dispatch on a Scalar.
#pragma once

#include <optional>

#include "float/vec.hpp"
#include "src/family.hpp"
#include "src/routines.hpp"

namespace graze::adapt {

// The case's inputs rounded to T (a conversion from double: to nearest).
template <class T> fp::Vec3<T> vec(const Vec3d& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}
template <class T> fp::Ray<T> ray(const Ray& r) { return {vec<T>(r.o), vec<T>(r.d)}; }
template <class T> std::vector<fp::Vec3<T>> points(const std::vector<Vec3d>& vs) {
  std::vector<fp::Vec3<T>> p;
  p.reserve(vs.size());
  for (const auto& v : vs) p.push_back(vec<T>(v));
  return p;
}
// The ray and points a routine runs on: a strategy's view (in T already)
// when the case carries one, else the case's own rounded to T.
template <class T> fp::Ray<T> ray(const Case& c, const Ray& own) {
  if (!c.view || !c.view->has_ray) return ray<T>(own);
  const auto& v = *c.view;
  return {{static_cast<T>(v.o[0]), static_cast<T>(v.o[1]), static_cast<T>(v.o[2])},
          {static_cast<T>(v.d[0]), static_cast<T>(v.d[1]), static_cast<T>(v.d[2])}};
}
template <class T, class Own> std::vector<fp::Vec3<T>> points(const Case& c, const Own& own) {
  if (!c.view || c.view->points.empty()) return points<T>(own);
  std::vector<fp::Vec3<T>> p;
  p.reserve(c.view->points.size());
  for (const auto& v : c.view->points) p.push_back({static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])});
  return p;
}

template <class T>
Answer ray_answer(std::optional<T> t) {
  Answer a;
  if (t) {
    a.hit = true;
    a.t = *t;
  }
  return a;
}

inline Answer not_applicable() {
  Answer a;
  a.applicable = false;
  return a;
}

// f.template operator()<T>() for the T of s.
template <class F>
auto with_type(Scalar s, F&& f) {
  switch (s) {
    case Scalar::f32: return f.template operator()<float>();
    case Scalar::f64: return f.template operator()<double>();
    case Scalar::f80: break;
  }
  return f.template operator()<long double>();
}

}  // namespace graze::adapt
