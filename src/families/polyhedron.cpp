// src/families/polyhedron.cpp — the polyhedron family, whole: a ray o + t d
// against the convex polyhedron ∩ {a x + b y + c z + d ≤ 0}: miss, hit at t0
// (leaving at t1), or inside (leaving at t1).
//
//   case      {"kind":"polyhedron","ray":{..},"halfspaces":[[a,b,c,d],...]}
//   oracle    exact::polyhedron (exact/polyhedron.cpp)
//   routines  float/polyhedron.hpp (the lecture's clipping and its variants;
//             slabs, for boxes only)
//   judgement the interval: hit or inside, then the worse of t0 and t1;
//             entering taken for inside (or the reverse) is a wrong root;
//             a touch, a ray in a face plane or an origin-only meeting is
//             boundary
//   generators gen/generators_polyhedron.cpp
#include "src/families/polyhedron.hpp"

#include "float/polyhedron.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/ray_family.hpp"
#include "src/judgement.hpp"

namespace graze {

exact::PolyhedronInput polyhedron_input(const PolyhedronCase& c) {
  exact::PolyhedronInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  in.halfspaces = c.halfspaces.data();
  in.count = static_cast<int>(c.halfspaces.size());
  return in;
}

namespace {

using nlohmann::json;

template <class T> std::vector<fp::Halfspace<T>> halfspaces(const PolyhedronCase& p) {
  std::vector<fp::Halfspace<T>> hs;
  hs.reserve(p.halfspaces.size());
  for (const auto& h : p.halfspaces)
    hs.push_back({static_cast<T>(h[0]), static_cast<T>(h[1]), static_cast<T>(h[2]), static_cast<T>(h[3])});
  return hs;
}
// As a routine sees them: a strategy's world halfspaces when set.
template <class T> std::vector<fp::Halfspace<T>> halfspaces(const Case& c, const PolyhedronCase& p) {
  if (!c.view || c.view->planes.empty()) return halfspaces<T>(p);
  std::vector<fp::Halfspace<T>> hs;
  for (const auto& h : c.view->planes)
    hs.push_back({static_cast<T>(h[0]), static_cast<T>(h[1]), static_cast<T>(h[2]), static_cast<T>(h[3])});
  return hs;
}

template <class T>
Answer interval_answer(const std::optional<fp::PolyAnswer<T>>& p) {
  return p ? graze::interval_answer(*p) : adapt::not_applicable();
}

bool inside(const exact::PolyhedronResult& r) {
  return r.verdict == exact::PolyVerdict::inside || r.verdict == exact::PolyVerdict::inside_unbounded;
}

// A routine that answers the first surface point only (GRAZE_FIRST_SURFACE):
// t against t0 from outside, t1 from inside (an inside origin on the
// boundary going in: 0 or t1); a miss where the ray meets no surface
// (outside and missing, or inside an unbounded polyhedron it never leaves).
Outcome judge_first_surface(Scalar s, const Answer& a, const exact::PolyhedronResult& p, bool in, bool either) {
  Outcome o;
  o.cls = Outcome::strict;
  const bool meets = in ? p.has_t1 : p.has_t0;
  if (!meets) {
    o.false_hit = a.hit;
    return o;
  }
  if (!a.hit) {
    o.false_miss = true;
    return o;
  }
  o.has_error = true;
  o.routine_t = a.t;
  o.exact_t = rounded_in(in ? p.t1 : p.t0, s);
  o.err = error_of(s, a.t, o.exact_t);
  if (either && error_of(s, a.t, 0.0L).ulps < o.err.ulps) {
    o.exact_t = 0;
    o.err = error_of(s, a.t, 0.0L);
  }
  return o;
}

}  // namespace

ExactAnswer interval_exact_answer(exact::PolyhedronResult r) {
  ExactAnswer e;
  e.verdict = std::string(exact::to_string(r.verdict));
  e.boundary = r.boundary;
  e.has_t = r.has_t0;
  e.t = r.t0;
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  e.normal = r.normal;
  if (r.has_t0 && r.t0_exact) {
    e.has_surface = true, e.surface_t = r.t0, e.surface_exact = r.t0_exact;
  } else if (r.verdict == exact::PolyVerdict::inside && r.t1_exact) {  // leaving through t1
    e.has_surface = true, e.surface_t = r.t1, e.surface_exact = r.t1_exact;
  }
  e.detail = std::move(r);
  return e;
}

Outcome judge_interval(const Routine& r, const Answer& a, const ExactAnswer& ex) {
  if (auto o = settled_before_comparing(a, ex)) return *o;
  const auto& p = ex.as<exact::PolyhedronResult>();
  const Scalar s = r.type;
  const bool in = inside(p);
  // An origin on the boundary going in: inside and hit at 0 are both right.
  const bool either = in && p.origin_on_boundary;
  if (r.first_surface) return judge_first_surface(s, a, p, in, either);
  Outcome o;
  o.cls = Outcome::strict;
  if (!ex.has_t && !in) {
    o.false_hit = a.hit;
    return o;
  }
  if (!a.hit) {
    o.false_miss = true;
    return o;
  }
  if (a.inside != in && !either) {
    o.wrong_root = true;  // entering taken for inside, or the reverse
    return o;
  }
  // The worse of t0 (hits) and t1.
  o.has_error = true;
  o.exact_t = rounded_in(p.t1, s);
  o.routine_t = a.t1;
  o.err = error_of(s, a.t1, o.exact_t);
  if (!in && !a.inside) {
    const long double e0 = rounded_in(ex.t, s);
    const Error err0 = error_of(s, a.t, e0);
    if (err0.ulps >= o.err.ulps) {
      o.err = err0;
      o.exact_t = e0;
      o.routine_t = a.t;
    }
  }
  return o;
}

void classify_interval(const ExactAnswer& e, nlohmann::json& j) {
  classify_normal(e, j);
  const auto& p = e.as<exact::PolyhedronResult>();
  // The contract's t: t0 for hit and touch, t1 for inside.
  j["t"] = p.has_t0 ? json(hex(p.t0.f64)) : p.has_t1 ? json(hex(p.t1.f64)) : json(nullptr);
  j["t1"] = p.has_t1 ? json(hex(p.t1.f64)) : json(nullptr);
  if (!p.enter.empty()) {
    j["enter"] = p.enter;
    j["enter_on"] = std::string(exact::to_string(p.enter_on));
  }
  if (!p.leave.empty()) {
    j["leave"] = p.leave;
    j["leave_on"] = std::string(exact::to_string(p.leave_on));
  }
  if (p.in_face_plane) j["in_face_plane"] = true;
  if (p.origin_on_boundary) j["origin_on_boundary"] = true;
}

namespace {

// The case's fields, once (src/case_fields.hpp).
struct PolyhedronFields {
  template <class V, class C> static void visit(V& v, C& p) {
    v.ray(p.ray);
    v.rows("halfspaces", p.halfspaces);
  }
  static std::string checks(const PolyhedronCase& p) {
    if (p.halfspaces.empty()) return "field \"halfspaces\": a polyhedron needs at least one halfspace";
    for (const auto& h : p.halfspaces)
      if (h[0] == 0 && h[1] == 0 && h[2] == 0) return "field \"halfspaces\": a halfspace has a zero normal";
    return {};
  }
};

class PolyhedronFamily final : public FieldFamily<PolyhedronCase, PolyhedronFields, Family> {
 public:
  std::string_view name() const override { return "polyhedron"; }
  bool has_inside() const override { return true; }
  bool origin_inside(const ExactAnswer& e) const override {
    return e.verdict == "inside" || e.verdict == "inside-unbounded";
  }
  std::string grazing_axis() const override { return "|grazing|: |T0 - T1| / max(|T0|, |T1|), the gap between entry and exit"; }

  Ray* ray(Case& c) const override { return &c.as<PolyhedronCase>().ray; }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    auto in = polyhedron_input(c.as<PolyhedronCase>());
    set_transform(in, c, formats);
    return interval_exact_answer(exact::polyhedron(in, formats, m));
  }
  bool transformable() const override { return true; }
  void classify(const ExactAnswer& e, json& j) const override { classify_interval(e, j); }
  void describe_exact(const ExactAnswer& e, json& j) const override {
    const auto& p = e.as<exact::PolyhedronResult>();
    if (p.has_t1) j["t1"] = hex(p.t1.f64);
  }

  // The normal of the halfspace through which the ray enters last (the
  // largest t of those with n·d < 0), as T computes it.
  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>&,
                                                        const Answer&) const override {
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      const auto hs = halfspaces<T>(c, c.as<PolyhedronCase>());
      const fp::Ray<T> r = adapt::ray<T>(c, c.as<PolyhedronCase>().ray);
      std::optional<std::array<long double, 3>> best;
      T best_t = 0;
      for (const auto& h : hs) {
        const fp::Vec3<T> n{h[0], h[1], h[2]};
        const T D = fp::dot(n, r.d);
        if (!(D < 0)) continue;
        const T ti = -(fp::dot(n, r.o) + h[3]) / D;
        if (!best || ti > best_t) best = as_ld(n), best_t = ti;
      }
      return best;
    });
  }
  bool world_strategy() const override { return true; }
  std::shared_ptr<const TypedView> world_view(const Case& c, Scalar t) const override {
    return adapt::with_type(t, [&]<class T>() {
      auto v = std::make_shared<TypedView>();
      const auto Minv = typed_inverse<T>(c);
      for (const auto& h : halfspaces<T>(c.as<PolyhedronCase>())) {
        const auto w = fp::world_plane<T>(h, Minv);
        v->planes.push_back({w[0], w[1], w[2], w[3]});
      }
      return std::shared_ptr<const TypedView>(v);
    });
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(*this, variant, Shape::interval, summary, [fn](const Case& c) {
          const auto& p = c.as<PolyhedronCase>();
          return interval_answer<T>(fn(adapt::ray<T>(c, p.ray), halfspaces<T>(c, p)));
        }));
      });
    };
    add("lecture", "clip [0, ∞) by each halfspace: H·u > 0 trims t1, < 0 trims t0, = 0 tests the origin",
        [](const auto& r, const auto& h) { return fp::polyhedron_lecture(r, h); });
    add("lecture-as-printed", "the lecture as printed: H·u < 0 also trims t1 (a typo; known bad)",
        [](const auto& r, const auto& h) { return fp::polyhedron_lecture_as_printed(r, h); });
    add("tolerance", "as lecture, |H·u| < ε (1e-6 f32, 1e-9 f64/f80) taken as parallel",
        [](const auto& r, const auto& h) { return fp::polyhedron_tolerance(r, h); });
    add("division-free", "bounds as fractions compared by cross-multiplication (Haines, GG II)",
        [](const auto& r, const auto& h) { return fp::polyhedron_division_free(r, h); });
    add("slabs", "Kay–Kajiya slabs with 1/u = ±inf, std::min/max (boxes only; 0·inf = NaN in face planes)",
        [](const auto& r, const auto& h) { return fp::polyhedron_slabs(r, h); });
    add("slabs-robust", "slabs with u_i = 0 tested on the origin and NaN-free ordering (boxes only)",
        [](const auto& r, const auto& h) { return fp::polyhedron_slabs_robust(r, h); });
  }
  Outcome judge(const Routine& r, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    return judge_interval(r, a, ex);
  }

  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer&) const override {
    return exact::polyhedron_intermediates(polyhedron_input(c.as<PolyhedronCase>()));
  }
  // N = H·o and D = H·u per halfspace, and the bound t* = −N/D.
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar t, const ExactAnswer&) const override {
    const auto& p = c.as<PolyhedronCase>();
    return adapt::with_type(t, [&]<class T>() {
      std::vector<FloatQuantity> out;
      const auto r = adapt::ray<T>(p.ray);
      const auto hs = halfspaces<T>(p);
      for (std::size_t i = 0; i < hs.size(); ++i) {
        const T N = fp::detail::plane_num(hs[i], r), D = fp::detail::plane_den(hs[i], r);
        std::string k = "[";
        k.append(std::to_string(i)).append("]");
        out.push_back({"N" + k + " = H.o", N});
        out.push_back({"D" + k + " = H.u", D});
        if (D != T(0)) out.push_back({"t*" + k, -N / D});
      }
      return out;
    });
  }

  // int f(const T o[3], const T d[3], const T* halfspaces, int count, T* t0, T* t1)
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& pc = c.as<PolyhedronCase>();
    p.reals = {pc.ray.o[0], pc.ray.o[1], pc.ray.o[2], pc.ray.d[0], pc.ray.d[1], pc.ray.d[2]};
    for (const auto& h : pc.halfspaces) p.reals.insert(p.reals.end(), h.begin(), h.end());
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      T t0 = 0, t1 = 0;
      const auto f = plugin_abi::function_of<int (*)(const T*, const T*, const T*, int, T*, T*)>(r);
      const int k = f(v.data(), v.data() + 3, v.data() + 6, static_cast<int>((v.size() - 6) / 4), &t0, &t1);
      return plugin_abi::interval_result(k, t0, t1);
    });
  }
  int plugin_shape() const override { return static_cast<int>(Shape::interval); }


};

}  // namespace

const Family& PolyhedronCase::family() {
  static const PolyhedronFamily f;
  return f;
}

}  // namespace graze
