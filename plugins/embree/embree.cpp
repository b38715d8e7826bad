// plugins/embree/embree.cpp — Embree 3 (Debian's libembree-dev) as graze
// routines, called as a renderer calls it.
//
// Calls: rtcNewDevice("isa=<isa>") once per instruction set, then per mesh
// rtcNewScene (flags: none, or RTC_SCENE_FLAG_ROBUST), rtcNewGeometry
// (RTC_GEOMETRY_TYPE_TRIANGLE) with rtcSetNewGeometryBuffer (vertices
// FLOAT3, indices UINT3), rtcCommitGeometry, rtcAttachGeometry,
// rtcCommitScene; per ray rtcInitIntersectContext and rtcIntersect1 with
// tnear = 0, tfar = +inf, mask = −1. Spheres: RTC_GEOMETRY_TYPE_SPHERE_POINT
// (one FLOAT4 x, y, z, r), a scene per call.
//
// Mapping: Embree's tfar is the hit's t along the unnormalised direction,
// graze's t as is; primID is the triangle. Embree works in float only:
// every routine is f32, and its exact reference is the exact answer for the
// float-rounded inputs, as for every f32 routine. Every triangle hit: a
// second rtcIntersect1 with a context filter that records each candidate
// hit and rejects it, so traversal goes on (the first call, whose answer is
// reported, runs without a filter).
//
// Working range: Debian's build asserts ray.valid() in every traversal
// (|o_k| and |d_k| at most FLT_LARGE = 1.844e18, no NaN) and aborts the
// process when it fails. A renderer must keep its rays inside that range, so
// the adapter checks it first and answers GRAZE_OUTSIDE_RANGE: such cases
// are counted outside Embree's contract, not as crashes (without the check
// they are SIGABRT findings; docs/libraries.md says how many).
//
// Environment: Embree asks for FTZ and DAZ; the adapter sets them around
// each call, as a render thread runs with them, and restores the caller's.
// Left out: build qualities (they change the BVH, not the triangle test),
// curves and user geometry, and ISAs this CPU does not have (not listed).
#include <embree3/rtcore.h>
#include <xmmintrin.h>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <graze/plugin.hpp>

namespace {

// One device per instruction set, created on first use (thread-safe).
RTCDevice device(const char* isa) {
  static std::mutex mu;
  static std::map<std::string, RTCDevice> devices;
  std::lock_guard<std::mutex> lock(mu);
  auto it = devices.find(isa);
  if (it != devices.end()) return it->second;
  const std::string config = std::string("isa=") + isa + ",threads=1";
  RTCDevice d = rtcNewDevice(config.c_str());
  devices[isa] = d;  // null when Embree refuses the ISA
  return d;
}

// FTZ and DAZ for the duration of a call.
struct FlushToZero {
  unsigned saved = _mm_getcsr();
  FlushToZero() { _mm_setcsr(saved | 0x8040u); }
  ~FlushToZero() { _mm_setcsr(saved); }
};

struct Mesh {
  RTCScene scene = nullptr;
  int triangles = 0;
};

RTCScene triangle_scene(RTCDevice dev, bool robust, const float* v, int nv, const long long* tri, int nt) {
  RTCScene scene = rtcNewScene(dev);
  rtcSetSceneFlags(scene, static_cast<RTCSceneFlags>((robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE) |
                                                     RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  if (!vb || !ib) {
    rtcReleaseGeometry(g);
    rtcReleaseScene(scene);
    return nullptr;
  }
  for (int i = 0; i < 3 * nv; ++i) vb[i] = v[i];
  for (int i = 0; i < 3 * nt; ++i) ib[i] = static_cast<unsigned>(tri[i]);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  return scene;
}

RTCRayHit ray_of(const float* o, const float* d) {
  RTCRayHit rh{};
  rh.ray.org_x = o[0], rh.ray.org_y = o[1], rh.ray.org_z = o[2];
  rh.ray.dir_x = d[0], rh.ray.dir_y = d[1], rh.ray.dir_z = d[2];
  rh.ray.tnear = 0;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = ~0u;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// The context filter of the second call: every candidate hit recorded, and
// rejected, so that traversal visits every triangle the ray meets.
struct Collect {
  RTCIntersectContext context;
  std::vector<int> hits;
};
void collect(const RTCFilterFunctionNArguments* a) {
  auto* c = reinterpret_cast<Collect*>(a->context);
  for (unsigned i = 0; i < a->N; ++i)
    if (a->valid[i] == -1) {
      const int prim = static_cast<int>(RTCHitN_primID(a->hit, a->N, i));
      bool seen = false;
      for (int h : c->hits) seen = seen || h == prim;
      if (!seen) c->hits.push_back(prim);
      a->valid[i] = 0;
    }
}

// Embree's ray.valid() (common/ray.h): every component of o and d within
// ±FLT_LARGE; a NaN fails it too.
constexpr float kFltLarge = 1.844E18f;
bool in_range(const float* o, const float* d) {
  for (int k = 0; k < 3; ++k)
    if (!(std::fabs(o[k]) <= kFltLarge && std::fabs(d[k]) <= kFltLarge)) return false;
  return true;
}

int intersect_mesh(RTCScene scene, const float* o, const float* d, float* t, int* first, int* hits, int max_hits,
                   int* count) {
  *count = 0;
  if (!in_range(o, d)) return GRAZE_OUTSIDE_RANGE;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = ray_of(o, d);
  rtcIntersect1(scene, &ctx, &rh);
  Collect all;
  rtcInitIntersectContext(&all.context);
  all.context.filter = collect;
  RTCRayHit every = ray_of(o, d);
  rtcIntersect1(scene, &all.context, &every);
  for (int h : all.hits)
    if (*count < max_hits) hits[(*count)++] = h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return GRAZE_MISS;
  *t = rh.ray.tfar;
  *first = static_cast<int>(rh.hit.primID);
  return GRAZE_HIT;
}

template <bool Robust, const char* Isa>
void* prepare(const float* v, int nv, const long long* tri, int nt) {
  RTCDevice dev = device(Isa);
  if (!dev) return nullptr;
  FlushToZero ftz;
  RTCScene s = triangle_scene(dev, Robust, v, nv, tri, nt);
  if (!s) return nullptr;
  return new Mesh{s, nt};
}
template <bool Robust, const char* Isa>
int intersect(void* h, const float* o, const float* d, float* t, int* first, int* hits, int max_hits, int* count) {
  FlushToZero ftz;
  return intersect_mesh(static_cast<Mesh*>(h)->scene, o, d, t, first, hits, max_hits, count);
}
void release(void* h) {
  auto* m = static_cast<Mesh*>(h);
  rtcReleaseScene(m->scene);
  delete m;
}

// A triangle (a 3-vertex polygon): a scene of one triangle per call.
template <bool Robust, const char* Isa>
int triangle(const float* o, const float* d, const float* v, int count, float* t) {
  if (count != 3) return GRAZE_NOT_APPLICABLE;
  if (!in_range(o, d)) return GRAZE_OUTSIDE_RANGE;
  RTCDevice dev = device(Isa);
  if (!dev) return GRAZE_NOT_APPLICABLE;
  FlushToZero ftz;
  const long long tri[3] = {0, 1, 2};
  RTCScene s = triangle_scene(dev, Robust, v, 3, tri, 1);
  if (!s) return GRAZE_NOT_APPLICABLE;
  int first = -1, hit_count = 0, hits[1];
  const int k = intersect_mesh(s, o, d, t, &first, hits, 1, &hit_count);
  rtcReleaseScene(s);
  return k;
}

// Embree's own sphere: one RTC_GEOMETRY_TYPE_SPHERE_POINT.
template <const char* Isa>
int sphere(const float* o, const float* d, const float* c, float r, float* t) {
  if (!in_range(o, d)) return GRAZE_OUTSIDE_RANGE;
  RTCDevice dev = device(Isa);
  if (!dev) return GRAZE_NOT_APPLICABLE;
  FlushToZero ftz;
  RTCScene scene = rtcNewScene(dev);
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* p = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 16, 1));
  p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = r;
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = ray_of(o, d);
  rtcIntersect1(scene, &ctx, &rh);
  rtcReleaseScene(scene);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return GRAZE_MISS;
  *t = rh.ray.tfar;
  return GRAZE_HIT;
}

constexpr char kSse2[] = "sse2", kAvx2[] = "avx2";

template <const char* Isa>
void add_isa(graze::plugin::Table& table, const char* default_name, const char* robust_name, const char* sphere_name,
             const char* isa_text) {
  static const std::string range = "; rays with a |component| > 1.844e18 are outside its range (ray.valid())",
                           d = std::string("Embree 3 rtcIntersect1, default scene, ") + isa_text + range,
                           r = std::string("Embree 3 rtcIntersect1, RTC_SCENE_FLAG_ROBUST, ") + isa_text + range,
                           s = std::string("Embree 3 RTC_GEOMETRY_TYPE_SPHERE_POINT, ") + isa_text + range;
  const unsigned flags = GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS;
  table.mesh(default_name, d.c_str(), [](const float* v, int nv, const long long* t, int nt) { return prepare<false, Isa>(v, nv, t, nt); },
             [](void* h, const float* o, const float* dd, float* t, int* f, int* hs, int m, int* c) { return intersect<false, Isa>(h, o, dd, t, f, hs, m, c); },
             [](void* h) { release(h); }, flags);
  table.mesh(robust_name, r.c_str(), [](const float* v, int nv, const long long* t, int nt) { return prepare<true, Isa>(v, nv, t, nt); },
             [](void* h, const float* o, const float* dd, float* t, int* f, int* hs, int m, int* c) { return intersect<true, Isa>(h, o, dd, t, f, hs, m, c); },
             [](void* h) { release(h); }, flags);
  table.polygon(default_name, d.c_str(), [](const float* o, const float* dd, const float* v, int n, float* t) { return triangle<false, Isa>(o, dd, v, n, t); }, GRAZE_THREAD_SAFE);
  table.polygon(robust_name, r.c_str(), [](const float* o, const float* dd, const float* v, int n, float* t) { return triangle<true, Isa>(o, dd, v, n, t); }, GRAZE_THREAD_SAFE);
  table.sphere(sphere_name, s.c_str(), [](const float* o, const float* dd, const float* c, float rr, float* t) { return sphere<Isa>(o, dd, c, rr, t); }, GRAZE_THREAD_SAFE);
}

}  // namespace

GRAZE_PLUGIN("embree") {
  add_isa<kSse2>(table, "default-sse2", "robust-sse2", "sphere-sse2", "isa=sse2");
  if (__builtin_cpu_supports("avx2")) add_isa<kAvx2>(table, "default-avx2", "robust-avx2", "sphere-avx2", "isa=avx2");
}
