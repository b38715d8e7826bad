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
//   generators gen/generators_scene.cpp
#include "src/families/spawn.hpp"

#include <cmath>
#include <cstring>

#include "src/case.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/sphere.hpp"
#include "src/families/polygon.hpp"
#include "src/families/mesh.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"
#include "src/evaluate.hpp"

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

enum class Offset { none, t_min, normal_scaled, pbrt, offset_on_otd, rtg, skip_left };
struct StrategyInfo {
  Offset o;
  const char* name;
  const char* summary;
};
constexpr StrategyInfo kStrategies[] = {
    {Offset::none, "none", "origin at the hit point p = o + t d, every t > 0 taken"},
    {Offset::t_min, "t-min",
     "origin at p = o + t d, hits nearer than 1e-4 (world units) ignored: a fixed near epsilon (pbrt-v4 has none: its "
     "ShadowEpsilon shortens a shadow segment's far end, tMax = 1 - 1e-4)"},
    {Offset::normal_scaled, "normal-scaled",
     "Mitsuba 3's spawn_ray (offset_p): the surface point as Mitsuba forms it (a sphere's hit reprojected onto it, a "
     "triangle's from its Moller-Trumbore barycentrics, fmadd-ed; o + t d for the other shapes, which Mitsuba has not), moved n (1 + max|p_i|) "
     "1500 eps towards the ray's side (eps = 2^-24, 2^-53)"},
    {Offset::pbrt, "pbrt-offset",
     "pbrt-v4's OffsetRayOrigin on pbrt's own hit point and error bound: a sphere's hit reprojected onto it "
     "(gamma(5)|p| in object space, plus the translation's gamma(3) back to render space), a triangle's "
     "interpolated from the watertight test's barycentrics (gamma(7) sum|b_i p_i|); shapes pbrt has not (planes, "
     "polygons, quadrics, polyhedra, implicit surfaces) use o + t d and gamma(7)(|o| + |t d|); p moved along n "
     "by |n|.e, then each coordinate one float further out"},
    {Offset::offset_on_otd, "offset-on-o+td",
     "pbrt-v4's OffsetRayOrigin applied to p = o + t d with e = gamma(7)(|o| + |t d|) for every shape (not what pbrt "
     "does: its shapes form p from the surface), then each coordinate one float further out"},
    {Offset::rtg, "rtg-int-offset",
     "Ray Tracing Gems ch. 6 (Waechter and Binder) on the surface point the chapter assumes (a sphere's hit "
     "reprojected, a triangle's from its barycentrics; o + t d for other shapes): 256 n ulps added to p's integer "
     "bits; p + n/65536 (f64: 2^-45) within 1/32 of the origin"},
    {Offset::skip_left, "skip-left", "origin at p = o + t d, the object left skipped by the secondary query, t > 0"},
};

// The kit whose tests a strategy's source intersects with (the primary hit
// and the secondary query): Mitsuba 3's own for its spawn_ray; pbrt-v4's
// (the robust kit's sphere and triangle tests are pbrt's) for the rest —
// Ray Tracing Gems ch. 6 names no intersector, and the plain strategies
// are judged on the same one.
std::string source_kit(Offset st) { return st == Offset::normal_scaled ? "mitsuba" : "robust"; }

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

template <class T> T gamma(int n) {
  const T eps = std::ldexp(T(1), -digits<T>());
  return (n * eps) / (1 - n * eps);
}
template <class T> fp::Vec3<T> abs3(fp::Vec3<T> v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }

// pbrt-v4's OffsetRayOrigin(pi, n, w): p moved along n by |n| . e (e the
// bound on p's error), then each coordinate one float further out.
template <class T> fp::Vec3<T> pbrt_offset(fp::Vec3<T> p, fp::Vec3<T> e, fp::Vec3<T> n) {
  using std::fabs;
  const T dist = fabs(n.x) * e.x + fabs(n.y) * e.y + fabs(n.z) * e.z;
  const fp::Vec3<T> q = p + dist * n;
  auto away = [](T v, T off) {
    if (off > 0) return std::nextafter(v, std::numeric_limits<T>::infinity());
    if (off < 0) return std::nextafter(v, -std::numeric_limits<T>::infinity());
    return v;
  };
  return {away(q.x, n.x), away(q.y, n.y), away(q.z, n.z)};
}

template <class T> fp::Vec3<T> offset_origin(Offset st, fp::Vec3<T> p, fp::Vec3<T> perr, fp::Vec3<T> n, fp::Vec3<T> o,
                                            T t, fp::Vec3<T> d) {
  using std::fabs;
  const T eps = std::ldexp(T(1), -digits<T>());
  switch (st) {
    case Offset::normal_scaled: {
      const T m = std::max({fabs(p.x), fabs(p.y), fabs(p.z)});
      return p + ((T(1) + m) * T(1500) * eps) * n;
    }
    case Offset::pbrt: return pbrt_offset(p, perr, n);
    case Offset::offset_on_otd: {
      const T g7 = gamma<T>(7);
      return pbrt_offset(p, {g7 * (fabs(o.x) + fabs(t * d.x)), g7 * (fabs(o.y) + fabs(t * d.y)), g7 * (fabs(o.z) + fabs(t * d.z))},
                         n);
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

// a b − c d with one rounding's worth of error (pbrt-v4's DifferenceOfProducts,
// which asks for fma on purpose).
template <class T> T difference_of_products(T a, T b, T c, T d) {
  const T cd = c * d;
  const T diff = std::fma(a, b, -cd);
  const T err = std::fma(-c, d, cd);
  return diff + err;
}

// The hit point as the shape's source forms it, and pbrt's bound on its
// error: a sphere's reprojected onto it (pbrt-v4 Sphere::Intersect in
// object space, pHit *= r / |pHit|, error gamma(5)|pHit|, then the
// render-from-object translation's gamma(3)(|pHit| + |c|) and the error
// carried), a triangle's from the barycentrics of the watertight test
// (pbrt-v4 Triangle::Intersect: the vertices moved to the ray's origin,
// permuted and sheared, the edge functions by DifferenceOfProducts,
// p = sum b_i p_i, error gamma(7) sum |b_i p_i|). nullopt where the source
// has no such shape (the caller uses o + t d).
template <class T> struct SurfacePoint {
  fp::Vec3<T> p, err;
};
template <class T> std::optional<SurfacePoint<T>> triangle_point(fp::Vec3<T> o, fp::Vec3<T> d, fp::Vec3<T> p0,
                                                                 fp::Vec3<T> p1, fp::Vec3<T> p2) {
  using std::fabs;
  auto get = [](fp::Vec3<T> v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; };
  auto permute = [&](fp::Vec3<T> v, int a, int b, int c) { return fp::Vec3<T>{get(v, a), get(v, b), get(v, c)}; };
  fp::Vec3<T> q0 = p0 - o, q1 = p1 - o, q2 = p2 - o;
  const fp::Vec3<T> ad = abs3(d);
  const int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
  const int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  const fp::Vec3<T> dp = permute(d, kx, ky, kz);
  q0 = permute(q0, kx, ky, kz), q1 = permute(q1, kx, ky, kz), q2 = permute(q2, kx, ky, kz);
  const T sx = -dp.x / dp.z, sy = -dp.y / dp.z;
  q0.x += sx * q0.z, q0.y += sy * q0.z;
  q1.x += sx * q1.z, q1.y += sy * q1.z;
  q2.x += sx * q2.z, q2.y += sy * q2.z;
  T e0 = difference_of_products(q1.x, q2.y, q1.y, q2.x);
  T e1 = difference_of_products(q2.x, q0.y, q2.y, q0.x);
  T e2 = difference_of_products(q0.x, q1.y, q0.y, q1.x);
  if (std::is_same_v<T, float> && (e0 == 0 || e1 == 0 || e2 == 0)) {  // pbrt's fall back to double
    e0 = static_cast<T>(static_cast<double>(q1.x) * q2.y - static_cast<double>(q1.y) * q2.x);
    e1 = static_cast<T>(static_cast<double>(q2.x) * q0.y - static_cast<double>(q2.y) * q0.x);
    e2 = static_cast<T>(static_cast<double>(q0.x) * q1.y - static_cast<double>(q0.y) * q1.x);
  }
  const T det = e0 + e1 + e2;
  if (det == 0 || !std::isfinite(det)) return std::nullopt;
  const T inv = 1 / det;
  const T b0 = e0 * inv, b1 = e1 * inv, b2 = e2 * inv;
  const fp::Vec3<T> p = b0 * p0 + b1 * p1 + b2 * p2;
  const fp::Vec3<T> sum = abs3(b0 * p0) + abs3(b1 * p1) + abs3(b2 * p2);
  return SurfacePoint<T>{p, gamma<T>(7) * sum};
}
// Mitsuba 3's triangle point: Moller-Trumbore's barycentrics (its mesh.h
// ray_intersect_triangle) and p = fmadd(p0, b0, fmadd(p1, b1, p2 b2)) (its
// compute_surface_interaction; dr::fmadd is a fused multiply-add on
// purpose). Mitsuba keeps no error bound: err is unused by normal-scaled.
template <class T> std::optional<SurfacePoint<T>> mitsuba_triangle_point(fp::Vec3<T> o, fp::Vec3<T> d,
                                                                         fp::Vec3<T> p0, fp::Vec3<T> p1,
                                                                         fp::Vec3<T> p2) {
  const fp::Vec3<T> e1 = p1 - p0, e2 = p2 - p0;
  const fp::Vec3<T> pv = fp::cross(d, e2);
  const T det = fp::dot(e1, pv);
  if (det == 0 || !std::isfinite(det)) return std::nullopt;
  const T inv = 1 / det;
  const fp::Vec3<T> tv = o - p0;
  const T u = fp::dot(tv, pv) * inv;
  const fp::Vec3<T> qv = fp::cross(tv, e1);
  const T v = fp::dot(d, qv) * inv;
  const T b0 = 1 - u - v;
  auto one = [&](T x0, T x1, T x2) { return std::fma(x0, b0, std::fma(x1, u, x2 * v)); };
  return SurfacePoint<T>{{one(p0.x, p1.x, p2.x), one(p0.y, p1.y, p2.y), one(p0.z, p1.z, p2.z)}, {0, 0, 0}};
}
template <class T> std::optional<SurfacePoint<T>> source_triangle_point(Offset st, fp::Vec3<T> o, fp::Vec3<T> d,
                                                                        fp::Vec3<T> p0, fp::Vec3<T> p1,
                                                                        fp::Vec3<T> p2) {
  return st == Offset::normal_scaled ? mitsuba_triangle_point(o, d, p0, p1, p2) : triangle_point(o, d, p0, p1, p2);
}
template <class T> fp::Vec3<T> typed(const std::array<long double, 3>& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}
template <class T> fp::Vec3<T> typed(const Vec3d& v) {
  return {static_cast<T>(v[0]), static_cast<T>(v[1]), static_cast<T>(v[2])};
}

template <class T> std::optional<SurfacePoint<T>> surface_point(Offset st, const Case& obj, const Answer& a, fp::Vec3<T> o,
                                                                fp::Vec3<T> d, T t) {
  if (obj.transform) return std::nullopt;
  const std::string_view f = obj.family->name();
  if (f == "sphere") {
    const auto& sp = obj.as<SphereCase>();
    const fp::Vec3<T> c = typed<T>(sp.center);
    const T r = static_cast<T>(sp.radius);
    fp::Vec3<T> q = (o - c) + t * d;  // in object space (render-from-object: a translation by c)
    const T len = fp::length(q);
    if (!(len > 0) || !std::isfinite(len)) return std::nullopt;
    q = (r / len) * q;
    const fp::Vec3<T> eobj = gamma<T>(5) * abs3(q);
    const T g3 = gamma<T>(3);
    return SurfacePoint<T>{q + c, g3 * (abs3(q) + abs3(c)) + (T(1) + g3) * eobj};
  }
  if (f == "polygon") {
    const auto& pg = obj.as<PolygonCase>();
    if (pg.vertices.size() != 3) return std::nullopt;
    return source_triangle_point(st, o, d, typed<T>(pg.vertices[0]), typed<T>(pg.vertices[1]), typed<T>(pg.vertices[2]));
  }
  if (f == "mesh") {
    const auto& m = obj.as<MeshCase>();
    if (a.triangle < 0 || a.triangle >= static_cast<int>(m.triangles.size())) return std::nullopt;
    const auto& tri = m.triangles[static_cast<std::size_t>(a.triangle)];
    return source_triangle_point(st, o, d, typed<T>(m.vertices[tri[0]]), typed<T>(m.vertices[tri[1]]),
                                 typed<T>(m.vertices[tri[2]]));
  }
  return std::nullopt;
}

// One spawn routine's work in T (float, double).
template <class T> Answer spawn_run(Offset st, const Case& c) {
  const auto& sp = c.as<SpawnCase>();
  const auto& sc = sp.scene.as<SceneCase>();
  Answer out;
  const std::string kit = source_kit(st);
  Answer a = kit_nearest(kit, scalar_of<T>(), sp.scene);
  if (!a.fault.empty()) return a;
  if (!a.hit || a.object < 0) return out;  // no primary hit: nothing spawned
  const int k = a.object;
  Case scratch;
  const Case& obj = object_with_ray(sc.objects[k], sc.ray, scratch);
  const fp::Vec3<T> o = typed<T>(sc.ray.o), d = typed<T>(sc.ray.d);
  const T t = static_cast<T>(a.t);
  fp::Vec3<T> p = o + t * d;
  // pbrt's error bound on o + t d where the shape has no point of its own.
  const T g7 = gamma<T>(7);
  fp::Vec3<T> perr{g7 * (std::fabs(o.x) + std::fabs(t * d.x)), g7 * (std::fabs(o.y) + std::fabs(t * d.y)),
                   g7 * (std::fabs(o.z) + std::fabs(t * d.z))};
  if (st == Offset::pbrt || st == Offset::rtg || st == Offset::normal_scaled)
    if (const auto sp = surface_point<T>(st, obj, a, o, d, t)) p = sp->p, perr = sp->err;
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
  const fp::Vec3<T> origin = offset_origin(st, p, perr, side, o, t, d);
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
  // The secondary query, each object by the source kit's routine.
  const Ray r2{{static_cast<double>(origin.x), static_cast<double>(origin.y), static_cast<double>(origin.z)},
               {static_cast<double>(dir.x), static_cast<double>(dir.y), static_cast<double>(dir.z)}};
  for (std::size_t j = 0; j < sc.objects.size(); ++j) {
    if (static_cast<int>(j) == out.spawn_skip) continue;
    const Case& oj = object_with_ray(sc.objects[j], r2, scratch);
    const Routine* rj = kit_routine(kit, *oj.family, scalar_of<T>());
    if (!rj) return adapt::not_applicable();
    const Answer aj = rj->run(oj);
    if (!aj.fault.empty()) return aj;
    const auto s = surface_t(*rj, aj);
    if (!s || !(*s > tmin) || !(*s < tmax)) continue;
    if (!out.hit || *s < out.t) out.hit = true, out.t = *s, out.object = static_cast<int>(j);
  }
  return out;
}

// Which side of an object's surface a ray's origin is on, from the exact
// answer of the ray from it along d: +1 the positive side (outside a solid,
// the gradient's side, a winding's front), −1 the negative side, 0 when the
// ray does not tell (it meets no surface, or only tangentially). A
// polyhedron says so itself (inside); every other family by the first
// surface point met, where the surface's own normal n (exact, rounded to
// f80) gives the crossing's sense: n · d > 0 leaves the negative side.
int side_of(const ExactAnswer& e, const Vec3d& d) {
  if (e.verdict == "inside" || e.verdict == "inside-unbounded") return -1;
  if (!e.has_surface || exact::compare(*e.surface_exact, 0.0) <= 0 || !e.normal.has_normal) return 0;
  long double nd = 0;
  for (int i = 0; i < 3; ++i) nd += e.normal.n[i].f80 * static_cast<long double>(d[i]);
  return nd > 0 ? -1 : nd < 0 ? 1 : 0;
}

// Objects every line either misses or crosses into and out of: a line that
// misses one starts outside it.
bool closed_solid(const Case& o) {
  const std::string_view f = o.family->name();
  return f == "sphere" || f == "polyhedron";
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
    fields::round_to_f32(s.light);
    s.ior = fields::rounded_to_f32(s.ior);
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
        r.summary = std::string(info.summary) +
                    (info.o == Offset::normal_scaled
                         ? "; the primary and the secondary query by Mitsuba 3's own tests (sphere stable, triangles "
                           "Moller-Trumbore; the other shapes as the robust kit)"
                         : "; the primary and the secondary query by the robust kit (pbrt-v4's own tests for spheres "
                           "and triangles: geometric-stable, watertight)") +
                    "; a quadric's t (the expanded ellipsoid's) is the fma quadric's, up to thousands of ulps off, "
                    "and leaks on it come from that t, not the offset";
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
    const ExactAnswer e2 = sec.family->oracle(sec, exact::kAllFormats | exact::kNormal, m);
    const auto& es = e2.as<SceneResult>();
    const bool shadow = sp.kind == SpawnKind::shadow;
    // Near the start (for telling a self-hit, the routine's own query meeting
    // the surface it left again, from a wrong object): within 2^(16−p)
    // (1 + max |o_i|) of the origin, p the type's precision.
    const int prec = r.type == Scalar::f32 ? 24 : 53;
    const long double dl = std::sqrt(static_cast<long double>(r2.d[0]) * r2.d[0] + static_cast<long double>(r2.d[1]) * r2.d[1] +
                                     static_cast<long double>(r2.d[2]) * r2.d[2]);
    const long double big = 1 + std::max({std::fabs(r2.o[0]), std::fabs(r2.o[1]), std::fabs(r2.o[2])});
    auto near = [&](long double t) { return t * dl <= std::ldexp(big, 16 - prec); };
    const int k = a.spawn_left;
    // A leak is judged by exact geometry, not distance: the spawned origin
    // o' must lie on the side of the surface it left that the spawned ray
    // heads for (a reflection, or a shadow ray to a light above it: the
    // side the primary ray came from; a refraction: the other side), and
    // the offset must not have carried o' past another surface. The side
    // the ray heads for is sign(n · d') with n the exact normal at the hit
    // (the surface's own orientation: a gradient, a winding, an outward
    // halfspace). The side o' is on is read off the exact secondary ray and
    // its reverse from o' (side_of), the first that crosses the surface.
    // Every strategy is judged alike; only skip-left, which leaves the
    // surface out of its query, is not charged for o's side of it.
    const Ray back{r2.o, {-r2.d[0], -r2.d[1], -r2.d[2]}};
    const Case rev = scene_of(sc.objects, back);
    const ExactAnswer e3 = rev.family->oracle(rev, exact::kAllFormats | exact::kNormal, m);
    const auto& eb = e3.as<SceneResult>();
    int heads_for = 0, came_from = 0;  // +1: the surface's positive side, −1: its negative side, 0: not known
    if (prim.normal.has_normal) {
      long double nd = 0, np = 0;
      for (int i = 0; i < 3; ++i) {
        nd += prim.normal.n[i].f80 * static_cast<long double>(r2.d[i]);
        np += prim.normal.n[i].f80 * static_cast<long double>(sc.ray.d[i]);
      }
      heads_for = nd > 0 ? 1 : nd < 0 ? -1 : 0;
      came_from = np < 0 ? 1 : np > 0 ? -1 : 0;
    }
    int at = side_of(es.objects[k], r2.d);
    if (at == 0) at = side_of(eb.objects[k], back.d);
    if (at == 0 && closed_solid(sc.objects[k])) at = 1;  // the line misses a closed solid: o' is outside
    const bool beyond = eb.objects[k].has_surface && exact::compare(*eb.objects[k].surface_exact, 0.0) > 0;
    bool wrong_side = heads_for != 0 && at != 0 && at != heads_for;
    // A shadow ray to a light below the surface is rightly shadowed by the
    // surface itself from the side the primary ray came from (an attached
    // shadow): there o' is wrong only where the offset carried it through
    // the object and out beyond it — outside it, and past the tangent plane
    // at the hit, n . (o' − p*) of the side the ray heads for (p* = o + t* d
    // with t* the exact t, to f80; a tie charges nothing).
    if (wrong_side && shadow && heads_for != came_from && came_from != 0) {
      long double past = 0;
      const long double ts = prim.t.f80;
      for (int i = 0; i < 3; ++i)
        past += prim.normal.n[i].f80 * (static_cast<long double>(r2.o[i]) -
                                        (static_cast<long double>(sc.ray.o[i]) + ts * static_cast<long double>(sc.ray.d[i])));
      wrong_side = (past > 0 ? 1 : past < 0 ? -1 : 0) == heads_for;
    }
    // Harmless to that surface where the routine skips it (which is then
    // left out of the reference below too).
    if (wrong_side && a.spawn_skip != k) return fail(kLeak);
    // Tunnelling: another surface met between o' and the surface it left,
    // along the reverse ray (the offset jumped past an occluder).
    if (beyond)
      for (int j = 0; j < static_cast<int>(eb.objects.size()); ++j) {
        const auto& x = eb.objects[j];
        if (j == k || !x.has_surface || exact::compare(*x.surface_exact, 0.0) <= 0) continue;
        if (exact::compare(*x.surface_exact, *eb.objects[k].surface_exact) < 0) return fail(kLeak);
      }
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
