// src/families/polygon.cpp — the polygon family, whole: a ray o + t d against
// a planar polygon (closed: its boundary belongs to it).
//
//   case      {"kind":"polygon","ray":{"o":[..],"d":[..]},"vertices":[[x,y,z],...]}
//   oracle    exact::polygon (exact/polygon.cpp): exactly planar, not
//             degenerate and simple, or invalid with the reason
//   routines  float/polygon.hpp, float/glm_adapters.hpp; the triangle
//             routines (src/families/triangles.hpp) on 3-vertex polygons
//   judgement a first hit; edge, vertex and in-plane are boundary; a routine
//             for convex polygons only has no verdict on others
//   generators gen/generators_polygon.cpp
#include "src/families/polygon.hpp"

#include "float/polygon.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/ray_family.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/triangles.hpp"
#include "src/judgement.hpp"

namespace graze {

exact::PolygonInput polygon_input(const PolygonCase& c) {
  exact::PolygonInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  in.vertices = c.vertices.data();
  in.count = static_cast<int>(c.vertices.size());
  return in;
}

namespace {

using nlohmann::json;

constexpr int kConvexOnly = 1;  // Routine::param: correct for convex polygons only

// The case's fields, once (src/case_fields.hpp). The vertices are fixed
// under search: moved one at a time they leave their plane.
struct PolygonFields {
  template <class V, class C> static void visit(V& v, C& p) {
    v.ray(p.ray);
    v.rows("vertices", p.vertices, fields::Search::fixed);
  }
  static std::string checks(const PolygonCase& p) {
    if (p.vertices.size() < 3) return "field \"vertices\": a polygon needs at least 3 vertices";
    return {};
  }
};

class PolygonFamily final : public FieldFamily<PolygonCase, PolygonFields, RayFamily> {
 public:
  std::string_view name() const override { return "polygon"; }
  std::string grazing_axis() const override { return "|grazing|: the distance of the plane point from the boundary / the longest edge"; }

  Ray* ray(Case& c) const override { return &c.as<PolygonCase>().ray; }

  bool has_faces() const override { return true; }
  bool hit_not_on_front(const Case& c, const ExactAnswer& e) const override {
    if (!e.has_t) return false;
    const auto& p = c.as<PolygonCase>();
    return exact::facing(p.ray.d.data(), p.vertices.data(), nullptr, static_cast<int>(p.vertices.size()),
                         c.transform ? &*c.transform : nullptr) != -1;
  }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    auto in = polygon_input(c.as<PolygonCase>());
    set_transform(in, c, formats);
    exact::PolygonResult r = exact::polygon(in, formats, m);
    const bool valid = r.valid;
    const std::string error = r.error;
    std::string verdict = valid ? std::string(exact::to_string(r.verdict)) : "invalid";
    const bool boundary = exact::is_boundary(r.verdict);
    ExactAnswer e = first_hit_answer(std::move(r), std::move(verdict), boundary);
    e.valid = valid;
    e.error = error;
    return e;
  }
  void classify(const ExactAnswer& e, json& j) const override {
    const auto& p = e.as<exact::PolygonResult>();
    RayFamily::classify(e, j);
    if (p.verdict == exact::PolygonVerdict::edge) j["edge"] = p.where;
    if (p.verdict == exact::PolygonVerdict::vertex) j["vertex"] = p.where;
    j["convex"] = p.convex;
  }

  // Newell's normal of the polygon as T sees it; the world vertices' is
  // turned by the sign of det M (a mirror reverses the winding).
  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>&,
                                                        const Answer&) const override {
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      return face_normal_of(c, fp::detail::newell_normal(adapt::points<T>(c, c.as<PolygonCase>().vertices)));
    });
  }
  bool world_strategy() const override { return true; }
  std::shared_ptr<const TypedView> world_view(const Case& c, Scalar t) const override {
    return world_points(c, c.as<PolygonCase>().vertices, t);
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, bool convex_only, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(
            *this, variant, Shape::ray, summary,
            [fn](const Case& c) {
              const auto& p = c.as<PolygonCase>();
              return adapt::ray_answer<T>(fn(adapt::ray<T>(c, p.ray), adapt::points<T>(c, p.vertices)));
            },
            convex_only ? kConvexOnly : 0));
      });
    };
    add("lecture", "plane from v0 v1 v2 (normal at v1), planar coordinates, clip against the edges", true,
        [](const auto& r, const auto& p) { return fp::polygon_lecture(r, p); });
    add("lecture-best", "as lecture, the best-conditioned triple of successive vertices", true,
        [](const auto& r, const auto& p) { return fp::polygon_lecture_best(r, p); });
    add("lecture-newell", "as lecture, Newell's normal", true,
        [](const auto& r, const auto& p) { return fp::polygon_lecture_newell(r, p); });
    add("crossing", "Newell's plane; even-odd crossing test (pnpoly) on the dominant-axis projection", false,
        [](const auto& r, const auto& p) { return fp::polygon_crossing(r, p); });
    add("winding", "Newell's plane; Sunday's winding number on the dominant-axis projection", false,
        [](const auto& r, const auto& p) { return fp::polygon_winding(r, p); });
    add("edge-function", "Newell's plane; closed edge half-planes on the projection (convex only)", true,
        [](const auto& r, const auto& p) { return fp::polygon_edge_function(r, p); });
    triangles::each_routine([&](const std::string& variant, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(*this, variant, Shape::ray, summary + " (triangles only)", [fn](const Case& c) {
          const auto& p = c.as<PolygonCase>();
          if (p.vertices.size() != 3) return adapt::not_applicable();
          const auto v = adapt::points<T>(c, p.vertices);
          return adapt::ray_answer<T>(fn(adapt::ray<T>(c, p.ray), v[0], v[1], v[2]));
        }));
      });
    });
  }
  Outcome judge(const Routine& r, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (r.param == kConvexOnly && !ex.as<exact::PolygonResult>().convex) return Outcome{};  // no verdict here
    if (auto o = settled_before_comparing(a, ex)) return *o;
    return judge_first_hit(r.type, a, ex);
  }

  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer&) const override {
    return exact::polygon_intermediates(polygon_input(c.as<PolygonCase>()));
  }
  // Newell's plane, as the routines form it.
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar t, const ExactAnswer&) const override {
    const auto& pc = c.as<PolygonCase>();
    return adapt::with_type(t, [&]<class T>() {
      std::vector<FloatQuantity> out;
      const auto r = adapt::ray<T>(pc.ray);
      const auto p = adapt::points<T>(pc.vertices);
      const auto n = fp::detail::newell_normal(p);
      const T num = fp::dot(n, p[0] - r.o), den = fp::dot(n, r.d);
      out.push_back({"n.x", n.x});
      out.push_back({"n.y", n.y});
      out.push_back({"n.z", n.z});
      out.push_back({"numerator n.(v0-o)", num});
      out.push_back({"denominator n.u", den});
      if (den != T(0)) out.push_back({"t", num / den});
      return out;
    });
  }

  // int f(const T o[3], const T d[3], const T* vertices, int count, T* t)
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& pc = c.as<PolygonCase>();
    p.reals = {pc.ray.o[0], pc.ray.o[1], pc.ray.o[2], pc.ray.d[0], pc.ray.d[1], pc.ray.d[2]};
    for (const auto& v : pc.vertices) p.reals.insert(p.reals.end(), v.begin(), v.end());
    p.ints.clear();
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      T t = 0;
      const auto f = plugin_abi::function_of<int (*)(const T*, const T*, const T*, int, T*)>(r);
      const int count = static_cast<int>((v.size() - 6) / 3);
      const int k = f(v.data(), v.data() + 3, v.data() + 6, count, &t);
      return plugin_abi::ray_result(k, t);
    });
  }


  // The ray only: moving one vertex breaks planarity.
};

}  // namespace

const Family& PolygonCase::family() {
  static const PolygonFamily f;
  return f;
}

}  // namespace graze
