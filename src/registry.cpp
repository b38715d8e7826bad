// src/registry.cpp — every built-in routine, registered for f32, f64, f80.
#include "src/registry.hpp"

#include <stdexcept>

#include "float/format.hpp"
#include "float/glm_adapters.hpp"
#include "float/polygon.hpp"
#include "float/polyhedron.hpp"
#include "float/quadratic.hpp"
#include "float/quadric.hpp"

namespace graze {

std::string_view to_string(Scalar s) {
  switch (s) {
    case Scalar::f32: return "f32";
    case Scalar::f64: return "f64";
    case Scalar::f80: return "f80";
  }
  return "?";
}

int format_width(Scalar s) {
  switch (s) {
    case Scalar::f32: return 32;
    case Scalar::f64: return 64;
    case Scalar::f80: return 80;
  }
  return 0;
}

namespace {

template <class T> constexpr Scalar scalar_of();
template <> constexpr Scalar scalar_of<float>() { return Scalar::f32; }
template <> constexpr Scalar scalar_of<double>() { return Scalar::f64; }
template <> constexpr Scalar scalar_of<long double>() { return Scalar::f80; }

// The case's inputs rounded to T (a conversion from double: to nearest).
template <class T> fp::Vec3<T> vec_of(const Vec3d& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}
template <class T> fp::Ray<T> ray_of(const Case& c) { return {vec_of<T>(c.ray.o), vec_of<T>(c.ray.d)}; }
template <class T> fp::Sphere<T> sphere_of(const Case& c) {
  return {vec_of<T>(c.center), static_cast<T>(c.radius)};
}
template <class T> fp::Quadric<T> quadric_of(const Case& c) {
  fp::Quadric<T> q;
  for (int i = 0; i < 10; ++i) q.coef[i] = static_cast<T>(c.quadric[i]);
  return q;
}

template <class T> std::vector<fp::Halfspace<T>> halfspaces_of(const Case& c) {
  std::vector<fp::Halfspace<T>> hs;
  hs.reserve(c.halfspaces.size());
  for (const auto& h : c.halfspaces)
    hs.push_back({static_cast<T>(h[0]), static_cast<T>(h[1]), static_cast<T>(h[2]), static_cast<T>(h[3])});
  return hs;
}

template <class T> fp::Polygon<T> polygon_of(const Case& c) {
  fp::Polygon<T> p;
  p.reserve(c.vertices.size());
  for (const auto& v : c.vertices) p.push_back(vec_of<T>(v));
  return p;
}

template <class T>
Answer interval_answer(const fp::PolyAnswer<T>& p) {
  Answer a;
  a.hit = p.kind != fp::PolyAnswer<T>::miss;
  a.inside = p.kind == fp::PolyAnswer<T>::inside;
  if (a.hit) {
    a.t = p.t0;
    a.t1 = p.t1;
  }
  return a;
}
template <class T>
Answer interval_answer(const std::optional<fp::PolyAnswer<T>>& p) {
  if (!p) {
    Answer a;
    a.applicable = false;
    return a;
  }
  return interval_answer(*p);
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

template <class T>
Answer roots_answer(const fp::Roots<T>& r) {
  Answer a;
  a.root_count = r.count;
  a.hit = r.count > 0;
  for (int i = 0; i < r.count; ++i) a.roots[i] = r.root[i];
  return a;
}

struct Builder {
  std::vector<Routine> list;

  template <class T, class Fn>
  void add_one(Kind fam, const std::string& variant, Shape shape, const std::string& summary, Fn fn,
               int sign = 0) {
    Routine r;
    r.family = fam;
    r.variant = variant;
    r.type = scalar_of<T>();
    r.shape = shape;
    r.summary = summary;
    r.expression_sign = sign;
    r.name = std::string(to_string(fam)) + "/" + variant + "/" + std::string(to_string(r.type));
    r.run = fn;
    list.push_back(std::move(r));
  }

  // fn is generic: called with (Ray<T>, Sphere<T>) for each T.
  template <class Fn>
  void sphere(const std::string& variant, const std::string& summary, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::sphere, variant, Shape::ray, summary,
                 [fn](const Case& c) { return ray_answer<T>(fn(ray_of<T>(c), sphere_of<T>(c))); });
    });
  }
  template <class Fn>
  void quadric(const std::string& variant, const std::string& summary, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::quadric, variant, Shape::ray, summary,
                 [fn](const Case& c) { return ray_answer<T>(fn(ray_of<T>(c), quadric_of<T>(c))); });
    });
  }
  template <class Fn>
  void polyhedron(const std::string& variant, const std::string& summary, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::polyhedron, variant, Shape::interval, summary, [fn](const Case& c) {
        return interval_answer<T>(fn(ray_of<T>(c), halfspaces_of<T>(c)));
      });
    });
  }
  template <class Fn>
  void polygon(const std::string& variant, const std::string& summary, bool convex_only, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::polygon, variant, Shape::ray, summary,
                 [fn](const Case& c) { return ray_answer<T>(fn(ray_of<T>(c), polygon_of<T>(c))); });
      list.back().convex_only = convex_only;
    });
  }
  // A triangle routine fn(ray, v0, v1, v2), registered twice: as
  // polygon/<variant> (3-vertex polygons only) and as mesh/<variant> (every
  // triangle, the closest hit kept, every hit recorded).
  template <class Fn>
  void triangle(const std::string& variant, const std::string& summary, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::polygon, variant, Shape::ray, summary + " (triangles only)", [fn](const Case& c) {
        if (c.vertices.size() != 3) {
          Answer a;
          a.applicable = false;
          return a;
        }
        const auto p = polygon_of<T>(c);
        return ray_answer<T>(fn(ray_of<T>(c), p[0], p[1], p[2]));
      });
    });
    each_type([&]<class T>() {
      add_one<T>(Kind::mesh, variant, Shape::ray, summary + ", over every triangle, closest hit",
                 [fn](const Case& c) {
                   const auto v = polygon_of<T>(c);
                   const auto r = ray_of<T>(c);
                   Answer a;
                   for (std::size_t i = 0; i < c.triangles.size(); ++i) {
                     const auto& t = c.triangles[i];
                     auto hit = fn(r, v[t[0]], v[t[1]], v[t[2]]);
                     if (!hit) continue;
                     a.hit_triangles.push_back(static_cast<int>(i));
                     if (!a.hit || *hit < a.t) a.t = *hit;
                     a.hit = true;
                   }
                   return a;
                 });
    });
  }
  template <class Fn>
  void quadratic(const std::string& variant, const std::string& summary, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::quadratic, variant, Shape::roots, summary, [fn](const Case& c) {
        const auto& k = c.quadratic;
        return roots_answer<T>(fn(static_cast<T>(k[0]), static_cast<T>(k[1]), static_cast<T>(k[2])));
      });
    });
  }
  template <class Fn>
  void expression(const std::string& variant, int sign, const std::string& summary, Fn fn) {
    each_type([&]<class T>() {
      add_one<T>(Kind::quadratic, variant, Shape::expression, summary,
                 [fn](const Case& c) {
                   const auto& k = c.quadratic;
                   Answer a;
                   a.value = fn(static_cast<T>(k[0]), static_cast<T>(k[1]), static_cast<T>(k[2]));
                   a.hit = true;
                   return a;
                 },
                 sign);
    });
  }

  template <class F>
  static void each_type(F&& f) {
    f.template operator()<float>();
    f.template operator()<double>();
    f.template operator()<long double>();
  }
};

std::vector<Routine> build() {
  Builder b;
  // quadratic/: the bare quadratic a x² + b x + c (float/quadratic.hpp).
  b.quadratic("textbook", "(−b ± √(b² − 4ac)) / 2a",
              [](auto a, auto bb, auto c) { return fp::quadratic_textbook(a, bb, c); });
  b.quadratic("stable", "naive Δ; q = −(b + sign(b)√Δ)/2, roots q/a, c/q",
              [](auto a, auto bb, auto c) { return fp::quadratic_stable(a, bb, c); });
  b.quadratic("fma", "Kahan's FMA discriminant; stable roots",
              [](auto a, auto bb, auto c) { return fp::quadratic_fma(a, bb, c); });
  b.quadratic("robust", "FMA discriminant, stable roots, power-of-two scaling against overflow/underflow",
              [](auto a, auto bb, auto c) { return fp::quadratic_robust(a, bb, c); });
  b.expression("herbie-quadp", +1, "(−b + √(b·b − 4(a·c))) / (2a), as in Herbie/FPBench",
               [](auto a, auto bb, auto c) { return fp::quadratic_herbie_quadp(a, bb, c); });
  b.expression("herbie-quadm", -1, "(−b − √(b·b − 4(a·c))) / (2a), as in Herbie/FPBench",
               [](auto a, auto bb, auto c) { return fp::quadratic_herbie_quadm(a, bb, c); });
  // quadric/ (float/quadric.hpp)
  b.quadric("textbook", "expand a, b, c; Δ = b² − 4ac; (−b ± √Δ)/2a",
            [](const auto& r, const auto& q) { return fp::quadric_textbook(r, q); });
  b.quadric("stable", "expand a, b, c; naive Δ; stable roots q/a, c/q",
            [](const auto& r, const auto& q) { return fp::quadric_stable(r, q); });
  b.quadric("fma", "expand a, b, c; Kahan's FMA discriminant; stable roots",
            [](const auto& r, const auto& q) { return fp::quadric_fma(r, q); });
  b.quadric("half-b", "b/2 formed directly; (b/2)² − ac; (−b/2 ∓ √)/a",
            [](const auto& r, const auto& q) { return fp::quadric_half_b(r, q); });
  // sphere/ (float/quadric.hpp, float/glm_adapters.hpp)
  b.sphere("textbook", "a = d·d, b = 2d·f, c = f·f − r²; Δ = b² − 4ac; (−b ± √Δ)/2a",
           [](const auto& r, const auto& s) { return fp::sphere_textbook(r, s); });
  b.sphere("stable", "naive Δ; stable roots q/a, c/q",
           [](const auto& r, const auto& s) { return fp::sphere_stable(r, s); });
  b.sphere("geometric", "Δ = 4a(r − |v|)(r + |v|), v = f − (b/2a)d (RTG ch. 7); textbook roots",
           [](const auto& r, const auto& s) { return fp::sphere_geometric(r, s); });
  b.sphere("geometric-stable", "geometric Δ; stable roots (pbrt-v4)",
           [](const auto& r, const auto& s) { return fp::sphere_geometric_stable(r, s); });
  b.sphere("glm", "glm::intersectRaySphere on normalize(d), r²; t = distance/|d|",
           [](const auto& r, const auto& s) { return fp::sphere_glm(r, s); });
  // polygon/ and mesh/ (float/polygon.hpp, float/glm_adapters.hpp)
  b.polygon("lecture", "plane from v0 v1 v2 (normal at v1), planar coordinates, clip against the edges", true,
            [](const auto& r, const auto& p) { return fp::polygon_lecture(r, p); });
  b.polygon("lecture-best", "as lecture, the best-conditioned triple of successive vertices", true,
            [](const auto& r, const auto& p) { return fp::polygon_lecture_best(r, p); });
  b.polygon("lecture-newell", "as lecture, Newell's normal", true,
            [](const auto& r, const auto& p) { return fp::polygon_lecture_newell(r, p); });
  b.polygon("crossing", "Newell's plane; even-odd crossing test (pnpoly) on the dominant-axis projection", false,
            [](const auto& r, const auto& p) { return fp::polygon_crossing(r, p); });
  b.polygon("winding", "Newell's plane; Sunday's winding number on the dominant-axis projection", false,
            [](const auto& r, const auto& p) { return fp::polygon_winding(r, p); });
  b.polygon("edge-function", "Newell's plane; closed edge half-planes on the projection (convex only)", true,
            [](const auto& r, const auto& p) { return fp::polygon_edge_function(r, p); });
  b.triangle("moller-trumbore", "Möller–Trumbore, only det = 0 rejected",
             [](const auto& r, auto a, auto bb, auto c) { return fp::triangle_moller_trumbore(r, a, bb, c); });
  b.triangle("moller-trumbore-eps", "Möller–Trumbore with |det| < 1e-6 rejected, as commonly written",
             [](const auto& r, auto a, auto bb, auto c) { return fp::triangle_moller_trumbore_eps(r, a, bb, c); });
  b.triangle("watertight", "Woop–Benthin–Wald (JCGT 2013): shear, edge functions, wider fallback at 0",
             [](const auto& r, auto a, auto bb, auto c) { return fp::triangle_watertight(r, a, bb, c); });
  b.triangle("plucker", "Plücker side products of the ray and the edges, then the plane",
             [](const auto& r, auto a, auto bb, auto c) { return fp::triangle_plucker(r, a, bb, c); });
  b.triangle("glm-ray", "GLM 0.9.9.8 glm::intersectRayTriangle as is (hits behind the origin kept)",
             [](const auto& r, auto a, auto bb, auto c) { return fp::triangle_glm_ray(r, a, bb, c); });
  b.triangle("glm-line", "GLM 0.9.9.8 glm::intersectLineTriangle, t ≥ 0 kept (its det is a float)",
             [](const auto& r, auto a, auto bb, auto c) { return fp::triangle_glm_line(r, a, bb, c); });
  // polyhedron/ (float/polyhedron.hpp)
  b.polyhedron("lecture", "clip [0, ∞) by each halfspace: H·u > 0 trims t1, < 0 trims t0, = 0 tests the origin",
               [](const auto& r, const auto& h) { return fp::polyhedron_lecture(r, h); });
  b.polyhedron("lecture-as-printed", "the lecture as printed: H·u < 0 also trims t1 (a typo; known bad)",
               [](const auto& r, const auto& h) { return fp::polyhedron_lecture_as_printed(r, h); });
  b.polyhedron("tolerance", "as lecture, |H·u| < ε (1e-6 f32, 1e-9 f64/f80) taken as parallel",
               [](const auto& r, const auto& h) { return fp::polyhedron_tolerance(r, h); });
  b.polyhedron("division-free", "bounds as fractions compared by cross-multiplication (Haines, GG II)",
               [](const auto& r, const auto& h) { return fp::polyhedron_division_free(r, h); });
  b.polyhedron("slabs", "Kay–Kajiya slabs with 1/u = ±inf, std::min/max (boxes only; 0·inf = NaN in face planes)",
               [](const auto& r, const auto& h) { return fp::polyhedron_slabs(r, h); });
  b.polyhedron("slabs-robust", "slabs with u_i = 0 tested on the origin and NaN-free ordering (boxes only)",
               [](const auto& r, const auto& h) { return fp::polyhedron_slabs_robust(r, h); });
  return std::move(b.list);
}

}  // namespace

const std::vector<Routine>& routines() {
  static const std::vector<Routine> all = build();
  return all;
}

bool glob_match(std::string_view p, std::string_view s) {
  // Iterative '*' and '?' matching with backtracking to the last star.
  std::size_t pi = 0, si = 0, star = std::string_view::npos, mark = 0;
  while (si < s.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == s[si])) {
      ++pi;
      ++si;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
    } else if (star != std::string_view::npos) {
      pi = star + 1;
      si = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

std::vector<const Routine*> select_routines(std::string_view patterns) {
  std::vector<const Routine*> out;
  std::size_t start = 0;
  while (start <= patterns.size()) {
    std::size_t end = patterns.find(',', start);
    if (end == std::string_view::npos) end = patterns.size();
    std::string_view pat = patterns.substr(start, end - start);
    while (!pat.empty() && pat.front() == ' ') pat.remove_prefix(1);
    while (!pat.empty() && pat.back() == ' ') pat.remove_suffix(1);
    if (!pat.empty()) {
      bool any = false;
      for (const Routine& r : routines()) {
        // A bare family or family/variant selects every type under it.
        bool m = glob_match(pat, r.name) || glob_match(std::string(pat) + "/*", r.name);
        if (m) {
          any = true;
          bool dup = false;
          for (const Routine* q : out) dup = dup || q == &r;
          if (!dup) out.push_back(&r);
        }
      }
      if (!any) throw std::invalid_argument("no routine matches '" + std::string(pat) + "' (see 'graze list')");
    }
    start = end + 1;
  }
  return out;
}

}  // namespace graze
