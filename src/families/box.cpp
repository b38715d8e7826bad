// src/families/box.cpp — the box family, whole: a ray o + t d against the
// axis-aligned box [min, max]: miss, hit at t0 (leaving at t1), or inside
// (leaving at t1) — the polyhedron family's contract, on the box every BVH
// node is.
//
//   case      {"kind":"box","ray":{..},"min":[x,y,z],"max":[x,y,z]}
//   oracle    exact::polyhedron on the box's six halfspaces (exact: ±1
//             normals, the bounds as offsets): the slab intervals in exact
//             arithmetic, the face, edge or corner of entry and exit
//   routines  float/box.hpp (the slab tests renderers use; the lecture's
//             clipping on the six halfspaces for comparison)
//   judgement the polyhedron family's (judge_interval): hit or inside, then
//             the worse of t0 and t1; a touch (an edge, a corner, a flat box
//             crossed) is boundary
//   generators gen/generators_box.cpp
#include "src/families/box.hpp"

#include "float/box.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/polyhedron.hpp"
#include "src/judgement.hpp"

namespace graze {

std::array<std::array<double, 4>, 6> box_halfspaces(const BoxCase& c) {
  return {{{-1, 0, 0, c.lo[0]}, {1, 0, 0, -c.hi[0]}, {0, -1, 0, c.lo[1]}, {0, 1, 0, -c.hi[1]}, {0, 0, -1, c.lo[2]},
           {0, 0, 1, -c.hi[2]}}};
}

namespace {

using nlohmann::json;

// The oracle's input: the ray and the six halfspaces (hs must outlive it).
exact::PolyhedronInput box_input(const BoxCase& b, const std::array<std::array<double, 4>, 6>& hs) {
  exact::PolyhedronInput in{};
  for (int i = 0; i < 3; ++i) in.o[i] = b.ray.o[i], in.d[i] = b.ray.d[i];
  in.halfspaces = hs.data();
  in.count = 6;
  return in;
}

template <class T> fp::Box<T> box_of(const BoxCase& b) {
  return {{static_cast<T>(b.lo[0]), static_cast<T>(b.lo[1]), static_cast<T>(b.lo[2])},
          {static_cast<T>(b.hi[0]), static_cast<T>(b.hi[1]), static_cast<T>(b.hi[2])}};
}


// The case's fields, once (src/case_fields.hpp).
struct BoxFields {
  template <class V, class C> static void visit(V& v, C& b) {
    v.ray(b.ray);
    v.point("min", b.lo);
    v.point("max", b.hi);
  }
  static std::string checks(const BoxCase& b) {
    for (int k = 0; k < 3; ++k)
      if (!(b.lo[k] <= b.hi[k]))
        return "field \"max\": below \"min\" on axis " + std::string(1, "xyz"[k]) + " (a box has min <= max)";
    return {};
  }
};

class BoxFamily final : public FieldFamily<BoxCase, BoxFields, Family> {
 public:
  std::string_view name() const override { return "box"; }
  bool has_inside() const override { return true; }
  bool origin_inside(const ExactAnswer& e) const override { return e.verdict == "inside"; }
  std::string grazing_axis() const override { return "|grazing|: |T0 - T1| / max(|T0|, |T1|), the gap between entry and exit"; }
  Ray* ray(Case& c) const override { return &c.as<BoxCase>().ray; }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    const auto hs = box_halfspaces(c.as<BoxCase>());
    return interval_exact_answer(exact::polyhedron(box_input(c.as<BoxCase>(), hs), formats, m));
  }
  void classify(const ExactAnswer& e, json& j) const override { classify_interval(e, j); }
  void describe_exact(const ExactAnswer& e, json& j) const override {
    const auto& p = e.as<exact::PolyhedronResult>();
    if (p.has_t1) j["t1"] = hex(p.t1.f64);
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(*this, variant, Shape::interval, summary, [fn](const Case& c) {
          const auto& b = c.as<BoxCase>();
          return interval_answer<T>(fn(adapt::ray<T>(b.ray), box_of<T>(b)));
        }));
      });
    };
    add("slab-naive", "per axis (lo − o)/d, (hi − o)/d, ordered, std::max/std::min (0/0 = NaN in a face plane)",
        [](const auto& r, const auto& b) { return fp::box_slab_naive(r, b); });
    add("kay-kajiya", "Kay–Kajiya 1986: a zero direction component tested on the origin first, then the slabs",
        [](const auto& r, const auto& b) { return fp::box_kay_kajiya(r, b); });
    add("williams", "Williams et al. 2005: 1/d and its signs pick near and far planes (0·∞ = NaN ignored)",
        [](const auto& r, const auto& b) { return fp::box_williams(r, b); });
    add("barnes", "Barnes 2011 branchless: tmin = max(tmin, min(t1, t2)), std::min/max (NaN by operand order)",
        [](const auto& r, const auto& b) { return fp::box_barnes(r, b); });
    add("barnes-nan-safe", "Barnes 2022: min(max(t1, tmin), max(t2, tmin)): a NaN slab distance always dropped",
        [](const auto& r, const auto& b) { return fp::box_barnes_nan_safe(r, b); });
    add("pbrt", "pbrt-v4 Bounds3::IntersectP: tFar *= 1 + 2 gamma(3) (conservative)",
        [](const auto& r, const auto& b) { return fp::box_pbrt(r, b); });
    add("ize-1ulp", "Ize 2013: the slab test with tmax *= 1 + 1 ulp", [](const auto& r, const auto& b) { return fp::box_ize(r, b, 1); });
    add("ize-2ulp", "Ize 2013: the slab test with tmax *= 1 + 2 ulps", [](const auto& r, const auto& b) { return fp::box_ize(r, b, 2); });
    add("majercik", "Majercik et al. 2018: vector slabs, max(tmin) <= min(tmax) (std::min/max)",
        [](const auto& r, const auto& b) { return fp::box_majercik(r, b); });
    add("lecture", "the lecture's polyhedron clipping on the box as six halfspaces",
        [](const auto& r, const auto& b) { return fp::polyhedron_lecture(r, fp::box_halfspaces(b)); });
  }
  // A touch (entry equals exit: a ray exactly through an edge or a corner,
  // or across a flat box) is a hit the box must report: the triangle under
  // a BVH node can lie on that edge or be the flat box itself, and a miss
  // there is a hole in the picture. It is judged, not boundary (a ray in a
  // face's plane or from the boundary stays boundary).
  Outcome judge(const Routine& r, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (a.fault.empty() && a.applicable && ex.valid && ex.detail.has_value()) {
      const auto& p = ex.as<exact::PolyhedronResult>();
      if (p.verdict == exact::PolyVerdict::touch && !p.in_face_plane && !p.origin_on_boundary) {
        Outcome o;
        o.cls = Outcome::strict;
        if (!a.hit) {
          o.false_miss = true;
          return o;
        }
        o.has_error = true;
        o.exact_t = rounded_in(p.t0, r.type);
        o.routine_t = a.t;
        o.err = error_of(r.type, a.t, o.exact_t);
        return o;
      }
    }
    return judge_interval(r, a, ex);
  }

  // int f(const T o[3], const T d[3], const T lo[3], const T hi[3], T* t0, T* t1),
  // answered as a polyhedron's (include/graze/plugin.h).
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& b = c.as<BoxCase>();
    p.reals = {b.ray.o[0], b.ray.o[1], b.ray.o[2], b.ray.d[0], b.ray.d[1], b.ray.d[2],
               b.lo[0],    b.lo[1],    b.lo[2],    b.hi[0],    b.hi[1],    b.hi[2]};
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      if (v.size() != 12) return adapt::not_applicable();
      T t0 = 0, t1 = 0;
      const auto f = plugin_abi::function_of<int (*)(const T*, const T*, const T*, const T*, T*, T*)>(r);
      const int k = f(v.data(), v.data() + 3, v.data() + 6, v.data() + 9, &t0, &t1);
      return plugin_abi::interval_result(k, t0, t1);
    });
  }
  int plugin_shape() const override { return static_cast<int>(Shape::interval); }

  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer&) const override {
    const auto hs = box_halfspaces(c.as<BoxCase>());
    return exact::polyhedron_intermediates(box_input(c.as<BoxCase>(), hs));
  }
};

}  // namespace

const Family& BoxCase::family() {
  static const BoxFamily f;
  return f;
}

}  // namespace graze
