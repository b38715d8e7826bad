// src/families/quadric.cpp — the quadric family, whole: a ray o + t d against
// the general quadric A x² + B xy + C xz + D y² + E yz + F z² + G x + H y +
// J z + K = 0; the first t ≥ 0.
//
//   case      {"kind":"quadric","ray":{"o":[..],"d":[..]},"coef":[A,B,C,D,E,F,G,H,J,K]}
//   oracle    exact::quadric (exact/quadric.cpp)
//   routines  float/quadric.hpp
//   judgement a first hit; the other real root nearer is a wrong root;
//             tangent and on-surface are boundary
//   generators gen/generators_quadric.cpp
#include "src/families/quadric.hpp"

#include "float/quadric.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/ray_family.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/ray_quadric.hpp"
#include "src/judgement.hpp"

namespace graze {

exact::QuadricInput quadric_input(const QuadricCase& c) {
  exact::QuadricInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  for (int i = 0; i < 10; ++i) in.coef[i] = c.coef[i];
  return in;
}

namespace {

using nlohmann::json;

template <class T> fp::Quadric<T> quadric(const QuadricCase& q) {
  fp::Quadric<T> out;
  for (int i = 0; i < 10; ++i) out.coef[i] = static_cast<T>(q.coef[i]);
  return out;
}

// The case's fields, once (src/case_fields.hpp).
struct QuadricFields {
  template <class V, class C> static void visit(V& v, C& q) {
    v.ray(q.ray);
    v.numbers("coef", q.coef);
  }
  static std::string checks(const QuadricCase& q) {
    for (double x : q.coef)
      if (x != 0) return {};
    return "field \"coef\": every coefficient is zero (not a surface)";
  }
};

class QuadricFamily final : public FieldFamily<QuadricCase, QuadricFields, RayFamily> {
 public:
  std::string_view name() const override { return "quadric"; }
  bool has_inside() const override { return true; }
  // The origin inside: between the two crossings of the ray's quadratic.
  bool origin_inside(const ExactAnswer& e) const override { return between_roots(e); }
  std::string grazing_axis() const override { return "|grazing|: |discriminant| / max(b^2, |4ac|) of the ray's quadratic"; }

  Ray* ray(Case& c) const override { return &c.as<QuadricCase>().ray; }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    auto in = quadric_input(c.as<QuadricCase>());
    set_transform(in, c, formats);
    return ray_quadric::answer(exact::quadric(in, formats, m));
  }

  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>& p,
                                                        const Answer&) const override {
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      auto q = quadric<T>(c.as<QuadricCase>());
      if (c.view) apply_view(q, *c.view);
      return as_ld(fp::quadric_gradient(q.coef, as_typed<T>(p)));
    });
  }
  bool world_strategy() const override { return true; }
  std::shared_ptr<const TypedView> world_view(const Case& c, Scalar t) const override {
    return adapt::with_type(t, [&]<class T>() { return world_quadric_view(c, quadric<T>(c.as<QuadricCase>()).coef); });
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, auto fn) {
      add_ray<QuadricCase>(out, variant, summary, []<class T>(const QuadricCase& x) { return quadric<T>(x); }, fn);
    };
    add("textbook", "expand a, b, c; Δ = b² − 4ac; (−b ± √Δ)/2a",
        [](const auto& r, const auto& q) { return fp::quadric_textbook(r, q); });
    add("stable", "expand a, b, c; naive Δ; stable roots q/a, c/q",
        [](const auto& r, const auto& q) { return fp::quadric_stable(r, q); });
    add("fma", "expand a, b, c; Kahan's FMA discriminant; stable roots",
        [](const auto& r, const auto& q) { return fp::quadric_fma(r, q); });
    add("half-b", "b/2 formed directly; (b/2)² − ac; (−b/2 ∓ √)/a",
        [](const auto& r, const auto& q) { return fp::quadric_half_b(r, q); });
  }

  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer&) const override {
    return exact::quadric_intermediates(quadric_input(c.as<QuadricCase>()));
  }
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar t, const ExactAnswer&) const override {
    const auto& q = c.as<QuadricCase>();
    return adapt::with_type(t, [&]<class T>() {
      std::vector<FloatQuantity> out;
      const auto k = fp::quadric_coefficients(adapt::ray<T>(q.ray), quadric<T>(q));
      ray_quadric::abc(out, k.a, k.b, k.c);
      return out;
    });
  }

  // int f(const T o[3], const T d[3], const T coef[10], T* t)
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& q = c.as<QuadricCase>();
    p.reals = {q.ray.o[0], q.ray.o[1], q.ray.o[2], q.ray.d[0], q.ray.d[1], q.ray.d[2]};
    p.reals.insert(p.reals.end(), q.coef.begin(), q.coef.end());
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::call_ray_object(r, in);
  }


};

}  // namespace

const Family& QuadricCase::family() {
  static const QuadricFamily f;
  return f;
}

}  // namespace graze
