// plugins/open3d/open3d.cpp — Open3D 0.16 (Debian's libopen3d-dev), the ray
// casts of 3D data processing (occupancy, signed distance, point-cloud
// rendering), as a graze mesh routine.
//
// Calls: per mesh (prepare) a t::geometry::RaycastingScene (one thread) and
// AddTriangles of the vertices as a {N, 3} Float32 tensor and the triangles
// as a {M, 3} UInt32 tensor (the dtypes Open3D requires: the vertices are
// floats, the routine is f32); per ray CastRays of a {1, 6} Float32 tensor
// [o, d]: t_hit (along d as given: Open3D uses d's length as its unit) and
// primitive_ids, the triangle hit (INVALID_ID and t_hit = inf: a miss).
// Open3D's scene is Embree's (RTC_SCENE_FLAG_ROBUST, set by Open3D). On
// Debian 12 it finds no hit at all, likely because Open3D's CastRays and
// CountIntersections give every ray mask 0 and Debian's Embree is built with
// EMBREE_RAY_MASK on, where such a ray meets no geometry (docs/libraries.md). Omitted so far: CountIntersections (the
// crossing count its occupancy and signed distance rest on: the mesh
// family's answer lists triangles, and the count gives none; on Debian it
// is 0 for every ray) and TestOcclusions.
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>

#include <cmath>
#include <vector>

#include <graze/plugin.hpp>

namespace {

namespace core = open3d::core;

struct Mesh {
  open3d::t::geometry::RaycastingScene scene{1};
};

void* prepare(const float* v, int nv, const long long* tri, int nt) {
  auto* m = new Mesh;
  std::vector<float> vs(v, v + 3 * static_cast<std::size_t>(nv));
  std::vector<uint32_t> ts(3 * static_cast<std::size_t>(nt));
  for (std::size_t i = 0; i < ts.size(); ++i) ts[i] = static_cast<uint32_t>(tri[i]);
  const core::Tensor vertices(vs, {nv, 3}, core::Float32), triangles(ts, {nt, 3}, core::UInt32);
  m->scene.AddTriangles(vertices, triangles);
  return m;
}

int cast(void* h, const float* o, const float* d, float* t, int* first, int*, int, int* count) {
  auto* m = static_cast<Mesh*>(h);
  *count = 0;
  const std::vector<float> ray = {o[0], o[1], o[2], d[0], d[1], d[2]};
  const core::Tensor rays(ray, {1, 6}, core::Float32);
  auto r = m->scene.CastRays(rays, 1);
  const float th = r["t_hit"].To(core::Float32).Item<float>();
  if (!std::isfinite(th)) return GRAZE_MISS;
  *t = th;
  *first = static_cast<int>(r["primitive_ids"].To(core::Int64).Item<int64_t>());
  return GRAZE_HIT;
}

void release(void* h) { delete static_cast<Mesh*>(h); }

}  // namespace

GRAZE_PLUGIN("open3d") {
  table.mesh("raycasting-scene",
             "Open3D 0.16 t::geometry::RaycastingScene::CastRays (Embree; Float32 vertices; t along d as given)",
             [](const float* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt); },
             [](void* h, const float* o, const float* d, float* t, int* f, int* hs, int m, int* c) {
               return cast(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release(h); });
}
