// src/families/sphere.cpp — the sphere family, whole: a ray o + t d against
// the sphere |x − center| = radius; the first t ≥ 0.
//
//   case      {"kind":"sphere","ray":{"o":[..],"d":[..]},"center":[..],"radius":r}
//   oracle    exact::sphere (exact/quadric.cpp)
//   routines  float/quadric.hpp, float/glm_adapters.hpp
//   judgement a first hit; the other real root nearer is a wrong root;
//             tangent and on-surface are boundary
//   generators gen/generators_quadric.cpp
#include "src/families/sphere.hpp"

#include "float/glm_adapters.hpp"
#include "float/quadric.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/ray_family.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/ray_quadric.hpp"
#include "src/judgement.hpp"

namespace graze {

exact::SphereInput sphere_input(const SphereCase& c) {
  exact::SphereInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
    in.center[i] = c.center[i];
  }
  in.radius = c.radius;
  return in;
}

namespace {

using nlohmann::json;

template <class T> fp::Sphere<T> sphere(const SphereCase& s) { return {adapt::vec<T>(s.center), static_cast<T>(s.radius)}; }
// The sphere as a general quadric, expanded in T: x² + y² + z² − 2c·x + |c|² − r².
template <class T> fp::Quadric<T> as_quadric(const SphereCase& s) {
  const fp::Vec3<T> c = adapt::vec<T>(s.center);
  const T r = static_cast<T>(s.radius);
  return {{T(1), T(0), T(0), T(1), T(0), T(1), T(-2) * c.x, T(-2) * c.y, T(-2) * c.z, fp::dot(c, c) - r * r}};
}

// The case's fields, once (src/case_fields.hpp).
struct SphereFields {
  template <class V, class C> static void visit(V& v, C& s) {
    v.ray(s.ray);
    v.point("center", s.center);
    v.number("radius", s.radius, fields::Rule::positive);
  }
};

class SphereFamily final : public FieldFamily<SphereCase, SphereFields, RayFamily> {
 public:
  std::string_view name() const override { return "sphere"; }
  bool has_inside() const override { return true; }
  // The origin inside: between the two crossings of the ray's quadratic.
  bool origin_inside(const ExactAnswer& e) const override { return between_roots(e); }
  std::string grazing_axis() const override { return "|grazing|: |h - r| / r, the distance h of the line from the centre, against the radius"; }

  Ray* ray(Case& c) const override { return &c.as<SphereCase>().ray; }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    auto in = sphere_input(c.as<SphereCase>());
    set_transform(in, c, formats);
    return ray_quadric::answer(exact::sphere(in, formats, m));
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, auto fn) {
      add_ray<SphereCase>(out, variant, summary, []<class T>(const SphereCase& x) { return sphere<T>(x); }, fn);
    };
    add("textbook", "a = d·d, b = 2d·f, c = f·f − r²; Δ = b² − 4ac; (−b ± √Δ)/2a",
        [](const auto& r, const auto& s) { return fp::sphere_textbook(r, s); });
    add("stable", "naive Δ; stable roots q/a, c/q", [](const auto& r, const auto& s) { return fp::sphere_stable(r, s); });
    add("geometric", "Δ = 4a(r − |v|)(r + |v|), v = f − (b/2a)d (RTG ch. 7); textbook roots",
        [](const auto& r, const auto& s) { return fp::sphere_geometric(r, s); });
    add("geometric-stable", "geometric Δ; stable roots (pbrt-v4)",
        [](const auto& r, const auto& s) { return fp::sphere_geometric_stable(r, s); });
    add("glm", "glm::intersectRaySphere on normalize(d), r²; t = distance/|d|",
        [](const auto& r, const auto& s) { return fp::sphere_glm(r, s); });
    // Routines on a sphere object cannot take the world-space quadric.
    for (auto& r : out)
      if (r.family == this) r.takes_world_object = false;
    // The sphere expanded into a general quadric in T: the form a
    // world-space intersector receives (M⁻ᵀ Q M⁻¹ under @world).
    auto add_q = [&](const std::string& variant, const std::string& summary, auto fn) {
      add_ray<SphereCase>(out, variant, summary, []<class T>(const SphereCase& x) { return as_quadric<T>(x); }, fn);
    };
    add_q("as-quadric", "the sphere expanded into quadric coefficients in T; textbook roots",
          [](const auto& r, const auto& q) { return fp::quadric_textbook(r, q); });
    add_q("as-quadric-stable", "the sphere expanded into quadric coefficients in T; stable roots",
          [](const auto& r, const auto& q) { return fp::quadric_stable(r, q); });
  }

  // The normal at p: the centre to p, or a world quadric's gradient.
  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>& p,
                                                        const Answer&) const override {
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      const fp::Vec3<T> x = as_typed<T>(p);
      if (c.view && c.view->has_quadric) {
        std::array<T, 10> k;
        for (int i = 0; i < 10; ++i) k[i] = static_cast<T>(c.view->quadric[i]);
        return as_ld(fp::quadric_gradient(k, x));
      }
      return as_ld(x - sphere<T>(c.as<SphereCase>()).center);
    });
  }
  // The sphere becomes the quadric M⁻ᵀ Q M⁻¹ (its as-quadric routines take it).
  bool world_strategy() const override { return true; }
  std::shared_ptr<const TypedView> world_view(const Case& c, Scalar t) const override {
    return adapt::with_type(t, [&]<class T>() { return world_quadric_view(c, as_quadric<T>(c.as<SphereCase>()).coef); });
  }

  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer&) const override {
    return exact::sphere_intermediates(sphere_input(c.as<SphereCase>()));
  }
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar t, const ExactAnswer&) const override {
    const auto& s = c.as<SphereCase>();
    return adapt::with_type(t, [&]<class T>() {
      std::vector<FloatQuantity> out;
      const auto r = adapt::ray<T>(s.ray);
      const auto sp = sphere<T>(s);
      const auto k = fp::sphere_coefficients(r, sp);
      ray_quadric::abc(out, k.a, k.b, k.c);
      out.push_back({"discriminant (geometric)", fp::sphere_geometric_discriminant(r, sp, k)});
      return out;
    });
  }

  // int f(const T o[3], const T d[3], const T center[3], T radius, T* t)
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& s = c.as<SphereCase>();
    p.reals = {s.ray.o[0], s.ray.o[1], s.ray.o[2], s.ray.d[0], s.ray.d[1], s.ray.d[2],
               s.center[0], s.center[1], s.center[2], s.radius};
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      T t = 0;
      const auto f = plugin_abi::function_of<int (*)(const T*, const T*, const T*, T, T*)>(r);
      const int k = f(v.data(), v.data() + 3, v.data() + 6, v[9], &t);
      return plugin_abi::ray_result(k, t);
    });
  }


  // The sphere re-centred at the origin (o − centre rounded once).
  std::vector<Case> shrink_moves(const Case& c) const override {
    Case t = c;
    auto& s = t.as<SphereCase>();
    for (int k = 0; k < 3; ++k) s.ray.o[k] -= s.center[k], s.center[k] = 0;
    return {t};
  }
};

}  // namespace

const Family& SphereCase::family() {
  static const SphereFamily f;
  return f;
}

}  // namespace graze
