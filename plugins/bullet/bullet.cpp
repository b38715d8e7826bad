// plugins/bullet/bullet.cpp — Bullet Physics 3.24 (Debian's libbullet-dev,
// built with float btScalar) as graze routines: a physics engine's ray cast.
//
// Calls: one btCollisionWorld per thread (btDefaultCollisionConfiguration,
// btCollisionDispatcher, btDbvtBroadphase); spheres: a btSphereShape in a
// btCollisionObject at the centre, added for the call and removed after;
// meshes: per mesh a btTriangleIndexVertexArray and a
// btBvhTriangleMeshShape (its BVH built once, in prepare), in a world of
// its own; per ray btCollisionWorld::rayTest(from, to, callback) with a
// ClosestRayResultCallback (the triangle from m_localShapeInfo) and a
// second pass with a callback that records every triangle hit.
//
// Mapping: Bullet casts segments, not rays: from = o, to = o + L d with L
// twice the farthest the object can be along the ray ((|o − c| + r)/|d| for
// a sphere, the farthest vertex for a mesh), so that every hit t ≥ 0 is in
// [0, L); graze's t = m_closestHitFraction · L (two float roundings, part
// of what is measured: a user converting a fraction does the same). Every
// routine is f32.
//
// Polyhedra (GRAZE_FIRST_SURFACE: a ray cast gives the first surface point,
// not graze's interval): raytest-box is a btBoxShape (half extents, at the
// centre; N/A unless the halfspaces are one pair per axis); raytest-hull a
// btConvexHullShape of the vertices from plugins/common/convex.hpp (N/A for
// unbounded polyhedra), with Bullet's default collision margin (0.04,
// which inflates a hull: what users get unless they set it) and, as
// raytest-hull-margin0, with setMargin(0). Vertices, centres and extents are
// computed in long double and rounded to float: one rounding that is the
// adapter's, not Bullet's.
// The box family's box/bullet.raytest-box is the same btBoxShape of the
// case's min and max (a flat box, half extent 0, included: Bullet's answer).
#include <btBulletCollisionCommon.h>

#include <cmath>
#include <memory>
#include <vector>

#include <graze/plugin.hpp>

#include "plugins/common/convex.hpp"

namespace {

struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
};

World& thread_world() {
  thread_local World w;
  return w;
}

// rayTest from o along d against one convex shape placed at `at`; far
// bounds how far along the ray (in units of |d|) the shape reaches.
int cast_convex(btConvexShape& shape, const btVector3& at, const float* o, const float* d, float far, float* t) {
  World& w = thread_world();
  btCollisionObject object;
  object.setCollisionShape(&shape);
  btTransform pose;
  pose.setIdentity();
  pose.setOrigin(at);
  object.setWorldTransform(pose);
  w.world.addCollisionObject(&object);
  const btVector3 from(o[0], o[1], o[2]), dir(d[0], d[1], d[2]);
  const float L = 2 * far / dir.length() + 1;
  const btVector3 to = from + L * dir;
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  w.world.rayTest(from, to, cb);
  w.world.removeCollisionObject(&object);
  if (!cb.hasHit()) return GRAZE_MISS;
  *t = cb.m_closestHitFraction * L;
  return GRAZE_HIT;
}

int sphere(const float* o, const float* d, const float* c, float r, float* t) {
  btSphereShape shape(r);
  const btVector3 centre(c[0], c[1], c[2]);
  return cast_convex(shape, centre, o, d, (btVector3(o[0], o[1], o[2]) - centre).length() + r, t);
}

float far_of(const float* o, const graze_plugins::V3* p, std::size_t n) {
  return static_cast<float>(graze_plugins::reach(o, p, n));
}

// A btBoxShape of the box's half extents at its centre (in long double from
// the float bounds, then to float: Bullet's own representation of a box).
int box_of(const float* o, const float* d, const graze_plugins::Box& b, float* t) {
  btBoxShape shape(btVector3(static_cast<float>((b.hi[0] - b.lo[0]) / 2), static_cast<float>((b.hi[1] - b.lo[1]) / 2),
                             static_cast<float>((b.hi[2] - b.lo[2]) / 2)));
  const btVector3 at(static_cast<float>((b.lo[0] + b.hi[0]) / 2), static_cast<float>((b.lo[1] + b.hi[1]) / 2),
                     static_cast<float>((b.lo[2] + b.hi[2]) / 2));
  const graze_plugins::V3 corners[2] = {b.lo, b.hi};
  return cast_convex(shape, at, o, d, far_of(o, corners, 2), t);
}
int box(const float* o, const float* d, const float* h, int count, float* t) {
  graze_plugins::Box b;
  if (!graze_plugins::as_box(h, count, b)) return GRAZE_NOT_APPLICABLE;
  return box_of(o, d, b, t);
}
int box_family(const float* o, const float* d, const float* lo, const float* hi, float* t) {
  graze_plugins::Box b;
  for (int k = 0; k < 3; ++k) b.lo[k] = lo[k], b.hi[k] = hi[k];
  return box_of(o, d, b, t);
}

int hull(const float* o, const float* d, const float* h, int count, bool margin0, float* t) {
  graze_plugins::Hull hl;
  if (!graze_plugins::as_hull(h, count, hl)) return GRAZE_NOT_APPLICABLE;
  btConvexHullShape shape;
  for (const auto& p : hl.points)
    shape.addPoint(btVector3(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])), false);
  shape.recalcLocalAabb();
  if (margin0) shape.setMargin(0);
  return cast_convex(shape, btVector3(0, 0, 0), o, d, far_of(o, hl.points.data(), hl.points.size()) + 1, t);
}

struct Mesh {
  std::vector<float> vertices;
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  World world;
  btCollisionObject object;
};

void* prepare(const float* v, int nv, const long long* tri, int nt) {
  auto* m = new Mesh;
  m->vertices.assign(v, v + 3 * nv);
  m->indices.resize(3 * static_cast<std::size_t>(nt));
  for (int i = 0; i < 3 * nt; ++i) m->indices[i] = static_cast<int>(tri[i]);
  m->array = std::make_unique<btTriangleIndexVertexArray>(nt, m->indices.data(), 3 * sizeof(int), nv,
                                                          m->vertices.data(), 3 * sizeof(float));
  m->shape = std::make_unique<btBvhTriangleMeshShape>(m->array.get(), true);
  m->object.setCollisionShape(m->shape.get());
  m->world.world.addCollisionObject(&m->object);
  return m;
}

struct Closest : btCollisionWorld::ClosestRayResultCallback {
  using ClosestRayResultCallback::ClosestRayResultCallback;
  int triangle = -1;
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& r, bool normal_in_world) override {
    if (r.m_localShapeInfo) triangle = r.m_localShapeInfo->m_triangleIndex;
    return ClosestRayResultCallback::addSingleResult(r, normal_in_world);
  }
};
struct Every : btCollisionWorld::RayResultCallback {
  std::vector<int> triangles;
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& r, bool) override {
    if (r.m_localShapeInfo) triangles.push_back(r.m_localShapeInfo->m_triangleIndex);
    return m_closestHitFraction;  // 1: go on
  }
};

int intersect(void* h, const float* o, const float* d, float* t, int* first, int* hits, int max_hits, int* count) {
  auto* m = static_cast<Mesh*>(h);
  const btVector3 from(o[0], o[1], o[2]), dir(d[0], d[1], d[2]);
  float far = 0;
  for (std::size_t i = 0; i + 2 < m->vertices.size(); i += 3)
    far = std::max(far, (btVector3(m->vertices[i], m->vertices[i + 1], m->vertices[i + 2]) - from).length());
  const float L = 2 * far / dir.length() + 1;
  const btVector3 to = from + L * dir;
  Every every;
  m->world.world.rayTest(from, to, every);
  *count = 0;
  for (int tri : every.triangles) {
    bool seen = false;
    for (int k = 0; k < *count; ++k) seen = seen || hits[k] == tri;
    if (!seen && *count < max_hits) hits[(*count)++] = tri;
  }
  Closest cb(from, to);
  m->world.world.rayTest(from, to, cb);
  if (!cb.hasHit()) return GRAZE_MISS;
  *t = cb.m_closestHitFraction * L;
  *first = cb.triangle;
  return GRAZE_HIT;
}

void release(void* h) {
  auto* m = static_cast<Mesh*>(h);
  m->world.world.removeCollisionObject(&m->object);
  delete m;
}

}  // namespace

GRAZE_PLUGIN("bullet") {
  table.sphere("raytest", "Bullet 3.24 btCollisionWorld::rayTest, btSphereShape (float btScalar; t = fraction * L)",
               [](const float* o, const float* d, const float* c, float r, float* t) { return sphere(o, d, c, r, t); },
               GRAZE_NO_INSIDE);
  table.mesh("raytest-bvh", "Bullet 3.24 btCollisionWorld::rayTest, btBvhTriangleMeshShape (t = fraction * L)",
             [](const float* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt); },
             [](void* h, const float* o, const float* d, float* t, int* f, int* hs, int m, int* c) {
               return intersect(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
  table.polyhedron("raytest-box", "Bullet 3.24 rayTest, btBoxShape (boxes only; first surface point; t = fraction * L)",
                   [](const float* o, const float* d, const float* h, int n, float* t0, float*) { return box(o, d, h, n, t0); },
                   GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE);
  table.box("raytest-box", "Bullet 3.24 rayTest, btBoxShape of the box's centre and half extents (first surface point)",
            [](const float* o, const float* d, const float* lo, const float* hi, float* t0, float*) {
              return box_family(o, d, lo, hi, t0);
            },
            GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE);
  table.polyhedron("raytest-hull",
                   "Bullet 3.24 rayTest, btConvexHullShape, default margin 0.04 (first surface point)",
                   [](const float* o, const float* d, const float* h, int n, float* t0, float*) {
                     return hull(o, d, h, n, false, t0);
                   },
                   GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE);
  table.polyhedron("raytest-hull-margin0", "Bullet 3.24 rayTest, btConvexHullShape with setMargin(0) (first surface point)",
                   [](const float* o, const float* d, const float* h, int n, float* t0, float*) {
                     return hull(o, d, h, n, true, t0);
                   },
                   GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE);
}
