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
// routine is f32. Left out: btBoxShape and btConvexHullShape (a ray cast
// gives the entry point only, not the interval graze's polyhedra answer).
#include <btBulletCollisionCommon.h>

#include <cmath>
#include <memory>
#include <vector>

#include <graze/plugin.hpp>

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

int sphere(const float* o, const float* d, const float* c, float r, float* t) {
  World& w = thread_world();
  btSphereShape shape(r);
  btCollisionObject object;
  object.setCollisionShape(&shape);
  btTransform at;
  at.setIdentity();
  at.setOrigin(btVector3(c[0], c[1], c[2]));
  object.setWorldTransform(at);
  w.world.addCollisionObject(&object);
  const btVector3 from(o[0], o[1], o[2]), dir(d[0], d[1], d[2]);
  const float L = 2 * ((from - btVector3(c[0], c[1], c[2])).length() + r) / dir.length() + 1;
  const btVector3 to = from + L * dir;
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  w.world.rayTest(from, to, cb);
  w.world.removeCollisionObject(&object);
  if (!cb.hasHit()) return GRAZE_MISS;
  *t = cb.m_closestHitFraction * L;
  return GRAZE_HIT;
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
               [](const float* o, const float* d, const float* c, float r, float* t) { return sphere(o, d, c, r, t); });
  table.mesh("raytest-bvh", "Bullet 3.24 btCollisionWorld::rayTest, btBvhTriangleMeshShape (t = fraction * L)",
             [](const float* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt); },
             [](void* h, const float* o, const float* d, float* t, int* f, int* hs, int m, int* c) {
               return intersect(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
}
