// src/families/scene.cpp — the scene family, whole: objects of any ray
// family, each with its own transform, and one ray; the object the ray
// meets first, and its t. A family of families: every part of it asks the
// objects' families.
//
//   case      {"kind":"scene","ray":{..},"objects":[{"kind":"sphere",...},{"kind":"mesh",...,"transform":[..]}]}
//   oracle    each object's exact oracle with its t as an exact real
//             (exact/real.hpp), ordered exactly across families; two
//             objects at one t are a tie (boundary)
//   routines  scene/KIT/T: each object by its family's routine in the kit,
//             the nearest t wins (the first object listed on equal t), as
//             a renderer's closest-hit loop does
//   judgement a first hit, and wrong_object: a hit on another object than
//             the exact first one
//   generators gen/generators_scene.cpp
#include "src/families/scene.hpp"

#include <mutex>

#include "src/case.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"

namespace graze {

const Case& object_with_ray(const Case& o, const Ray& r, Case& scratch) {
  const Ray* own = o.family->ray(o);
  if (own && own->o == r.o && own->d == r.d) return o;
  scratch = o;
  *scratch.family->ray(scratch) = r;
  return scratch;
}

Case scene_of(std::vector<Case> objects, const Ray& r) {
  for (auto& o : objects) *o.family->ray(o) = r;
  return Case::of(SceneCase{r, std::move(objects)});
}

Ray pixel_ray(const Camera& cam, int i, int j) {
  Ray r;
  r.o = cam.eye;
  const double u = i + 0.5, v = j + 0.5;
  for (int k = 0; k < 3; ++k) {
    const double a[4] = {cam.corner[k], -cam.eye[k], u, v};
    const double b[4] = {1.0, 1.0, cam.right[k], cam.up[k]};
    r.d[k] = exact::dot_rounded(a, b, 4);
  }
  return r;
}

namespace {

using nlohmann::json;

constexpr std::size_t kMaxObjects = 4096;

// An object's error ("field \"radius\": must be > 0") as the scene's
// ("field \"objects[2].radius\": must be > 0").
FieldError object_error(const std::string& where, const std::string& msg) {
  const std::string f = "field \"";
  if (msg.rfind(f, 0) == 0) {
    const auto end = msg.find("\": ", f.size());
    if (end != std::string::npos)
      return FieldError((where.empty() ? "" : where + ".") + msg.substr(f.size(), end - f.size()), msg.substr(end + 3));
  }
  return FieldError(where, msg);
}

// The kits: which routine of each family a scene routine runs. A family not
// listed runs its first routine.
struct Kit {
  const char* name;
  const char* summary;
  std::vector<std::pair<std::string_view, std::string_view>> variants;  // family, variant
  bool scene_routines = true;  // false: a source's own tests, for the spawn family's primary hits only
};
const std::vector<Kit>& kits() {
  static const std::vector<Kit> k = {
      {"naive", "the textbook routines: sphere/quadric textbook, plane textbook, polygon lecture, mesh Moller-Trumbore, "
                "polyhedron lecture, implicit closed-form; nearest t wins",
       {{"sphere", "textbook"}, {"quadric", "textbook"}, {"plane", "textbook"}, {"polygon", "lecture"},
        {"mesh", "moller-trumbore"}, {"polyhedron", "lecture"}, {"implicit", "closed-form"}}},
      {"epsilon", "the tolerance habits: sphere stable, quadric stable, plane t-epsilon, polygon lecture, mesh "
                  "Moller-Trumbore-eps, polyhedron tolerance, implicit newton; nearest t wins",
       {{"sphere", "stable"}, {"quadric", "stable"}, {"plane", "t-epsilon"}, {"polygon", "lecture"},
        {"mesh", "moller-trumbore-eps"}, {"polyhedron", "tolerance"}, {"implicit", "newton"}}},
      {"robust", "the careful routines: sphere geometric-stable, quadric fma, plane compensated, polygon winding, mesh "
                 "watertight, polyhedron division-free, implicit interval; nearest t wins",
       {{"sphere", "geometric-stable"}, {"quadric", "fma"}, {"plane", "compensated"}, {"polygon", "winding"},
        {"mesh", "watertight"}, {"polyhedron", "division-free"}, {"implicit", "interval"}}},
      // Mitsuba 3's own shapes (sphere.cpp: math::solve_quadratic, the stable
      // roots; mesh.h: Moller-Trumbore), in the routine's type as its LLVM
      // and CUDA variants compute them; the rest as the robust kit.
      {"mitsuba", "Mitsuba 3's tests: sphere stable, triangles Moller-Trumbore; the rest as robust",
       {{"sphere", "stable"}, {"quadric", "fma"}, {"plane", "compensated"}, {"polygon", "moller-trumbore"},
        {"mesh", "moller-trumbore"}, {"polyhedron", "division-free"}, {"implicit", "interval"}},
       false},
  };
  return k;
}

// The routine of family f a kit runs in type s: found once per kit (after
// every family has registered its routines).
class KitRoutines {
 public:
  explicit KitRoutines(const Kit& k) : kit_(k) {}
  const Routine* get(const Family& f, Scalar s) const {
    std::call_once(once_, [this] { fill(); });
    const auto& all = families();
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i] == &f) return table_[i * 3 + static_cast<int>(s)];
    return nullptr;
  }

 private:
  void fill() const {
    const auto& all = families();
    table_.assign(all.size() * 3, nullptr);
    for (std::size_t i = 0; i < all.size(); ++i) {
      const std::string fam(all[i]->name());
      std::string variant;
      for (const auto& [f, v] : kit_.variants)
        if (f == fam) variant = v;
      for (Scalar s : {Scalar::f32, Scalar::f64, Scalar::f80}) {
        const Routine* r = variant.empty() ? nullptr : find_routine(fam + "/" + variant + "/" + std::string(to_string(s)));
        if (!r)
          for (const Routine& x : routines())
            if (x.family == all[i] && x.type == s && x.plugin.empty() && x.variant.find('@') == std::string::npos) {
              r = &x;
              break;
            }
        table_[i * 3 + static_cast<int>(s)] = r;
      }
    }
  }
  const Kit& kit_;
  mutable std::once_flag once_;
  mutable std::vector<const Routine*> table_;
};

const std::vector<std::shared_ptr<KitRoutines>>& kit_tables() {
  static const std::vector<std::shared_ptr<KitRoutines>> t = [] {
    std::vector<std::shared_ptr<KitRoutines>> v;
    for (const Kit& k : kits()) v.push_back(std::make_shared<KitRoutines>(k));
    return v;
  }();
  return t;
}

}  // namespace

std::optional<long double> surface_t(const Routine& r, const Answer& a) {
  if (r.shape == Shape::interval && a.inside) {
    if (std::isfinite(a.t1)) return a.t1;
    return std::nullopt;
  }
  if (a.hit) return a.t;
  return std::nullopt;
}

const Routine* kit_routine(const std::string& kit, const Family& f, Scalar s) {
  for (std::size_t i = 0; i < kits().size(); ++i)
    if (kit == kits()[i].name) return kit_tables()[i]->get(f, s);
  return nullptr;
}

namespace {

// Every object by the kit's routine of its family in type s, the nearest
// surface point kept (its object's index in Answer::object).
Answer nearest_by(const KitRoutines& table, Scalar s, const Case& c) {
  const auto& sc = c.as<SceneCase>();
  Answer best;
  long iterations = -1;
  Case scratch;
  for (std::size_t i = 0; i < sc.objects.size(); ++i) {
    const Case& o = object_with_ray(sc.objects[i], sc.ray, scratch);
    const Routine* r = table.get(*o.family, s);
    if (!r) return adapt::not_applicable();
    Answer a = r->run(o);
    if (!a.fault.empty() || !a.applicable) return a;
    if (a.iterations >= 0) iterations = std::max(0L, iterations) + a.iterations;
    const auto t = surface_t(*r, a);
    if (t && (best.object < 0 || *t < best.t)) {
      best = std::move(a);
      best.hit = true;
      best.t = *t;
      best.inside = false;
      best.t1 = std::numeric_limits<long double>::quiet_NaN();
      best.object = static_cast<int>(i);
    }
  }
  best.iterations = iterations;
  return best;
}

}  // namespace

Answer kit_nearest(const std::string& kit, Scalar s, const Case& scene) {
  for (std::size_t i = 0; i < kits().size(); ++i)
    if (kit == kits()[i].name) return nearest_by(*kit_tables()[i], s, scene);
  return adapt::not_applicable();
}

namespace {

class SceneFamily final : public Family {
 public:
  std::string_view name() const override { return "scene"; }
  std::string grazing_axis() const override { return "|grazing| of the object met first (of the nearest miss)"; }
  Ray* ray(Case& c) const override { return &c.as<SceneCase>().ray; }

  std::any read(const json& obj) const override {
    SceneCase s;
    s.ray = fields::read_ray(obj);
    if (auto e = fields::check_ray(s.ray); !e.empty()) throw object_error("", e);
    const json& objs = fields::member(obj, "objects");
    if (!objs.is_array()) throw FieldError("objects", "expected an array of objects");
    if (objs.empty()) throw FieldError("objects", "a scene needs at least one object");
    if (objs.size() > kMaxObjects)
      throw FieldError("objects", std::to_string(objs.size()) + " objects (at most " + std::to_string(kMaxObjects) + ")");
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const std::string where = "objects[" + std::to_string(i) + "]";
      const json& o = objs[i];
      if (!o.is_object()) throw FieldError(where, "expected an object, got " + std::string(o.type_name()));
      if (auto k = o.find("kind"); k != o.end() && k->is_string() && k->get<std::string>() == "scene")
        throw FieldError(where + ".kind", "a scene's object cannot be a scene");
      if (o.contains("ray")) throw FieldError(where + ".ray", "a scene's object takes the scene's ray (give it none)");
      json copy = o;
      copy["ray"] = obj.at("ray");
      ParsedLine p = parse_case_json(copy);
      if (!p.c) throw object_error(where, p.error);
      if (!p.c->family->ray(*p.c))
        throw FieldError(where + ".kind", "a " + std::string(p.c->family->name()) + " has no ray (a scene's objects are of ray families)");
      p.c->id.clear();
      s.objects.push_back(std::move(*p.c));
    }
    return s;
  }
  std::string validate(const Case& c) const override {
    const auto& s = c.as<SceneCase>();
    if (auto e = fields::check_ray(s.ray); !e.empty()) return e;
    if (s.objects.empty()) return "field \"objects\": a scene needs at least one object";
    Case scratch;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const std::string e = graze::validate(object_with_ray(s.objects[i], s.ray, scratch));
      if (!e.empty()) return object_error("objects[" + std::to_string(i) + "]", e).what();
    }
    return {};
  }
  void write(const Case& c, json& j) const override {
    const auto& s = c.as<SceneCase>();
    j["ray"] = fields::write_ray(s.ray);
    json objs = json::array();
    for (const Case& o : s.objects) {
      json jo = to_json(o);
      for (const char* k : {"ray", "id", "grazing", "sweep"}) jo.erase(k);
      objs.push_back(std::move(jo));
    }
    j["objects"] = std::move(objs);
  }
  Case rounded_to_float(const Case& c) const override {
    Case r = c;
    auto& s = r.as<SceneCase>();
    fields::round_ray_to_f32(s.ray);
    for (Case& o : s.objects) {
      o = graze::rounded_to_float(o);
      *o.family->ray(o) = s.ray;
    }
    return r;
  }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    const auto& s = c.as<SceneCase>();
    SceneResult res;
    ExactAnswer e;
    const unsigned f = formats | exact::kExactT | exact::kF80;
    Case scratch;
    bool unplaced_boundary = false;  // a boundary without a t (a ray in a polygon's plane)
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Case& o = object_with_ray(s.objects[i], s.ray, scratch);
      ExactAnswer a = o.family->oracle(o, f, m);
      if (!a.valid) {
        e.valid = false;
        e.verdict = "invalid";
        e.error = "objects[" + std::to_string(i) + "]: " + a.error;
        return e;
      }
      if (a.boundary && !a.has_surface) unplaced_boundary = true;
      res.objects.push_back(std::move(a));
    }
    auto cmp = [&](int a, int b) { return exact::compare(*res.objects[a].surface_exact, *res.objects[b].surface_exact); };
    const int n = static_cast<int>(res.objects.size());
    for (int i = 0; i < n; ++i) {
      if (!res.objects[i].has_surface) continue;
      const int k = res.nearest < 0 ? -1 : cmp(i, res.nearest);
      if (res.nearest < 0 || k < 0) {
        res.nearest = i;
        res.tied = {i};
      } else if (k == 0) {
        res.tied.push_back(i);
      }
    }
    for (int i = 0; i < n; ++i) {
      if (!res.objects[i].has_surface || std::find(res.tied.begin(), res.tied.end(), i) != res.tied.end()) continue;
      if (res.second < 0 || cmp(i, res.second) < 0) res.second = i;
    }
    if (res.nearest >= 0) {
      const ExactAnswer& first = res.objects[res.nearest];
      e.verdict = res.tied.size() > 1 ? "tie" : "hit";
      e.boundary = res.tied.size() > 1 || first.boundary || unplaced_boundary;
      e.has_t = true;
      e.t = first.surface_t;
      e.normal = first.normal;
      e.root_count = first.root_count;
      e.roots[0] = first.roots[0];
      e.roots[1] = first.roots[1];
      e.cancellation_bits = first.cancellation_bits;
      e.grazing = first.grazing;
      e.has_surface = true;
      e.surface_t = first.surface_t;
      e.surface_exact = first.surface_exact;
      if (res.second >= 0) {
        const long double t1 = exact::approximate(*first.surface_exact);
        const long double t2 = exact::approximate(*res.objects[res.second].surface_exact);
        if (t1 > 0) res.gap = static_cast<double>((t2 - t1) / t1);
      }
    } else {
      e.verdict = "miss";
      e.boundary = unplaced_boundary;
      for (const auto& a : res.objects)
        if (!std::isnan(a.grazing) && (std::isnan(e.grazing) || std::fabs(a.grazing) < std::fabs(e.grazing)))
          e.grazing = a.grazing, e.cancellation_bits = a.cancellation_bits;
    }
    e.detail = std::move(res);
    return e;
  }

  void classify(const ExactAnswer& e, json& j) const override {
    const auto& r = e.as<SceneResult>();
    j["t"] = e.has_t ? json(hex(e.t.f64)) : json(nullptr);
    j["normal"] = e.normal.has_normal
                      ? json::array({hex(e.normal.n[0].f64), hex(e.normal.n[1].f64), hex(e.normal.n[2].f64)})
                      : json(nullptr);
    j["object"] = r.nearest >= 0 ? json(r.nearest) : json(nullptr);
    if (r.tied.size() > 1) j["tied"] = r.tied;
    if (r.nearest >= 0) j["object_verdict"] = r.objects[r.nearest].verdict;
    j["second"] = r.second >= 0 ? json(r.second) : json(nullptr);
    j["gap"] = std::isnan(r.gap) ? json(nullptr) : json(r.gap);
    json objs = json::array();
    for (const auto& a : r.objects)
      objs.push_back({{"verdict", a.verdict}, {"t", a.has_surface ? json(hex(a.surface_t.f64)) : json(nullptr)}});
    j["objects"] = std::move(objs);
  }
  void describe_exact(const ExactAnswer& e, json& j) const override {
    const auto& r = e.as<SceneResult>();
    j["object"] = r.nearest >= 0 ? json(r.nearest) : json(nullptr);
    if (r.tied.size() > 1) j["tied"] = r.tied;
  }

  void add_routines(std::vector<Routine>& out) const override {
    for (std::size_t ki = 0; ki < kits().size(); ++ki) {
      const Kit& k = kits()[ki];
      if (!k.scene_routines) continue;
      auto table = kit_tables()[ki];
      for (Scalar s : {Scalar::f32, Scalar::f64, Scalar::f80}) {
        Routine r;
        r.family = this;
        r.variant = k.name;
        r.type = s;
        r.shape = Shape::ray;
        r.summary = k.summary;
        r.name = std::string(name()) + "/" + k.name + "/" + std::string(to_string(s));
        r.run = [table, s](const Case& c) { return nearest_by(*table, s, c); };
        out.push_back(std::move(r));
      }
    }
  }

  Outcome judge(const Routine& r, const Case&, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (auto o = settled_before_comparing(a, ex)) return *o;
    Outcome o = judge_first_hit(r.type, a, ex);
    const auto& res = ex.as<SceneResult>();
    if (ex.has_t && a.hit && a.object != res.nearest) {
      o.figures |= 1u << 0;  // wrong_object
      o.wrong_other = true;
      o.wrong_root = false;  // the other root is that of another object
    }
    return o;
  }
  const std::vector<Figure>& figures() const override {
    // A hit on another object than the one met first: a misclassification,
    // reported after false misses and before wrong roots.
    static const std::vector<Figure> f = {{"wrong_object", "wrong_objects", "wrong objects", 35, true, "", ""}};
    return f;
  }


  // The scene's ray, then each object's numbers but its own ray (which is
  // the scene's).
  std::vector<double*> numbers(Case& c) const override { return collect(c, false); }
  std::vector<double*> geometry(Case& c) const override { return collect(c, true); }
  // Scenes with one object fewer: a failure shrinks to the objects it needs.
  std::vector<Case> shrink_moves(const Case& c) const override {
    const auto& s = c.as<SceneCase>();
    std::vector<Case> out;
    if (s.objects.size() < 2) return out;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      Case x = c;
      auto& xs = x.as<SceneCase>();
      xs.objects.erase(xs.objects.begin() + static_cast<long>(i));
      out.push_back(std::move(x));
    }
    return out;
  }

 private:
  static std::vector<double*> collect(Case& c, bool geometry) {
    auto& s = c.as<SceneCase>();
    std::vector<double*> v;
    fields::add3(v, s.ray.o), fields::add3(v, s.ray.d);
    for (Case& o : s.objects) {
      const Ray* own = o.family->ray(o);
      auto in_ray = [own](const double* p) {
        for (int k = 0; k < 3; ++k)
          if (p == &own->o[k] || p == &own->d[k]) return true;
        return false;
      };
      for (double* p : geometry ? o.family->geometry(o) : o.family->numbers(o))
        if (!in_ray(p)) v.push_back(p);
      // An instance's translation moves with the scene when it is scaled.
      if (geometry && o.transform)
        for (int k : {3, 7, 11}) v.push_back(&o.transform->m[k]);
    }
    return v;
  }
};

}  // namespace

const Family& SceneCase::family() {
  static const SceneFamily f;
  return f;
}

}  // namespace graze
