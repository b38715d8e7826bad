// src/families/implicit.cpp — the implicit family, whole: a ray o + t d
// against a polynomial surface f(x, y, z) = 0 of degree ≤ 6, solved by the
// root finders procedural surfaces are rendered with; the first t ≥ 0.
//
//   case      {"kind":"implicit","ray":{..}, and one of
//               "terms":[[coef,i,j,k],..],"bound":{"center":[..],"radius":ρ}
//               "torus":{"center":[..],"axis":"z","R":R,"r":r}
//               "tanglecube":{"center":[..],"scale":s}
//               "superellipsoid":{"center":[..],"radii":[a,b,c],"n":4}}
//   oracle    exact::implicit (exact/implicit.cpp): exact roots of p(t)
//   routines  float/implicit.hpp
//   judgement a first hit; a t nearer to another root ≥ 0 is a wrong root;
//             an even (tangent) root and p ≡ 0 are boundary
//   generators gen/generators_implicit.cpp
#include "src/families/implicit.hpp"

#include "float/implicit.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/ray_family.hpp"
#include "src/judgement.hpp"

namespace graze {

using exact::ImplicitShape;

exact::ImplicitInput implicit_input(const ImplicitCase& c) {
  exact::ImplicitInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
    in.center[i] = c.center[i];
    in.radii[i] = c.radii[i];
  }
  in.shape = c.shape;
  in.terms = c.terms.data();
  in.term_count = static_cast<int>(c.terms.size());
  in.axis = c.axis;
  in.R = c.R;
  in.r = c.r;
  in.scale = c.scale;
  in.exponent = c.exponent;
  return in;
}

namespace {

using nlohmann::json;

const char* const kAxes[] = {"x", "y", "z"};

// The surface as a routine of type T sees it, with its bounding ball: a
// terms surface's given one; a named shape's bounding sphere inflated by
// 1/16, so that it never touches the surface (a torus's R + r would touch
// the whole outer equator, and every ray in the torus's plane would enter
// the ball exactly where it meets the torus).
template <class T> fp::Implicit<T> surface(const ImplicitCase& c) {
  using std::sqrt;
  fp::Implicit<T> s;
  s.c = adapt::vec<T>(c.center);
  s.bound_c = s.c;
  switch (c.shape) {
    case ImplicitShape::terms:
      s.kind = fp::ImplicitKind::terms;
      for (const auto& m : c.terms) {
        s.terms.push_back({static_cast<T>(m.coef), m.i, m.j, m.k});
        if (m.coef != 0) s.degree = std::max(s.degree, m.i + m.j + m.k);
      }
      s.bound_c = adapt::vec<T>(c.bound_center);
      s.bound_r = static_cast<T>(c.bound_radius);
      break;
    case ImplicitShape::torus:
      s.kind = fp::ImplicitKind::torus;
      s.axis = c.axis;
      s.R = static_cast<T>(c.R);
      s.r = static_cast<T>(c.r);
      s.bound_r = (s.R + s.r) * T(1.0625);
      s.degree = 4;
      break;
    case ImplicitShape::tanglecube:
      // |X| ≤ 2.27 on the surface (X⁴ − 5X² ≤ 0.7 there), so within 4s of c.
      s.kind = fp::ImplicitKind::tanglecube;
      s.s = static_cast<T>(c.scale);
      s.bound_r = 4 * s.s * T(1.0625);
      s.degree = 4;
      break;
    case ImplicitShape::superellipsoid:
      s.kind = fp::ImplicitKind::superellipsoid;
      s.a = adapt::vec<T>(c.radii);
      s.n = c.exponent;
      s.bound_r = sqrt(dot(s.a, s.a)) * T(1.0625);
      s.degree = c.exponent;
      break;
  }
  return s;
}

int exponent_field(const json& v, const std::string& path) {
  if (!v.is_number_integer()) throw FieldError(path, "expected an integer exponent 0..6");
  const long long e = v.get<long long>();
  if (e < 0 || e > 6) throw FieldError(path, std::string("expected an integer exponent 0..6, got ").append(std::to_string(e)));
  return static_cast<int>(e);
}

class ImplicitFamily final : public RayFamily {
 public:
  std::string_view name() const override { return "implicit"; }
  std::string grazing_axis() const override {
    return "|grazing|: |2 p / (t^2 d2p/dt2)| at the critical point where two roots of p(t) meet";
  }

  Ray* ray(Case& c) const override { return &c.as<ImplicitCase>().ray; }
  std::any read(const json& obj) const override {
    ImplicitCase c;
    c.ray = fields::read_ray(obj);
    int shapes = 0;
    for (const char* k : {"terms", "torus", "tanglecube", "superellipsoid"}) shapes += obj.contains(k);
    if (shapes != 1)
      throw FieldError("terms", "expected exactly one of \"terms\", \"torus\", \"tanglecube\", \"superellipsoid\"");
    if (obj.contains("bound") && !obj.contains("terms"))
      throw FieldError("bound", "only a \"terms\" surface takes a bound (a named shape has its own)");
    if (auto t = obj.find("terms"); t != obj.end()) {
      c.shape = ImplicitShape::terms;
      if (!t->is_array() || t->empty()) throw FieldError("terms", "expected a non-empty array of [coef, i, j, k]");
      if (t->size() > 84 * 4) throw FieldError("terms", "more than 336 monomials (degree ≤ 6 has 84)");
      for (std::size_t n = 0; n < t->size(); ++n) {
        const std::string path = std::string("terms[").append(std::to_string(n)).append("]");
        const json& m = (*t)[n];
        if (!m.is_array() || m.size() != 4) throw FieldError(path, "expected [coef, i, j, k]");
        exact::ImplicitTerm term{fields::number(m[0], path + "[0]"), exponent_field(m[1], path + "[1]"),
                                 exponent_field(m[2], path + "[2]"), exponent_field(m[3], path + "[3]")};
        if (term.i + term.j + term.k > 6) throw FieldError(path, "degree i + j + k above 6");
        c.terms.push_back(term);
      }
      const json& b = fields::member(obj, "bound");
      if (!b.is_object()) throw FieldError("bound", "expected {\"center\":[x,y,z],\"radius\":r}");
      c.bound_center = fields::numbers<3>(fields::member(b, "center", "bound"), "bound.center");
      c.bound_radius = fields::number(fields::member(b, "radius", "bound"), "bound.radius");
    } else if (auto t = obj.find("torus"); t != obj.end()) {
      c.shape = ImplicitShape::torus;
      if (!t->is_object()) throw FieldError("torus", "expected {\"center\":[..],\"axis\":\"z\",\"R\":R,\"r\":r}");
      c.center = fields::numbers<3>(fields::member(*t, "center", "torus"), "torus.center");
      const json& a = fields::member(*t, "axis", "torus");
      c.axis = -1;
      for (int i = 0; i < 3; ++i)
        if (a.is_string() && a.get<std::string>() == kAxes[i]) c.axis = i;
      if (c.axis < 0) throw FieldError("torus.axis", "expected \"x\", \"y\" or \"z\"");
      c.R = fields::number(fields::member(*t, "R", "torus"), "torus.R");
      c.r = fields::number(fields::member(*t, "r", "torus"), "torus.r");
    } else if (auto t = obj.find("tanglecube"); t != obj.end()) {
      c.shape = ImplicitShape::tanglecube;
      if (!t->is_object()) throw FieldError("tanglecube", "expected {\"center\":[..],\"scale\":s}");
      c.center = fields::numbers<3>(fields::member(*t, "center", "tanglecube"), "tanglecube.center");
      c.scale = fields::number(fields::member(*t, "scale", "tanglecube"), "tanglecube.scale");
    } else {
      const json& se = obj.at("superellipsoid");
      c.shape = ImplicitShape::superellipsoid;
      if (!se.is_object()) throw FieldError("superellipsoid", "expected {\"center\":[..],\"radii\":[a,b,c],\"n\":4}");
      c.center = fields::numbers<3>(fields::member(se, "center", "superellipsoid"), "superellipsoid.center");
      c.radii = fields::numbers<3>(fields::member(se, "radii", "superellipsoid"), "superellipsoid.radii");
      const json& n = fields::member(se, "n", "superellipsoid");
      if (!n.is_number_integer() || (n.get<long long>() != 2 && n.get<long long>() != 4 && n.get<long long>() != 6))
        throw FieldError("superellipsoid.n", "expected 2, 4 or 6");
      c.exponent = static_cast<int>(n.get<long long>());
    }
    return c;
  }

  std::string validate(const Case& cs) const override {
    const auto& c = cs.as<ImplicitCase>();
    if (auto e = fields::check_ray(c.ray); !e.empty()) return e;
    switch (c.shape) {
      case ImplicitShape::terms: {
        bool any = false;
        for (std::size_t n = 0; n < c.terms.size(); ++n) {
          if (!std::isfinite(c.terms[n].coef))
            return std::string("field \"terms[").append(std::to_string(n)).append("][0]\": not finite (NaN or infinity)");
          any = any || c.terms[n].coef != 0;
        }
        if (!any) return "field \"terms\": every coefficient is zero (not a surface)";
        if (!fields::finite3(c.bound_center)) return "field \"bound.center\": not finite (NaN or infinity)";
        if (!(std::isfinite(c.bound_radius) && c.bound_radius > 0)) return "field \"bound.radius\": must be finite and > 0";
        return {};
      }
      case ImplicitShape::torus:
        if (!fields::finite3(c.center)) return "field \"torus.center\": not finite (NaN or infinity)";
        if (!std::isfinite(c.R) || !std::isfinite(c.r)) return "field \"torus.R\": R and r must be finite";
        if (!(c.r > 0 && c.R > c.r)) return "field \"torus.r\": needs R > r > 0";
        return {};
      case ImplicitShape::tanglecube:
        if (!fields::finite3(c.center)) return "field \"tanglecube.center\": not finite (NaN or infinity)";
        if (!(std::isfinite(c.scale) && c.scale > 0)) return "field \"tanglecube.scale\": must be finite and > 0";
        return {};
      case ImplicitShape::superellipsoid:
        if (!fields::finite3(c.center)) return "field \"superellipsoid.center\": not finite (NaN or infinity)";
        for (double a : c.radii)
          if (!(std::isfinite(a) && a > 0)) return "field \"superellipsoid.radii\": each must be finite and > 0";
        return {};
    }
    return {};
  }

  void write(const Case& cs, json& j) const override {
    const auto& c = cs.as<ImplicitCase>();
    j["ray"] = fields::write_ray(c.ray);
    switch (c.shape) {
      case ImplicitShape::terms: {
        json t = json::array();
        for (const auto& m : c.terms) t.push_back({hex(m.coef), m.i, m.j, m.k});
        j["terms"] = t;
        j["bound"] = {{"center", fields::hex3(c.bound_center)}, {"radius", hex(c.bound_radius)}};
        break;
      }
      case ImplicitShape::torus:
        j["torus"] = {{"center", fields::hex3(c.center)}, {"axis", kAxes[c.axis]}, {"R", hex(c.R)}, {"r", hex(c.r)}};
        break;
      case ImplicitShape::tanglecube:
        j["tanglecube"] = {{"center", fields::hex3(c.center)}, {"scale", hex(c.scale)}};
        break;
      case ImplicitShape::superellipsoid:
        j["superellipsoid"] = {{"center", fields::hex3(c.center)}, {"radii", fields::hex3(c.radii)}, {"n", c.exponent}};
        break;
    }
  }

  Case rounded_to_float(const Case& cs) const override {
    Case r = cs;
    for (double* x : numbers(r)) *x = fields::rounded_to_f32(*x);
    return r;
  }

  ExactAnswer oracle(const Case& cs, unsigned formats, exact::Method) const override {
    const auto& c = cs.as<ImplicitCase>();
    auto in = implicit_input(c);
    set_transform(in, cs, formats);
    exact::ImplicitResult r = exact::implicit(in, formats);
    const bool boundary = exact::is_boundary(r.verdict);
    return first_hit_answer(std::move(r), std::string(exact::to_string(r.verdict)), boundary);
  }

  void classify(const ExactAnswer& e, json& j) const override {
    RayFamily::classify(e, j);
    const auto& r = e.as<exact::ImplicitResult>();
    j["multiplicity"] = r.multiplicity;
    json roots = json::array();
    for (const auto& x : r.roots) roots.push_back(hex(x.f64));
    j["roots"] = roots;
    j["multiplicities"] = r.multiplicities;
    j["degree"] = r.degree;
  }
  void describe_exact(const ExactAnswer& e, json& j) const override {
    const auto& r = e.as<exact::ImplicitResult>();
    j["multiplicity"] = r.multiplicity;
    j["degree"] = r.degree;
  }

  Outcome judge(const Routine& rt, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (auto o = settled_before_comparing(a, ex)) return *o;
    Outcome o = judge_first_hit(rt.type, a, ex);
    if (o.has_error && o.err.ulps > 0) {
      const auto& r = ex.as<exact::ImplicitResult>();
      for (std::size_t i = 1; i < r.roots.size(); ++i) {
        const long double other = rounded_in(r.roots[i], rt.type);
        if (error_of(rt.type, a.t, other).ulps < o.err.ulps) {
          o.wrong_root = true;
          break;
        }
      }
    }
    return o;
  }

  // ∇f at p by forward-mode dual numbers, one axis at a time.
  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>& p,
                                                        const Answer&) const override {
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      const fp::Implicit<T> s = surface<T>(c.as<ImplicitCase>());
      const fp::Vec3<T> x = as_typed<T>(p);
      using D = fp::Dual<T>;
      const T g0 = fp::implicit_value<D>(s, D{x.x, 1}, D{x.y, 0}, D{x.z, 0}).d;
      const T g1 = fp::implicit_value<D>(s, D{x.x, 0}, D{x.y, 1}, D{x.z, 0}).d;
      const T g2 = fp::implicit_value<D>(s, D{x.x, 0}, D{x.y, 0}, D{x.z, 1}).d;
      return std::array<long double, 3>{g0, g1, g2};
    });
  }

  void add_routines(std::vector<Routine>& out) const override {
    auto add = [&](const std::string& variant, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(*this, variant, Shape::ray, summary, [fn](const Case& cs) {
          const auto& c = cs.as<ImplicitCase>();
          const fp::Ray<T> ray = adapt::ray<T>(cs, c.ray);
          const fp::Implicit<T> s = surface<T>(c);
          long iterations = -1;
          std::optional<T> t;
          if (!fn(ray, s, iterations, t)) return adapt::not_applicable();
          Answer a = adapt::ray_answer<T>(t);
          a.iterations = iterations;
          return a;
        }));
      });
    };
    add("closed-form", "p(t) expanded in T; textbook quadratic, Cardano cubic, Ferrari quartic (Schwarze's guards); degree <= 4",
        [](const auto& ray, const auto& s, long&, auto& t) {
          if (s.degree > 4) return false;
          t = fp::implicit_closed_form(ray, s);
          return true;
        });
    add("newton", "Newton from the entry into the bounding ball (at most 64 steps)",
        [](const auto& ray, const auto& s, long& it, auto& t) {
          t = fp::implicit_newton(ray, s, it);
          return true;
        });
    for (int steps : {64, 512}) {
      const std::string n = std::to_string(steps);
      add(std::string("bisection-").append(n), std::string("a uniform march of ").append(n).append(" steps, the first sign change bisected to the last bit"),
          [steps](const auto& ray, const auto& s, long& it, auto& t) {
            t = fp::implicit_march(ray, s, steps, fp::Refine::bisection, it);
            return true;
          });
      add(std::string("secant-").append(n), std::string("a uniform march of ").append(n).append(" steps, the first sign change refined by the secant method"),
          [steps](const auto& ray, const auto& s, long& it, auto& t) {
            t = fp::implicit_march(ray, s, steps, fp::Refine::secant, it);
            return true;
          });
      add(std::string("regula-falsi-").append(n), std::string("a uniform march of ").append(n).append(" steps, the first sign change refined by false position"),
          [steps](const auto& ray, const auto& s, long& it, auto& t) {
            t = fp::implicit_march(ray, s, steps, fp::Refine::regula_falsi, it);
            return true;
          });
    }
    add("sphere-tracing", "Hart 1996: steps of |f| / L, L a Lipschitz bound on the ball; stops at rho 2^-(p/2)",
        [](const auto& ray, const auto& s, long& it, auto& t) {
          t = fp::implicit_sphere_tracing(ray, s, false, it);
          return true;
        });
    add("sphere-tracing-relaxed", "over-relaxed sphere tracing (w = 1.6, back to 1 where spheres do not overlap)",
        [](const auto& ray, const auto& s, long& it, auto& t) {
          t = fp::implicit_sphere_tracing(ray, s, true, it);
          return true;
        });
    add("sphere-tracing-sdf", "tori only: sphere tracing by the torus's exact distance function (L = 1), as shaders do",
        [](const auto& ray, const auto& s, long& it, auto& t) {
          if (s.kind != fp::ImplicitKind::torus) return false;
          t = fp::implicit_sphere_tracing_sdf(ray, s, it);
          return true;
        });
    add("interval", "Mitchell 1990: interval bisection with outward rounding and a monotonicity test; never misses",
        [](const auto& ray, const auto& s, long& it, auto& t) {
          t = fp::implicit_interval(ray, s, it);
          return true;
        });
  }

  // Replay: p(t)'s coefficients, exact and as the closed form expands them
  // in each type (for the given d, not normalised).
  std::vector<exact::Quantity> exact_intermediates(const Case& cs, const ExactAnswer&) const override {
    return exact::implicit_intermediates(implicit_input(cs.as<ImplicitCase>()));
  }
  std::vector<FloatQuantity> float_intermediates(const Case& cs, Scalar type, const ExactAnswer&) const override {
    const auto& c = cs.as<ImplicitCase>();
    return adapt::with_type(type, [&]<class T>() {
      std::vector<FloatQuantity> out;
      const auto p = fp::implicit_coefficients(adapt::ray<T>(c.ray), surface<T>(c));
      for (std::size_t k = 0; k < p.size(); ++k)
        out.push_back({std::string("p[").append(std::to_string(k)).append("] (t^").append(std::to_string(k)).append(")"), p[k]});
      return out;
    });
  }


  std::vector<double*> numbers(Case& cs) const override {
    auto& c = cs.as<ImplicitCase>();
    std::vector<double*> v;
    fields::add3(v, c.ray.o), fields::add3(v, c.ray.d);
    switch (c.shape) {
      case ImplicitShape::terms:
        for (auto& m : c.terms) v.push_back(&m.coef);
        fields::add3(v, c.bound_center);
        v.push_back(&c.bound_radius);
        break;
      case ImplicitShape::torus:
        fields::add3(v, c.center);
        v.push_back(&c.R);
        v.push_back(&c.r);
        break;
      case ImplicitShape::tanglecube:
        fields::add3(v, c.center);
        v.push_back(&c.scale);
        break;
      case ImplicitShape::superellipsoid:
        fields::add3(v, c.center);
        fields::add3(v, c.radii);
        break;
    }
    return v;
  }
  // int f(const T o[3], const T d[3], int shape, const T* params, int count, T* t)
  bool plugin_encode(const Case& cs, PluginCase& p) const override {
    const auto& c = cs.as<ImplicitCase>();
    p.reals = {c.ray.o[0], c.ray.o[1], c.ray.o[2], c.ray.d[0], c.ray.d[1], c.ray.d[2]};
    const double* ctr = c.center.data();
    int shape = GRAZE_IMPLICIT_TERMS;
    switch (c.shape) {
      case ImplicitShape::terms:
        p.reals.insert(p.reals.end(), c.bound_center.begin(), c.bound_center.end());
        p.reals.push_back(c.bound_radius);
        for (const auto& m : c.terms) p.reals.insert(p.reals.end(), {m.coef, double(m.i), double(m.j), double(m.k)});
        break;
      case ImplicitShape::torus:
        shape = GRAZE_IMPLICIT_TORUS;
        p.reals.insert(p.reals.end(), {ctr[0], ctr[1], ctr[2], double(c.axis), c.R, c.r});
        break;
      case ImplicitShape::tanglecube:
        shape = GRAZE_IMPLICIT_TANGLECUBE;
        p.reals.insert(p.reals.end(), {ctr[0], ctr[1], ctr[2], c.scale});
        break;
      case ImplicitShape::superellipsoid:
        shape = GRAZE_IMPLICIT_SUPERELLIPSOID;
        p.reals.insert(p.reals.end(), {ctr[0], ctr[1], ctr[2], c.radii[0], c.radii[1], c.radii[2], double(c.exponent)});
        break;
    }
    p.ints = {shape, static_cast<long long>(c.shape == ImplicitShape::terms ? c.terms.size() : 0)};
    return true;
  }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch&) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      const auto v = plugin_abi::as<T>(in.reals);
      T t = 0;
      using Fn = int (*)(const T*, const T*, int, const T*, int, T*);
      const int k = plugin_abi::function_of<Fn>(r)(v.data(), v.data() + 3, static_cast<int>(in.ints.at(0)),
                                                   v.data() + 6, static_cast<int>(in.ints.at(1)), &t);
      return plugin_abi::ray_result(k, t);
    });
  }
};

}  // namespace

const Family& ImplicitCase::family() {
  static const ImplicitFamily f;
  return f;
}

}  // namespace graze
