// gen/generators_scene.cpp — the scene family's generators and the
// built-in scenes `graze render` draws.
//
// Objects are built in double from exactly representable numbers where a
// generator needs a relation to hold exactly (a tie), and rounded where it
// only needs it to hold nearly (a near tie, a gap of 2^-k).
#include <cmath>

#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "gen/transforms.hpp"
#include "src/families/implicit.hpp"
#include "src/families/mesh.hpp"
#include "src/families/plane.hpp"
#include "src/families/polygon.hpp"
#include "src/families/polyhedron.hpp"
#include "src/families/quadric.hpp"
#include "src/families/scene.hpp"
#include "src/families/spawn.hpp"
#include "src/families/sphere.hpp"

namespace graze {

namespace gen {
namespace {

using namespace geom;

Case sphere(V c, double r) { return Case::of(SphereCase{{}, c, r}); }
Case polygon(std::vector<V> vs) { return Case::of(PolygonCase{{}, std::move(vs)}); }
Case cuboid(V lo, V hi) {
  return Case::of(PolyhedronCase{{},
                                 {{1, 0, 0, -hi[0]}, {-1, 0, 0, lo[0]}, {0, 1, 0, -hi[1]}, {0, -1, 0, lo[1]},
                                  {0, 0, 1, -hi[2]}, {0, 0, -1, lo[2]}}});
}
// The ellipsoid Σ ((x_i − c_i)/a_i)² = 1, expanded (rounded).
Case ellipsoid(V c, V a) {
  QuadricCase q;
  const double A = 1 / (a[0] * a[0]), D = 1 / (a[1] * a[1]), F = 1 / (a[2] * a[2]);
  q.coef = {A, 0, 0, D, 0, F, -2 * A * c[0], -2 * D * c[1], -2 * F * c[2],
            A * c[0] * c[0] + D * c[1] * c[1] + F * c[2] * c[2] - 1};
  return Case::of(q);
}
Case torus(V c, int axis, double R, double r) {
  ImplicitCase t;
  t.shape = exact::ImplicitShape::torus;
  t.center = c;
  t.axis = axis;
  t.R = R;
  t.r = r;
  return Case::of(std::move(t));
}
Case mesh(std::vector<V> vs, std::vector<std::array<long long, 3>> ts) {
  return Case::of(MeshCase{{}, std::move(vs), std::move(ts), {}});
}
// A wall of n × n quads, each split along a diagonal, in the plane through
// p spanned by u and v (each quad u/n by v/n).
Case wall(V p, V u, V v, int n) {
  std::vector<V> vs;
  std::vector<std::array<long long, 3>> ts;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) vs.push_back(add(p, add(scale(double(i) / n, u), scale(double(j) / n, v))));
  auto at = [n](int i, int j) { return static_cast<long long>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      ts.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      ts.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh(std::move(vs), std::move(ts));
}
Case tessellated_sphere(V c, double r, int levels) {
  std::vector<V> vs;
  std::vector<std::array<long long, 3>> ts;
  sphere_mesh(levels, r, c, vs, ts);
  return mesh(std::move(vs), std::move(ts));
}

// A ray from o towards target.
Ray toward(V o, V target) { return {o, sub(target, o)}; }

// Two objects met within a relative 2^-k of one t (k = 0..60), or at
// exactly one t (k = ∞: the same sphere twice, once as an instance under the
// identity): a sphere and a plane, a triangle or a second sphere placed so.
Case scene_near_tie(Rng& g) {
  const V c = box(g, 4);
  const double r = g.uniform(0.5, 2);
  const V o = add(c, scale(g.uniform(4, 16), g.unit3()));
  const V aim = add(c, scale(0.8 * r, g.in_ball3()));
  const Ray ray = toward(o, aim);
  // The near hit, in double.
  const V f = sub(o, c);
  const double a = dot(ray.d, ray.d), b = dot(f, ray.d), cc = dot(f, f) - r * r;
  const double t0 = (-b - std::sqrt(std::max(0.0, b * b - a * cc))) / a;
  const long k = g.range(0, 61);
  const double delta = k == 61 ? 0 : g.sign() * std::ldexp(1.0, static_cast<int>(-k));
  const V p = add(o, scale(t0 * (1 + delta), ray.d));
  std::vector<Case> objs{sphere(c, r)};
  switch (g.below(4)) {
    case 0: {  // a plane facing the ray through p
      PlaneCase pl;
      const V n = ray.d;
      pl.plane = {n[0], n[1], n[2], -dot(n, p)};
      objs.push_back(Case::of(pl));
      break;
    }
    case 1: {  // a triangle around p, across the ray
      const V u = perpendicular(g, normalize(ray.d)), w = cross(normalize(ray.d), u);
      objs.push_back(polygon({add(p, scale(r, u)), add(p, scale(r, sub(w, u))), add(p, scale(-r, add(u, w)))}));
      break;
    }
    case 2: {  // a second sphere whose near hit is near p: the first moved along the ray
      objs.push_back(sphere(add(c, scale(t0 * delta, ray.d)), r));
      break;
    }
    default: {  // the same sphere, once as an instance (identity): an exact tie
      Case twin = sphere(c, r);
      twin.transform = exact::Affine{{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}};
      objs.push_back(std::move(twin));
      break;
    }
  }
  if (g.coin()) std::swap(objs[0], objs[1]);
  Case s = scene_of(std::move(objs), ray);
  s.sweep_name = "log2_gap";
  s.sweep = k == 61 ? -1100 : static_cast<double>(-k);
  return s;
}

// A sphere nested in another with a gap 2^-k (k = 2..52) of the outer
// radius, concentric or touching on one side; rays from outside, from in the
// gap and from inside the inner one.
Case scene_nested(Rng& g) {
  const long k = g.range(2, 52);
  const V c = box(g, 2);
  const double R = std::ldexp(1.0, static_cast<int>(g.range(-2, 3)));
  const double gap = std::ldexp(R, static_cast<int>(-k));
  const bool touching = g.coin();
  const V dir = g.unit3();
  const V ci = touching ? add(c, scale(gap, dir)) : c;  // inner centre: offset so the gap closes on one side
  const double ri = touching ? R - 2 * gap : R - gap;
  V o;
  switch (g.below(3)) {
    case 0: o = add(c, scale(g.uniform(2, 8) * R, g.unit3())); break;  // outside
    case 1: o = add(c, scale(R - gap / 2, g.unit3())); break;          // in the gap (near enough)
    default: o = add(ci, scale(0.5 * ri, g.in_ball3())); break;        // inside both
  }
  const V aim = add(c, scale(R, g.in_ball3()));
  Case s = scene_of({sphere(c, R), sphere(ci, ri)}, toward(o, aim));
  s.sweep_name = "log2_gap";
  s.sweep = static_cast<double>(-k);
  return s;
}

// A wall of thickness 2^-k (k = 1..40): its front and back faces as two
// split quads 4 × 4 about p, n the front's normal, u and v along it.
struct ThinWall {
  long k;
  V n, u, v, p;
  std::vector<Case> objs;
};
ThinWall thin_wall(Rng& g) {
  ThinWall w;
  w.k = g.range(1, 40);
  const double h = std::ldexp(1.0, static_cast<int>(-w.k));
  w.n = g.unit3();
  w.u = perpendicular(g, w.n), w.v = cross(w.n, w.u);
  w.p = box(g, 4);
  const V back = add(w.p, scale(-h, w.n));
  const V corner = add(w.p, scale(-2, add(w.u, w.v))), corner_b = add(back, scale(-2, add(w.u, w.v)));
  w.objs = {wall(corner, scale(4, w.u), scale(4, w.v), 2), wall(corner_b, scale(4, w.u), scale(4, w.v), 2)};
  return w;
}

// A wall of thickness 2^-k (k = 1..40) as two parallel quads (split), and
// rays at angles 2^-j to it from its front: the back face must not be met
// first.
Case scene_thin_wall(Rng& g) {
  auto [k, n, u, v, p, objs] = thin_wall(g);
  const double angle = std::ldexp(1.0, static_cast<int>(-g.range(0, 30)));
  const V target = add(p, scale(1.5, add(scale(g.uniform(-1, 1), u), scale(g.uniform(-1, 1), v))));
  const V from = add(target, scale(g.uniform(1, 8), add(scale(angle, n), scale(g.sign(), u))));
  Case s = scene_of(std::move(objs), toward(from, target));
  s.sweep_name = "log2_thickness";
  s.sweep = static_cast<double>(-k);
  return s;
}

// Random scenes of 2-6 objects (spheres, ellipsoids, triangles, boxes,
// tori, tessellated spheres) about a point 2^k (k = 0..40) from the origin,
// rays from an eye among them aimed at one.
Case scene_scale(Rng& g) {
  const long k = g.range(0, 40);
  const V at = scale(std::ldexp(1.0, static_cast<int>(k)), g.unit3());
  const int n = static_cast<int>(g.range(2, 6));
  std::vector<Case> objs;
  std::vector<V> centres;
  for (int i = 0; i < n; ++i) {
    const V c = add(at, box(g, 6));
    const double r = g.uniform(0.5, 2);
    centres.push_back(c);
    switch (g.below(6)) {
      case 0: objs.push_back(sphere(c, r)); break;
      case 1: objs.push_back(ellipsoid(c, {r, g.uniform(0.5, 2), g.uniform(0.5, 2)})); break;
      case 2: objs.push_back(polygon({add(c, scale(r, g.unit3())), add(c, scale(r, g.unit3())), add(c, scale(r, g.unit3()))})); break;
      case 3: objs.push_back(cuboid(sub(c, {r, r, r}), add(c, {r, 0.5 * r, r}))); break;
      case 4: objs.push_back(torus(c, static_cast<int>(g.below(3)), r, 0.3 * r)); break;
      default: objs.push_back(tessellated_sphere(c, r, 1)); break;
    }
  }
  const V eye = add(at, scale(g.uniform(10, 16), g.unit3()));
  const V aim = add(centres[g.below(centres.size())], box(g, 1));
  Case s = scene_of(std::move(objs), toward(eye, aim));
  s.sweep_name = "log2_distance";
  s.sweep = static_cast<double>(k);
  return s;
}

// One object instanced 3-5 times (rotated, scaled, translated: transforms),
// a sphere, a tessellated sphere or a box; rays through the crowd.
Case scene_instanced(Rng& g) {
  const int n = static_cast<int>(g.range(3, 5));
  const int which = static_cast<int>(g.below(3));
  const Case base = which == 0 ? sphere({0, 0, 0}, 1) : which == 1 ? tessellated_sphere({0, 0, 0}, 1, 1) : cuboid({-1, -1, -1}, {1, 1, 1});
  std::vector<Case> objs;
  for (int i = 0; i < n; ++i) {
    Case o = base;
    const auto rot = make_transform(TransformKind::rotation, g).m;
    exact::Affine m = rot;
    const double s = std::ldexp(1.0, static_cast<int>(g.range(-1, 1)));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.m[4 * r + c] = rot.m[4 * r + c] * s;
      m.m[4 * r + 3] = g.uniform(-4, 4);
    }
    o.transform = m;
    objs.push_back(std::move(o));
  }
  const V eye = scale(12, g.unit3());
  Case s = scene_of(std::move(objs), toward(eye, box(g, 3)));
  s.sweep_name = "instances";
  s.sweep = n;
  return s;
}

// ---------------------------------------------------------------- built-in scenes

// A camera at eye looking along +z with the screen at z = eye_z + dist,
// w × h pixels of side `step` (powers of two keep every pixel ray exact),
// centred on the axis (offset by cy pixels vertically).
Camera axis_camera(V eye, double dist, double step, int w, int h, double cy = 0) {
  Camera c;
  c.eye = eye;
  c.corner = {eye[0] - 0.5 * w * step, eye[1] - (0.5 * h - cy) * step, eye[2] + dist};
  c.right = {step, 0, 0};
  c.up = {0, step, 0};
  c.width = w;
  c.height = h;
  return c;
}

// ---------------------------------------------------------------- spawned rays

SpawnKind any_kind(Rng& g) {
  const auto k = g.below(3);
  return k == 0 ? SpawnKind::shadow : k == 1 ? SpawnKind::reflect : SpawnKind::refract;
}

// One object (a sphere, a plane, a triangle, a box, an ellipsoid, a
// tessellated sphere) about a point 2^k (k = 0..40) from the origin, the
// eye and the light among it: shadow, reflection and refraction rays.
Case spawn_scale(Rng& g) {
  const long k = g.range(0, 40);
  const V at = scale(std::ldexp(1.0, static_cast<int>(k)), g.unit3());
  const V c = add(at, box(g, 1));
  const double r = g.uniform(0.5, 2);
  Case obj;
  switch (g.below(6)) {
    case 0: obj = sphere(c, r); break;
    case 1: {
      PlaneCase pl;
      const V n = g.unit3();
      pl.plane = {n[0], n[1], n[2], -dot(n, c)};
      obj = Case::of(pl);
      break;
    }
    case 2:
      obj = polygon({add(c, scale(3 * r, g.unit3())), add(c, scale(3 * r, g.unit3())), add(c, scale(3 * r, g.unit3()))});
      break;
    case 3: obj = cuboid(sub(c, {r, r, r}), add(c, {r, r, r})); break;
    case 4: obj = ellipsoid(c, {r, g.uniform(0.5, 2), g.uniform(0.5, 2)}); break;
    default: obj = tessellated_sphere(c, r, 1); break;
  }
  const V eye = add(c, scale(g.uniform(4, 12), g.unit3()));
  const V light = add(c, scale(g.uniform(4, 12), g.unit3()));
  const V aim = add(c, scale(0.9 * r, g.in_ball3()));
  Case s = spawn_of(scene_of({obj}, toward(eye, aim)), any_kind(g), light);
  s.sweep_name = "log2_distance";
  s.sweep = static_cast<double>(k);
  return s;
}

// The shadow terminator: a sphere hit near a point where the light is
// 2^-j (j = 0..30) above or below the tangent plane.
Case spawn_terminator(Rng& g) {
  const long j = g.range(0, 30);
  const V c = box(g, 2);
  const double r = g.uniform(0.5, 2);
  const V n = g.unit3();
  const V q = add(c, scale(r, n));  // a surface point (rounded)
  const V tangent = perpendicular(g, n);
  const double angle = g.sign() * std::ldexp(1.0, static_cast<int>(-j));
  const V light = add(q, scale(g.uniform(4, 16), add(tangent, scale(angle, n))));
  const V eye = add(q, scale(g.uniform(3, 8), add(n, scale(0.5, g.in_ball3()))));
  Case s = spawn_of(scene_of({sphere(c, r)}, toward(eye, q)), SpawnKind::shadow, light);
  s.sweep_name = "log2_light_angle";
  s.sweep = static_cast<double>(-j);
  return s;
}

// A wall of thickness 2^-k (k = 1..40), two split quads; the primary ray
// hits its front, the light behind it (the back face must shadow) or in
// front; reflections off it too.
Case spawn_thin_wall(Rng& g) {
  auto [k, n, u, v, p, objs] = thin_wall(g);
  const V target = add(p, scale(1.5, add(scale(g.uniform(-1, 1), u), scale(g.uniform(-1, 1), v))));
  const V eye = add(target, scale(g.uniform(2, 8), add(n, scale(0.7, g.in_ball3()))));
  const bool behind = g.below(4) != 0;
  const V light = add(p, scale(behind ? -g.uniform(2, 8) : g.uniform(2, 8), add(n, scale(0.7, g.in_ball3()))));
  const SpawnKind kind = g.below(4) == 0 ? SpawnKind::reflect : SpawnKind::shadow;
  Case s = spawn_of(scene_of(std::move(objs), toward(eye, target)), kind, light);
  s.sweep_name = "log2_thickness";
  s.sweep = static_cast<double>(-k);
  return s;
}

// A sphere nested in another with a gap 2^-k (k = 2..52): the eye in the
// gap, the primary ray at the inner sphere, the light outside both (the
// outer sphere shadows it, a gap away).
Case spawn_nested(Rng& g) {
  const long k = g.range(2, 52);
  const V c = box(g, 2);
  const double R = std::ldexp(1.0, static_cast<int>(g.range(-1, 3)));
  const double gap = std::ldexp(R, static_cast<int>(-k));
  const double ri = R - gap;
  const V dir = g.unit3();
  const V eye = add(c, scale(R - gap / 2, dir));
  const V aim = add(c, scale(ri, normalize(add(dir, scale(0.3, g.in_ball3())))));
  const V light = add(c, scale(4 * R, normalize(add(dir, scale(0.5, g.in_ball3())))));
  const SpawnKind kind = g.coin() ? SpawnKind::shadow : SpawnKind::reflect;
  Case s = spawn_of(scene_of({sphere(c, R), sphere(c, ri)}, toward(eye, aim)), kind, light);
  s.sweep_name = "log2_gap";
  s.sweep = static_cast<double>(-k);
  return s;
}

// A plane 2^k (k = 0..40) from the origin, rays from 1-8 above it
// reflected (and shadows to a light above): the reflection that re-hits
// the plane it leaves.
Case spawn_plane_far(Rng& g) {
  const long k = g.range(0, 40);
  const V n = g.unit3();
  const double L = std::ldexp(g.uniform(1, 2), static_cast<int>(k));
  const V foot = scale(L, n);
  PlaneCase pl;
  pl.plane = {n[0], n[1], n[2], -L};
  const V target = add(foot, scale(4, cross(n, perpendicular(g, n))));
  const V eye = add(target, scale(g.uniform(1, 8), add(n, scale(0.8, g.in_ball3()))));
  const V light = add(target, scale(g.uniform(2, 8), add(n, scale(0.8, g.in_ball3()))));
  const SpawnKind kind = g.coin() ? SpawnKind::reflect : SpawnKind::shadow;
  Case s = spawn_of(scene_of({Case::of(pl)}, toward(eye, target)), kind, light);
  s.sweep_name = "log2_distance";
  s.sweep = static_cast<double>(k);
  return s;
}

}  // namespace

}  // namespace gen

namespace gen {
namespace {
// A pixel of a built-in scene (any of them, at the origin or 2^k from it,
// k = 0..40): the scenes `graze render` draws, as a campaign samples them.
Case scene_pictures(Rng& g) {
  // The six scenes its summary names (the later ones are drawn, not sampled:
  // a scene added to the list leaves this generator's cases as they are).
  const auto all = builtin_scene_names();
  const std::vector<std::pair<std::string, std::string>> names(all.begin(), all.begin() + 6);
  const std::string& n = names[g.below(names.size())].first;
  const long k = g.range(-1, 40);
  const BuiltinScene b = *builtin_scene(n, k < 0 ? std::nullopt : std::optional<int>(static_cast<int>(k)));
  const int i = static_cast<int>(g.below(static_cast<std::uint64_t>(b.camera.width)));
  const int j = static_cast<int>(g.below(static_cast<std::uint64_t>(b.camera.height)));
  Case s = scene_of(b.objects, pixel_ray(b.camera, i, j));
  s.sweep_name = "log2_distance";
  s.sweep = static_cast<double>(k);
  return s;
}
}  // namespace
}  // namespace gen

std::vector<std::pair<std::string, std::string>> builtin_scene_names() {
  return {
      {"far-sphere", "a unit sphere 2^10 from the eye: the textbook discriminant's cancellation, 2 log2(L/r) bits"},
      {"tessellated-sphere", "an octahedron subdivided twice (128 triangles): cracks and double hits along the seams"},
      {"wall", "a wall of 8 x 8 split quads seen at grazing angles towards the horizon"},
      {"box-edge-on", "a box turned 45 degrees, an edge towards the eye, the eye in its top face's plane"},
      {"torus", "a torus (R = 1, r = 0.4) seen from above its plane: the quartic's grazing silhouette and hole"},
      {"two-spheres", "two unit spheres 2^-20 apart: the nearest object decided by bits near their contact"},
      {"symmetric-sphere", "the tessellated sphere, the eye in its symmetry planes x = 0 and y = 0: the middle pixel "
                           "column's and row's rays lie in them, where a BVH's nodes have faces"},
  };
}

std::optional<BuiltinScene> builtin_scene(const std::string& name, std::optional<int> k) {
  using namespace gen;
  using namespace gen::geom;
  const double L = k ? std::ldexp(1.0, *k) : 0.0;
  const V O = {L, 0.5 * L, 0.25 * L};  // the scene's place: 2^k from the origin
  auto at = [&](V p) { return add(O, p); };
  BuiltinScene b;
  b.name = name;
  for (const auto& [n, summary] : builtin_scene_names())
    if (n == name) b.summary = summary;
  if (b.summary.empty()) return std::nullopt;
  if (name == "far-sphere") {
    b.objects.push_back(sphere(at({0, 0, 1024}), 1));
    b.camera = axis_camera(at({0, 0, 0}), 1024, 0x1.4p-7, 256, 192);
  } else if (name == "tessellated-sphere") {
    b.objects.push_back(tessellated_sphere(at({0, 0, 0}), 1, 2));
    b.camera = axis_camera(at({0, 0, -4}), 3, 0x1p-7, 256, 192);
  } else if (name == "symmetric-sphere") {
    // The pixel centres of column 128 and row 96 are the eye's x and y, so
    // their directions have an exact 0 component, and the eye lies in the
    // planes x = 0 and y = 0 that hold vertices (the octahedron's own great
    // circles): the faces of BVH nodes that split there.
    b.objects.push_back(tessellated_sphere(at({0, 0, 0}), 1, 2));
    b.camera = axis_camera(at({0, 0, -4}), 3, 0x1p-7, 257, 193);
  } else if (name == "wall") {
    b.objects.push_back(wall(at({-2, 0, 0}), {4, 0, 0}, {0, 0, 16}, 8));
    b.camera = axis_camera(at({0, 0.25, -1}), 1, 0x1p-7, 256, 192, -64);
  } else if (name == "box-edge-on") {
    // |x + z|, |x − z| ≤ 1.5 and |y| ≤ 1: a box turned 45° about y, an
    // edge along y towards the eye, which lies in the top face's plane.
    const double top = O[1] + 1, bottom = O[1] - 1;
    PolyhedronCase p;
    const double s = O[0] + O[2], dlt = O[0] - O[2];
    p.halfspaces = {{1, 0, 1, -(1.5 + s)}, {-1, 0, -1, -(1.5 - s)}, {1, 0, -1, -(1.5 + dlt)},
                    {-1, 0, 1, -(1.5 - dlt)}, {0, 1, 0, -top}, {0, -1, 0, bottom}};
    b.objects.push_back(Case::of(p));
    // Row 96 of 193 is centred on the eye's height: its rays lie in the top
    // face's plane exactly (for k ≤ 44, where 96.5 · 2^-8 survives the offset).
    b.camera = axis_camera({O[0], top, O[2] - 5}, 1, 0x1p-8, 256, 193);
  } else if (name == "torus") {
    b.objects.push_back(torus(at({0, 0, 0}), 1, 1, 0.4));
    Camera c = axis_camera(at({0, 1.25, -4}), 2, 0x1.8p-7, 256, 192);
    c.up = {0, 0x1.8p-7 * 0.875, 0x1.8p-7 * 0.5};  // tilted down towards the torus
    c.corner = add(c.corner, {0, -1.0, 0});
    b.camera = c;
  } else {  // two-spheres
    const double g = 0x1p-21;
    b.objects.push_back(sphere(at({-1 - g, 0, 0}), 1));
    b.objects.push_back(sphere(at({1 + g, 0, 0}), 1));
    b.camera = axis_camera(at({0, 0, -6}), 3, 0x1.8p-7, 256, 192);
  }
  return b;
}

namespace gen {

std::vector<Generator> spawn_generators() {
  const Family* f = &SpawnCase::family();
  return {
      {"spawn/scale", f, "one object of any family 2^k (k = 0..40) from the origin; shadow, reflection and refraction rays",
       spawn_scale},
      {"spawn/terminator", f, "shadow rays from a sphere where the light is 2^-j (j = 0..30) off the tangent plane",
       spawn_terminator},
      {"spawn/thin-wall", f, "a wall of thickness 2^-k (k = 1..40), the light behind it or in front; shadows, reflections",
       spawn_thin_wall},
      {"spawn/nested", f, "the eye in a gap 2^-k (k = 2..52) between nested spheres, the light outside; shadows, reflections",
       spawn_nested},
      {"spawn/plane-far", f, "a plane 2^k (k = 0..40) from the origin; reflections and shadows from it", spawn_plane_far},
  };
}

std::vector<Generator> scene_generators() {
  const Family* f = &SceneCase::family();
  return {
      {"scene/near-tie", f,
       "two objects (sphere and plane, triangle or sphere) met within 2^-k (k = 0..60) of one t, or at exactly one t",
       scene_near_tie},
      {"scene/nested", f, "a sphere nested in another with a gap 2^-k (k = 2..52); rays from outside, the gap, inside",
       scene_nested},
      {"scene/thin-wall", f, "a wall of thickness 2^-k (k = 1..40), two split quads, rays at angles 2^-j to it",
       scene_thin_wall},
      {"scene/scale", f, "2-6 objects of every family about a point 2^k (k = 0..40) from the origin, rays from among them",
       scene_scale},
      {"scene/instanced", f, "one sphere, tessellated sphere or box instanced 3-5 times by transforms; rays through",
       scene_instanced},
      {"scene/pictures", f,
       "a pixel of a built-in scene of graze render (far sphere, tessellated sphere, wall, box edge-on, torus, two "
       "spheres), at the origin or 2^k (k = 0..40) from it",
       scene_pictures},
  };
}

}  // namespace gen

}  // namespace graze
