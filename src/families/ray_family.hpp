// src/families/ray_family.hpp — what a family whose routines answer a first
// hit t ≥ 0 (sphere, quadric, plane, polygon, mesh) has in common: classify's
// t, the judgement (boundary, then the first hit), the plugin answer's
// shape, and registering fn(ray, object) for the three types.
#pragma once

#include <string>
#include <vector>

#include "float/plane.hpp"
#include "float/transform.hpp"
#include "float/quadric.hpp"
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
  if constexpr (requires { r.cancellation_capped; }) e.cancellation_capped = r.cancellation_capped;
  e.grazing = r.grazing;
  e.normal = r.normal;
  if (r.has_t && r.t_exact) {
    e.has_surface = true;
    e.surface_t = r.t;
    e.surface_exact = r.t_exact;
  }
  e.detail = std::forward<R>(r);
  return e;
}

// The transform's pointer and path for an oracle input (exact::kWorldPath
// in formats asks for the world path).
template <class In> void set_transform(In& in, const Case& c, unsigned formats) {
  in.transform = c.transform ? &*c.transform : nullptr;
  in.space = (formats & exact::kWorldPath) ? exact::Space::world : exact::Space::model;
}

// A strategy's world object in place of the family's own (plane, quadric);
// other objects have none.
template <class O> void apply_view(O&, const TypedView&) {}
template <class T> void apply_view(fp::Plane<T>& p, const TypedView& v) {
  if (v.planes.empty()) return;
  const auto& h = v.planes[0];
  p = {{static_cast<T>(h[0]), static_cast<T>(h[1]), static_cast<T>(h[2])}, static_cast<T>(h[3])};
}
template <class T> void apply_view(fp::Quadric<T>& q, const TypedView& v) {
  if (!v.has_quadric) return;
  for (int i = 0; i < 10; ++i) q.coef[i] = static_cast<T>(v.quadric[i]);
}

// A normal or point in T as the strategies carry it, and back.
template <class T> std::array<long double, 3> as_ld(fp::Vec3<T> v) { return {v.x, v.y, v.z}; }
template <class T> fp::Vec3<T> as_typed(const std::array<long double, 3>& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}
// The case's transform as T sees it, and its inverse computed in T.
template <class T> fp::Affine<T> typed_inverse(const Case& c) { return fp::inverse(fp::affine<T>(c.transform->m)); }

// The @world strategy's views: a family's vertices mapped by M in T, and a
// quadric's coefficients carried to world space in T.
template <class Own> std::shared_ptr<const TypedView> world_points(const Case& c, const Own& vertices, Scalar t) {
  return adapt::with_type(t, [&]<class T>() {
    auto v = std::make_shared<TypedView>();
    const auto M = fp::affine<T>(c.transform->m);
    for (const auto& p : adapt::points<T>(vertices)) v->points.push_back(as_ld(fp::apply(M, p)));
    return std::shared_ptr<const TypedView>(v);
  });
}
template <class T> std::shared_ptr<const TypedView> world_quadric_view(const Case& c, const std::array<T, 10>& model) {
  auto v = std::make_shared<TypedView>();
  const auto w = fp::world_quadric(model, typed_inverse<T>(c));
  v->has_quadric = true;
  for (int i = 0; i < 10; ++i) v->quadric[i] = w[i];
  return v;
}
// A face normal from vertices as T sees them, turned where they are the
// world view's under a mirroring M (its winding is then reversed).
template <class T> std::array<long double, 3> face_normal_of(const Case& c, fp::Vec3<T> n) {
  if (c.view && !c.view->points.empty() && c.view->det_sign < 0) n = T(-1) * n;
  return as_ld(n);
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
        auto object = object_of.template operator()<T>(s);
        if (c.view) apply_view(object, *c.view);
        return adapt::ray_answer<T>(fn(adapt::ray<T>(c, s.ray), object));
      }));
    });
  }
};

}  // namespace graze
