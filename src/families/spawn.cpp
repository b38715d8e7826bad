// src/families/spawn.cpp — the spawn family, whole: the spawned ray that
// re-hits the surface it leaves (shadow acne, self-intersection) or starts
// on the wrong side of it (light leaking), under each offset strategy.
//
//   case      a scene case's fields and "spawn": "shadow" (with "light":
//             [x,y,z]), "reflect" or "refract" (with "ior")
//   oracle    the primary ray's exact answer (the scene's); the secondary
//             ray is judged on the origin and direction the routine made,
//             by the scene's exact oracle on them
//   routines  spawn/STRATEGY/T (f32, f64): the primary hit by the robust
//             kit, its point p = o + t d and the family's normal in T, the
//             secondary ray spawned with the strategy's offset, and the
//             secondary query by the robust kit
//   judgement self_hit, leak, false_shadow, missed_shadow, wrong_object,
//             primary (below)
//   generators fuzz/generators_scene.cpp
#include "src/families/spawn.hpp"

#include <cmath>
#include <cstring>

#include "src/case.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/judgement.hpp"
#include "src/registry.hpp"
#include "src/runner.hpp"

namespace graze {

Case spawn_of(Case scene, SpawnKind kind, Vec3d light, double ior) {
  return Case::of(SpawnCase{std::move(scene), kind, light, ior});
}

namespace {

using nlohmann::json;

const char* kind_name(SpawnKind k) {
  return k == SpawnKind::shadow ? "shadow" : k == SpawnKind::reflect ? "reflect" : "refract";
}

// ---- the offset strategies

enum class Offset { none, t_min, normal_scaled, pbrt, rtg, skip_left };
struct StrategyInfo {
  Offset o;
  const char* name;
  const char* summary;
};
constexpr StrategyInfo kStrategies[] = {
    {Offset::none, "none", "origin at the hit point p, every t > 0 taken"},
    {Offset::t_min, "t-min", "origin at p, hits nearer than 1e-4 (world units) ignored (pbrt's ShadowEpsilon style)"},
    {Offset::normal_scaled, "normal-scaled",
     "origin p + n (1 + max|p_i|) 1500 eps towards the ray's side (Mitsuba 3's spawn_ray; eps = 2^-24, 2^-53)"},
    {Offset::pbrt, "pbrt-offset",
     "pbrt-v4's OffsetRayOrigin: p moved along n by |n|.e, e = gamma(7)(|o| + |t d|) bounding p's evaluation, then "
     "each coordinate one float further out"},
    {Offset::rtg, "rtg-int-offset",
     "Ray Tracing Gems ch. 6 (Waechter and Binder): 256 n ulps added to p's integer bits; p + n/65536 (f64: 2^-45) "
     "within 1/32 of the origin"},
    {Offset::skip_left, "skip-left", "origin at p, the object left skipped by the secondary query, t > 0"},
};

template <class T> constexpr int digits() { return std::numeric_limits<T>::digits; }

// RTG's int_as_float(float_as_int(x) + n): n added to x's bits as a
// signed integer (for x < 0 that moves x towards −∞ when n > 0, which is
// why the caller passes −n there: the offset then follows the normal).
template <class T> T add_to_bits(T x, long long n) {
  using U = std::conditional_t<std::is_same_v<T, float>, std::int32_t, std::int64_t>;
  U i;
  std::memcpy(&i, &x, sizeof x);
  i = static_cast<U>(i + n);
  std::memcpy(&x, &i, sizeof x);
  return x;
}

template <class T> fp::Vec3<T> offset_origin(Offset st, fp::Vec3<T> p, fp::Vec3<T> n, fp::Vec3<T> o, T t,
                                            fp::Vec3<T> d) {
  using std::fabs;
  const T eps = std::ldexp(T(1), -digits<T>());
  switch (st) {
    case Offset::normal_scaled: {
      const T m = std::max({fabs(p.x), fabs(p.y), fabs(p.z)});
      return p + ((T(1) + m) * T(1500) * eps) * n;
    }
    case Offset::pbrt: {
      const T g7 = (7 * eps) / (1 - 7 * eps);
      const fp::Vec3<T> e{g7 * (fabs(o.x) + fabs(t * d.x)), g7 * (fabs(o.y) + fabs(t * d.y)), g7 * (fabs(o.z) + fabs(t * d.z))};
      const T dist = fabs(n.x) * e.x + fabs(n.y) * e.y + fabs(n.z) * e.z;
      fp::Vec3<T> q = p + dist * n;
      auto away = [](T v, T off) {
        if (off > 0) return std::nextafter(v, std::numeric_limits<T>::infinity());
        if (off < 0) return std::nextafter(v, -std::numeric_limits<T>::infinity());
        return v;
      };
      return {away(q.x, n.x), away(q.y, n.y), away(q.z, n.z)};
    }
    case Offset::rtg: {
      const T origin = T(1) / 32, float_scale = std::is_same_v<T, float> ? T(1) / 65536 : std::ldexp(T(1), -45);
      const T int_scale = 256;
      auto one = [&](T pc, T nc) {
        if (fabs(pc) < origin) return pc + float_scale * nc;
        const auto k = static_cast<long long>(int_scale * nc);
        return add_to_bits(pc, pc < 0 ? -k : k);
      };
      return {one(p.x, n.x), one(p.y, n.y), one(p.z, n.z)};
    }
    default: return p;
  }
}

template <class T> fp::Vec3<T> typed(const std::array<long double, 3>& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}
template <class T> fp::Vec3<T> typed(const Vec3d& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}

// One spawn routine's work in T (float, double).
template <class T> Answer spawn_run(Offset st, const Case& c) {
  const auto& sp = c.as<SpawnCase>();
  const auto& sc = sp.scene.as<SceneCase>();
  Answer out;
  // Looked up once (it was a name built and searched for on every case).
  static const Routine* const primary = find_routine(std::string("scene/robust/") + std::string(to_string(scalar_of<T>())));
  if (!primary) return adapt::not_applicable();
  Answer a = primary->run(sp.scene);
  if (!a.fault.empty()) return a;
  if (!a.hit || a.object < 0) return out;  // no primary hit: nothing spawned
  const int k = a.object;
  Case scratch;
  const Case& obj = object_with_ray(sc.objects[k], sc.ray, scratch);
  const fp::Vec3<T> o = typed<T>(sc.ray.o), d = typed<T>(sc.ray.d);
  const T t = static_cast<T>(a.t);
  const fp::Vec3<T> p = o + t * d;
  const auto nn = obj.family->float_normal(obj, scalar_of<T>(), {p.x, p.y, p.z}, a);
  if (!nn) return adapt::not_applicable();
  fp::Vec3<T> n = typed<T>(*nn);
  const T nlen = fp::length(n);
  if (!(nlen > 0) || !std::isfinite(nlen)) return adapt::not_applicable();
  n = (T(1) / nlen) * n;
  const bool entering = fp::dot(n, d) < 0;  // against the family's own normal (outward for solids)
  if (!entering) n = T(-1) * n;             // n faces the side the primary ray came from
  const fp::Vec3<T> u = (T(1) / fp::length(d)) * d;
  fp::Vec3<T> dir;
  switch (sp.kind) {
    case SpawnKind::shadow: dir = typed<T>(sp.light) - p; break;
    case SpawnKind::reflect: dir = u - (2 * fp::dot(n, u)) * n; break;
    case SpawnKind::refract: {
      const T eta = entering ? T(1) / static_cast<T>(sp.ior) : static_cast<T>(sp.ior);
      const T cosi = -fp::dot(n, u);
      const T k2 = 1 - eta * eta * (1 - cosi * cosi);
      dir = k2 < 0 ? u - (2 * fp::dot(n, u)) * n : eta * u + (eta * cosi - std::sqrt(k2)) * n;  // total reflection
      break;
    }
  }
  // Offsets go to the side the spawned ray leaves towards.
  const fp::Vec3<T> side = fp::dot(n, dir) >= 0 ? n : T(-1) * n;
  const fp::Vec3<T> origin = offset_origin(st, p, side, o, t, d);
  const T dlen = fp::length(dir);
  const T tmin = st == Offset::t_min ? T(1e-4) / dlen : T(0);
  const T tmax = sp.kind == SpawnKind::shadow ? T(1) : std::numeric_limits<T>::infinity();
  out.spawned = true;
  out.spawn_o[0] = origin.x, out.spawn_o[1] = origin.y, out.spawn_o[2] = origin.z;
  out.spawn_d[0] = dir.x, out.spawn_d[1] = dir.y, out.spawn_d[2] = dir.z;
  out.spawn_tmin = tmin;
  out.spawn_left = k;
  out.spawn_skip = st == Offset::skip_left ? k : -1;
  if (!(dlen > 0) || !std::isfinite(dlen)) return out;  // a zero direction: nothing to trace
  // The secondary query, each object by the robust kit's routine.
  const Ray r2{{static_cast<double>(origin.x), static_cast<double>(origin.y), static_cast<double>(origin.z)},
               {static_cast<double>(dir.x), static_cast<double>(dir.y), static_cast<double>(dir.z)}};
  for (std::size_t j = 0; j < sc.objects.size(); ++j) {
    if (static_cast<int>(j) == out.spawn_skip) continue;
    const Case& oj = object_with_ray(sc.objects[j], r2, scratch);
    const Routine* rj = kit_routine("robust", *oj.family, scalar_of<T>());
    if (!rj) return adapt::not_applicable();
    const Answer aj = rj->run(oj);
    if (!aj.fault.empty()) return aj;
    const auto s = surface_t(*rj, aj);
    if (!s || !(*s > tmin) || !(*s < tmax)) continue;
    if (!out.hit || *s < out.t) out.hit = true, out.t = *s, out.object = static_cast<int>(j);
  }
  return out;
}

// Figures: bit i of Outcome::figures.
enum Fig { kPrimary, kSelfHit, kLeak, kFalseShadow, kMissedShadow, kWrongObject, kSpawned };

class SpawnFamily final : public Family {
 public:
  std::string_view name() const override { return "spawn"; }
  std::string grazing_axis() const override { return "|grazing| of the primary hit's object"; }
  Ray* ray(Case& c) const override { return &c.as<SpawnCase>().scene.as<SceneCase>().ray; }

  std::any read(const json& obj) const override {
    SpawnCase s;
    const json& k = fields::member(obj, "spawn");
    if (!k.is_string() || (k != "shadow" && k != "reflect" && k != "refract"))
      throw FieldError("spawn", "expected \"shadow\", \"reflect\" or \"refract\"");
    s.kind = k == "shadow" ? SpawnKind::shadow : k == "reflect" ? SpawnKind::reflect : SpawnKind::refract;
    if (s.kind == SpawnKind::shadow) s.light = fields::numbers<3>(fields::member(obj, "light"), "light");
    if (s.kind == SpawnKind::refract) s.ior = fields::number(fields::member(obj, "ior"), "ior");
    json sc = obj;
    sc["kind"] = "scene";
    for (const char* f : {"spawn", "light", "ior", "id", "grazing", "sweep"}) sc.erase(f);
    ParsedLine p = parse_case_json(sc);
    if (!p.c) {  // the scene's own message ("field \"objects[1].radius\": ...")
      const std::string f = "field \"";
      const auto end = p.error.find("\": ", f.size());
      if (p.error.rfind(f, 0) == 0 && end != std::string::npos)
        throw FieldError(p.error.substr(f.size(), end - f.size()), p.error.substr(end + 3));
      throw FieldError("objects", p.error);
    }
    s.scene = std::move(*p.c);
    return s;
  }
  std::string validate(const Case& c) const override {
    const auto& s = c.as<SpawnCase>();
    if (std::string e = graze::validate(s.scene); !e.empty()) return e;
    if (s.kind == SpawnKind::shadow && !fields::finite3(s.light)) return "field \"light\": not finite (NaN or infinity)";
    if (s.kind == SpawnKind::refract && !(std::isfinite(s.ior) && s.ior > 0)) return "field \"ior\": must be finite and > 0";
    return {};
  }
  void write(const Case& c, json& j) const override {
    const auto& s = c.as<SpawnCase>();
    s.scene.family->write(s.scene, j);
    j["spawn"] = kind_name(s.kind);
    if (s.kind == SpawnKind::shadow) j["light"] = fields::hex3(s.light);
    if (s.kind == SpawnKind::refract) j["ior"] = hex(s.ior);
  }
  Case rounded_to_float(const Case& c) const override {
    Case r = c;
    auto& s = r.as<SpawnCase>();
    s.scene = graze::rounded_to_float(s.scene);
    fields::rf3(s.light);
    s.ior = fields::rf(s.ior);
    return r;
  }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    const auto& s = c.as<SpawnCase>();
    // The primary's exact normal too: it says which side a spawned ray heads for.
    ExactAnswer p = s.scene.family->oracle(s.scene, formats | exact::kNormal | exact::kF80, m);
    ExactAnswer e;
    e.valid = p.valid;
    e.error = p.error;
    e.verdict = p.verdict;
    e.boundary = p.boundary;
    e.has_t = p.has_t;
    e.t = p.t;
    e.normal = p.normal;
    e.cancellation_bits = p.cancellation_bits;
    e.grazing = p.grazing;
    e.detail = SpawnResult{std::move(p)};
    return e;
  }
  void classify(const ExactAnswer& e, json& j) const override {
    const auto& r = e.as<SpawnResult>();
    if (r.primary.detail.has_value()) SceneCase::family().classify(r.primary, j);
  }
  void describe_exact(const ExactAnswer& e, json& j) const override {
    SceneCase::family().describe_exact(e.as<SpawnResult>().primary, j);
  }

  void add_routines(std::vector<Routine>& out) const override {
    for (const auto& info : kStrategies) {
      auto add = [&]<class T>() {
        Routine r;
        r.family = this;
        r.variant = info.name;
        r.type = scalar_of<T>();
        r.shape = Shape::ray;
        r.summary = std::string(info.summary) + "; the primary and the secondary query by the robust kit";
        r.name = std::string(name()) + "/" + info.name + "/" + std::string(to_string(r.type));
        const Offset st = info.o;
        r.run = [st](const Case& c) { return spawn_run<T>(st, c); };
        out.push_back(std::move(r));
      };
      add.template operator()<float>();
      add.template operator()<double>();
    }
  }

  Outcome judge(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex, exact::Method m) const override {
    if (auto o = settled_before_comparing(a, ex)) return *o;
    Outcome o;
    o.cls = Outcome::strict;
    const auto& sp = seen.as<SpawnCase>();
    const auto& prim = ex.as<SpawnResult>().primary;
    const auto& ps = prim.as<SceneResult>();
    auto fail = [&](Fig f) {
      o.figures |= 1u << f;
      o.wrong_other = true;
      return o;
    };
    // The primary hit: the routine's must be the exact one's object.
    if (ps.nearest < 0) return a.spawned ? fail(kPrimary) : o;
    if (!a.spawned || a.spawn_left != ps.nearest || a.spawn_left >= static_cast<int>(ps.objects.size()))
      return fail(kPrimary);
    // The secondary ray as the routine made it, by the exact oracle.
    o.figures |= 1u << kSpawned;
    const auto& sc = sp.scene.as<SceneCase>();
    const Ray r2{{a.spawn_o[0], a.spawn_o[1], a.spawn_o[2]}, {a.spawn_d[0], a.spawn_d[1], a.spawn_d[2]}};
    if (r2.d[0] == 0 && r2.d[1] == 0 && r2.d[2] == 0) {  // a light exactly at p: nothing to judge
      o.cls = Outcome::invalid;
      return o;
    }
    const Case sec = scene_of(sc.objects, r2);
    const ExactAnswer e2 = sec.family->oracle(sec, exact::kAllFormats, m);
    const auto& es = e2.as<SceneResult>();
    const bool shadow = sp.kind == SpawnKind::shadow;
    // Near the start: within 2^(16−p) (1 + max |o_i|) of the origin, p the
    // type's precision: 65536 units of rounding error at the origin's
    // magnitude (every offset strategy's moves are below it), below the
    // size of any object the type can still tell from a point.
    const int prec = r.type == Scalar::f32 ? 24 : 53;
    const long double dl = std::sqrt(static_cast<long double>(r2.d[0]) * r2.d[0] + static_cast<long double>(r2.d[1]) * r2.d[1] +
                                     static_cast<long double>(r2.d[2]) * r2.d[2]);
    const long double big = 1 + std::max({std::fabs(r2.o[0]), std::fabs(r2.o[1]), std::fabs(r2.o[2])});
    auto near = [&](long double t) { return t * dl <= std::ldexp(big, 16 - prec); };
    const int k = a.spawn_left;
    // The ray as made crosses the surface it left at its start. Its origin
    // lies on the wrong side where the ray heads for the side the primary
    // ray came from (a reflection; a shadow ray to a light above the
    // surface), by the exact normal there, or it is a refraction (which
    // must start inside); a shadow ray to a light below the surface rightly
    // meets it at once (an attached shadow). Harmless to that surface where
    // the routine skips it (then it is left out of the reference below).
    const auto& ek = es.objects[k];
    const bool crosses_at_start = ek.has_surface && exact::compare(*ek.surface_exact, 0.0) > 0 &&
                                  near(exact::approximate(*ek.surface_exact));
    bool heads_back = sp.kind != SpawnKind::shadow;
    if (sp.kind == SpawnKind::shadow && prim.normal.has_normal) {
      long double ns = 0, np = 0;
      for (int i = 0; i < 3; ++i) {
        ns += prim.normal.n[i].f80 * static_cast<long double>(r2.d[i]);
        np += prim.normal.n[i].f80 * static_cast<long double>(sc.ray.d[i]);
      }
      heads_back = ns * np < 0;
    }
    const bool wrong_side = crosses_at_start && heads_back;
    if (wrong_side && a.spawn_skip != k) return fail(kLeak);
    const int ignored = wrong_side ? k : -1;
    // The exact first hit of the ray as made (for a shadow, within the
    // segment, t < 1), every object tied with it, and the origin exactly on
    // a surface (either answer is right).
    int je = -1;
    std::vector<int> tied;
    for (int j = 0; j < static_cast<int>(es.objects.size()); ++j) {
      const auto& x = es.objects[j];
      if (j == ignored || !x.has_surface) continue;
      if (exact::compare(*x.surface_exact, 0.0) == 0) {
        o.cls = Outcome::boundary;
        o.boundary_hit = a.hit;
        return o;
      }
      if (shadow && exact::compare(*x.surface_exact, 1.0) >= 0) continue;
      const int c = je < 0 ? -1 : exact::compare(*x.surface_exact, *es.objects[je].surface_exact);
      if (c < 0) je = j, tied = {j};
      else if (c == 0) tied.push_back(j);
    }
    const long double te = je >= 0 ? exact::approximate(*es.objects[je].surface_exact) : 0;
    const bool rhit = a.hit && a.object >= 0;
    if (!rhit && je >= 0) {
      if (te <= a.spawn_tmin) return fail(kLeak);  // an occluder nearer than the offset
      return fail(shadow ? kMissedShadow : kWrongObject);
    }
    if (rhit && je < 0) return fail(a.object == k && near(a.t) ? kSelfHit : shadow ? kFalseShadow : kWrongObject);
    if (rhit && je >= 0) {
      const bool same = std::find(tied.begin(), tied.end(), a.object) != tied.end();
      if (!same && a.object == k && near(a.t)) return fail(kSelfHit);
      if (!same && !shadow) return fail(kWrongObject);
      if (same && !shadow) {  // the secondary t against the exact one, in the routine's type
        o.has_error = true;
        o.exact_t = rounded_in(es.objects[je].surface_t, r.type);
        o.routine_t = a.t;
        o.err = error_of(r.type, a.t, o.exact_t);
      }
    }
    return o;
  }
  const std::vector<Figure>& figures() const override {
    // Failures of the spawned ray first (its reason is the offset's), the
    // primary's own failure before them.
    static const std::vector<Figure> f = {
        {"primary", "primary_failures", "primary failures", 12, true, "", ""},
        {"self_hit", "self_hits", "self hits", 13, true, "spawned", "self_hit_rate"},
        {"leak", "leaks", "leaks", 14, true, "spawned", "leak_rate"},
        {"false_shadow", "false_shadows", "false shadows", 16, true, "", ""},
        {"missed_shadow", "missed_shadows", "missed shadows", 17, true, "", ""},
        {"wrong_object", "wrong_objects", "wrong objects", 35, true, "", ""},
        {"spawned", "spawned", "spawned rays judged", -1, false, "", ""},
    };
    return f;
  }

  std::vector<gen::Generator> generators() const override { return gen::spawn_generators(); }

  std::vector<double*> numbers(Case& c) const override {
    auto& s = c.as<SpawnCase>();
    auto v = s.scene.family->numbers(s.scene);
    if (s.kind == SpawnKind::shadow) fields::add3(v, s.light);
    return v;
  }
  std::vector<double*> geometry(Case& c) const override {
    auto& s = c.as<SpawnCase>();
    auto v = s.scene.family->geometry(s.scene);
    if (s.kind == SpawnKind::shadow) fields::add3(v, s.light);
    return v;
  }
};

}  // namespace

const Family& SpawnCase::family() {
  static const SpawnFamily f;
  return f;
}

}  // namespace graze
