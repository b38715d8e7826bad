// src/families/ray_family.hpp — what a family whose routines answer a first
// hit t ≥ 0 (sphere, quadric, plane, polygon, mesh) has in common: classify's
// t, the judgement (boundary, then the first hit), the plugin answer's
// shape, and registering fn(ray, object) for the three types.
#pragma once

#include <string>
#include <vector>

#include "src/case.hpp"
#include "src/families/adapters.hpp"
#include "src/judgement.hpp"

namespace graze {

// The oracle's result R (with verdict, has_t, t, cancellation_bits and
// grazing) in the common terms, the whole of it kept in `detail`.
template <class R> ExactAnswer first_hit_answer(R&& r, std::string verdict, bool boundary) {
  ExactAnswer e;
  e.verdict = std::move(verdict);
  e.boundary = boundary;
  e.has_t = r.has_t;
  e.t = r.t;
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  e.normal = r.normal;
  e.detail = std::forward<R>(r);
  return e;
}

// The transform's pointer and path for an oracle input (exact::kWorldPath
// in formats asks for the world path).
template <class In> void set_transform(In& in, const Case& c, unsigned formats) {
  in.transform = c.transform ? &*c.transform : nullptr;
  in.space = (formats & exact::kWorldPath) ? exact::Space::world : exact::Space::model;
}

// classify's "normal": the exact world unit normal at t in f64, or null.
inline void classify_normal(const ExactAnswer& e, nlohmann::json& j) {
  j["normal"] = e.normal.has_normal
                    ? nlohmann::json::array({hex(e.normal.n[0].f64), hex(e.normal.n[1].f64), hex(e.normal.n[2].f64)})
                    : nlohmann::json(nullptr);
}

class RayFamily : public Family {
 public:
  bool transformable() const override { return true; }
  void classify(const ExactAnswer& e, nlohmann::json& j) const override {
    j["t"] = e.has_t ? nlohmann::json(hex(e.t.f64)) : nlohmann::json(nullptr);
    classify_normal(e, j);
  }
  Outcome judge(const Routine& r, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (auto o = settled_before_comparing(a, ex)) return *o;
    return judge_first_hit(r.type, a, ex);
  }
  int plugin_shape() const override { return static_cast<int>(Shape::ray); }

 protected:
  // fn(ray, object) → optional t, registered for f32, f64 and f80; the
  // object is object_of.template operator()<T>(the case's struct S).
  template <class S, class ObjectOf, class Fn>
  void add_ray(std::vector<Routine>& out, const std::string& variant, const std::string& summary, ObjectOf object_of,
               Fn fn) const {
    each_type([&]<class T>() {
      out.push_back(make_routine<T>(*this, variant, Shape::ray, summary, [object_of, fn](const Case& c) {
        const S& s = c.as<S>();
        return adapt::ray_answer<T>(fn(adapt::ray<T>(s.ray), object_of.template operator()<T>(s)));
      }));
    });
  }
};

}  // namespace graze
