// src/families/plane.cpp — the plane family, whole: a ray o + t d against the
// plane a x + b y + c z + d = 0; the t of the hit, t ≥ 0. The smallest ray
// family, and the first one added by the README's "Adding a family".
//
//   case      {"kind":"plane","ray":{"o":[..],"d":[..]},"plane":[a,b,c,d]}
//   oracle    exact::plane (exact/plane.cpp)
//   routines  float/plane.hpp
//   judgement a first hit; an origin on the plane and a ray in the plane are
//             boundary
//   generators gen/generators_plane.cpp
#include "src/families/plane.hpp"

#include "float/plane.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/ray_family.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/judgement.hpp"

namespace graze {

exact::PlaneInput plane_input(const PlaneCase& c) {
  exact::PlaneInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  for (int i = 0; i < 4; ++i) in.plane[i] = c.plane[i];
  return in;
}

namespace {

using nlohmann::json;

template <class T> fp::Plane<T> plane_of(const PlaneCase& p) {
  return {{static_cast<T>(p.plane[0]), static_cast<T>(p.plane[1]), static_cast<T>(p.plane[2])},
          static_cast<T>(p.plane[3])};
}

// The case's fields, once (src/case_fields.hpp).
struct PlaneFields {
  template <class V, class C> static void visit(V& v, C& p) {
    v.ray(p.ray);
    v.numbers("plane", p.plane);
  }
  static std::string checks(const PlaneCase& p) {
    if (p.plane[0] == 0 && p.plane[1] == 0 && p.plane[2] == 0) return "field \"plane\": the normal (a, b, c) is zero";
    return {};
  }
};

class PlaneFamily final : public FieldFamily<PlaneCase, PlaneFields, RayFamily> {
 public:
  std::string_view name() const override { return "plane"; }
  std::string grazing_axis() const override { return "|grazing|: |sin| of the angle between the ray and the plane"; }

  Ray* ray(Case& c) const override { return &c.as<PlaneCase>().ray; }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    auto in = plane_input(c.as<PlaneCase>());
    set_transform(in, c, formats);
    exact::PlaneResult r = exact::plane(in, formats, m);
    const bool boundary = r.verdict == exact::PlaneVerdict::origin_on || r.verdict == exact::PlaneVerdict::in_plane;
    return first_hit_answer(std::move(r), std::string(exact::to_string(r.verdict)), boundary);
  }

  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>&,
                                                        const Answer&) const override {
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      auto p = plane_of<T>(c.as<PlaneCase>());
      if (c.view) apply_view(p, *c.view);
      return as_ld(p.n);
    });
  }
  bool world_strategy() const override { return true; }
  std::shared_ptr<const TypedView> world_view(const Case& c, Scalar t) const override {
    return adapt::with_type(t, [&]<class T>() {
      auto v = std::make_shared<TypedView>();
      const auto p = plane_of<T>(c.as<PlaneCase>());
      const auto w = fp::world_plane<T>({p.n.x, p.n.y, p.n.z, p.d}, typed_inverse<T>(c));
      v->planes.push_back({w[0], w[1], w[2], w[3]});
      return std::shared_ptr<const TypedView>(v);
    });
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, auto fn) {
      add_ray<PlaneCase>(out, variant, summary, []<class T>(const PlaneCase& x) { return plane_of<T>(x); }, fn);
    };
    add("textbook", "t = −(n·o + d) / n·u; n·u = 0 is parallel",
        [](const auto& r, const auto& p) { return fp::plane_textbook(r, p); });
    add("epsilon", "as textbook, |n·u| < ε (1e-6 f32, 1e-9 f64/f80) taken as parallel",
        [](const auto& r, const auto& p) { return fp::plane_epsilon(r, p); });
    add("t-epsilon", "as textbook, hits below t = 1e-4 rejected (the shadow-acne habit)",
        [](const auto& r, const auto& p) { return fp::plane_t_epsilon(r, p); });
    add("compensated", "n·o + d and n·u by compensated dot products (Ogita–Rump–Oishi Dot2, FMA)",
        [](const auto& r, const auto& p) { return fp::plane_compensated(r, p); });
  }

  // N = n·o + d, D = n·u and t, as the textbook routine forms them.
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar t, const ExactAnswer&) const override {
    const auto& pc = c.as<PlaneCase>();
    return adapt::with_type(t, [&]<class T>() {
      const auto r = adapt::ray<T>(pc.ray);
      const auto p = plane_of<T>(pc);
      const T N = fp::dot(p.n, r.o) + p.d, D = fp::dot(p.n, r.d);
      std::vector<FloatQuantity> out = {{"N = n.o + d", N}, {"D = n.u", D}};
      if (D != T(0)) out.push_back({"t = -N/D", -N / D});
      return out;
    });
  }

  // int f(const T o[3], const T d[3], const T plane[4], T* t)
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& pc = c.as<PlaneCase>();
    p.reals = {pc.ray.o[0], pc.ray.o[1], pc.ray.o[2], pc.ray.d[0], pc.ray.d[1], pc.ray.d[2],
               pc.plane[0], pc.plane[1], pc.plane[2], pc.plane[3]};
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::call_ray_object(r, in);
  }


  // Scaling the geometry by 2^k: o, u and d move, the normal stays (it is a
  // direction; d scales as a distance).
  std::vector<double*> geometry(Case& c) const override {
    auto& p = c.as<PlaneCase>();
    std::vector<double*> v;
    fields::add3(v, p.ray.o), fields::add3(v, p.ray.d);
    v.push_back(&p.plane[3]);
    return v;
  }
};

}  // namespace

const Family& PlaneCase::family() {
  static const PlaneFamily f;
  return f;
}

}  // namespace graze
