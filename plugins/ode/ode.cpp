// plugins/ode/ode.cpp — the Open Dynamics Engine 0.16 (Debian's libode-dev,
// double precision) as graze routines: a physics engine's ray geoms.
//
// Calls: dInitODE2 once and dAllocateODEDataForThread per thread; spheres:
// dCreateSphere at the centre and dCreateRay, dGeomRaySet(o, d),
// dGeomRaySetLength(L), dGeomRaySetClosestHit(1), dCollide; meshes: per
// mesh dGeomTriMeshDataCreate, dGeomTriMeshDataBuildDouble and
// dCreateTriMesh (built once), per ray the same ray geom and dCollide,
// the closest contact for the answer (its side1 is the triangle) and a
// second dCollide without ClosestHit for every triangle hit.
//
// Mapping: ODE's rays are segments of length L (the adapter: twice the
// farthest the object can be, in units of |d|); the contact's position p
// gives t = (p_k − o_k) / d_k along the axis k where |d| is largest (its
// depth is a distance along the normalised direction: dividing by |d| would
// add a rounding of the adapter's own). The convex collider is the
// exception: it can leave pos from a plane it went on to reject (the
// octahedron from (2,2,2) along (−1,−1,−1): pos says t = 1/3, depth the
// right 5/3), so there t = depth / |d|, the quotient in long double (one
// rounding of the adapter's). Routines are f64.
//
// Polyhedra (GRAZE_FIRST_SURFACE: a ray contact is one point, the first
// surface point, not graze's interval): ray-box is dCreateBox(lx, ly, lz)
// at the box's centre (N/A unless the halfspaces are one pair per axis;
// centre and sides computed in long double and rounded to double — one
// rounding that is the adapter's, not ODE's); ray-convex is dCreateConvex
// with unit-normal planes (ODE's documented form, normalised in long double
// and rounded), the vertices and the faces' vertex lists from
// plugins/common/convex.hpp (N/A for unbounded polyhedra), the geom at the
// vertices' centroid (ODE asks that its planes contain the geom's origin)
// and points and planes relative to it — roundings of the adapter's own,
// like the box's. The box family's box/ode.ray-box is the same dCreateBox
// of the case's min and max (a flat box, side 0, included: ODE's answer).
#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include <graze/plugin.hpp>

#include "plugins/common/convex.hpp"

namespace {

void init_thread() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  (void)allocated;
}

int axis_of(const double* d) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(d[i]) > std::fabs(d[k])) k = i;
  return k;
}


// Where graze's t is read from a ray contact (see the mapping).
enum class TFrom { position, depth };

// The first contact of a ray geom with g, as graze's t (see the mapping).
int cast(dGeomID g, const double* o, const double* d, double reach, double* t, TFrom from = TFrom::position);

int sphere(const double* o, const double* d, const double* c, double r, double* t) {
  init_thread();
  const double far = std::sqrt((o[0] - c[0]) * (o[0] - c[0]) + (o[1] - c[1]) * (o[1] - c[1]) +
                               (o[2] - c[2]) * (o[2] - c[2])) + r;
  dGeomID s = dCreateSphere(nullptr, r);
  dGeomSetPosition(s, c[0], c[1], c[2]);
  const int k = cast(s, o, d, far, t);
  dGeomDestroy(s);
  return k;
}

int cast(dGeomID g, const double* o, const double* d, double reach, double* t, TFrom from) {
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  dGeomID ray = dCreateRay(nullptr, 2 * reach + len);
  dGeomRaySet(ray, o[0], o[1], o[2], d[0], d[1], d[2]);
  dGeomRaySetClosestHit(ray, 1);
  dContactGeom contact;
  const int n = dCollide(ray, g, 1, &contact, sizeof contact);
  dGeomDestroy(ray);
  if (n == 0) return GRAZE_MISS;
  if (from == TFrom::depth) {
    // depth / |d| in long double: one rounding to double is the adapter's.
    const long double dl = std::sqrt(static_cast<long double>(d[0]) * d[0] + static_cast<long double>(d[1]) * d[1] +
                                     static_cast<long double>(d[2]) * d[2]);
    *t = static_cast<double>(contact.depth / dl);
    return GRAZE_HIT;
  }
  const int k = axis_of(d);
  *t = (contact.pos[k] - o[k]) / d[k];
  return GRAZE_HIT;
}

// A bound on how far along the ray (in units of |d|) points can be.
double reach_of(const double* o, const graze_plugins::V3* p, std::size_t n) {
  return static_cast<double>(graze_plugins::reach(o, p, n));
}

// dCreateBox of the box's sides at its centre (in long double from the
// bounds, then to double: ODE's own representation of a box).
int box_of(const double* o, const double* d, const graze_plugins::Box& b, double* t) {
  init_thread();
  dGeomID g = dCreateBox(nullptr, static_cast<double>(b.hi[0] - b.lo[0]), static_cast<double>(b.hi[1] - b.lo[1]),
                         static_cast<double>(b.hi[2] - b.lo[2]));
  dGeomSetPosition(g, static_cast<double>((b.lo[0] + b.hi[0]) / 2), static_cast<double>((b.lo[1] + b.hi[1]) / 2),
                   static_cast<double>((b.lo[2] + b.hi[2]) / 2));
  const graze_plugins::V3 corners[2] = {b.lo, b.hi};
  const int k = cast(g, o, d, reach_of(o, corners, 2), t);
  dGeomDestroy(g);
  return k;
}
int box(const double* o, const double* d, const double* h, int count, double* t) {
  graze_plugins::Box b;
  if (!graze_plugins::as_box(h, count, b)) return GRAZE_NOT_APPLICABLE;
  return box_of(o, d, b, t);
}
int box_family(const double* o, const double* d, const double* lo, const double* hi, double* t) {
  graze_plugins::Box b;
  for (int k = 0; k < 3; ++k) b.lo[k] = lo[k], b.hi[k] = hi[k];
  return box_of(o, d, b, t);
}

int convex(const double* o, const double* d, const double* h, int count, double* t) {
  graze_plugins::Hull hull;
  if (!graze_plugins::as_hull(h, count, hull)) return GRAZE_NOT_APPLICABLE;
  init_thread();
  // ODE wants the planes to contain its geom's origin: the geom sits at the
  // vertices' centroid c, points and planes relative to it.
  graze_plugins::V3 c{0, 0, 0};
  for (const auto& p : hull.points)
    for (int k = 0; k < 3; ++k) c[k] += p[k] / hull.points.size();
  std::vector<dReal> planes, points;
  std::vector<unsigned> polygons;
  unsigned faces = 0;
  for (int i = 0; i < count; ++i) {
    if (hull.faces[i].empty()) continue;  // redundant
    const graze_plugins::V3 n{h[4 * i], h[4 * i + 1], h[4 * i + 2]};
    const long double len = std::sqrt(graze_plugins::dot(n, n));
    for (int k = 0; k < 3; ++k) planes.push_back(static_cast<dReal>(n[k] / len));
    planes.push_back(static_cast<dReal>((-h[4 * i + 3] - graze_plugins::dot(n, c)) / len));  // n·x = distance
    polygons.push_back(static_cast<unsigned>(hull.faces[i].size()));
    polygons.insert(polygons.end(), hull.faces[i].begin(), hull.faces[i].end());
    ++faces;
  }
  for (const auto& p : hull.points)
    for (int k = 0; k < 3; ++k) points.push_back(static_cast<dReal>(p[k] - c[k]));
  dGeomID g = dCreateConvex(nullptr, planes.data(), faces, points.data(), static_cast<unsigned>(hull.points.size()),
                            polygons.data());
  dGeomSetPosition(g, static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2]));
  const int k = cast(g, o, d, reach_of(o, hull.points.data(), hull.points.size()), t, TFrom::depth);
  dGeomDestroy(g);
  return k;
}

struct Mesh {
  std::vector<double> vertices;
  std::vector<dTriIndex> indices;
  dTriMeshDataID data = nullptr;
  dGeomID geom = nullptr;
  double extent = 0;  // the largest |coordinate|, for the ray's length
  int triangles = 0;
};

void* prepare(const double* v, int nv, const long long* tri, int nt) {
  init_thread();
  auto* m = new Mesh;
  m->vertices.assign(v, v + 3 * nv);
  for (double x : m->vertices) m->extent = std::max(m->extent, std::fabs(x));
  m->indices.resize(3 * static_cast<std::size_t>(nt));
  for (int i = 0; i < 3 * nt; ++i) m->indices[i] = static_cast<dTriIndex>(tri[i]);
  m->data = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(m->data, m->vertices.data(), 3 * sizeof(double), nv, m->indices.data(), 3 * nt,
                              3 * sizeof(dTriIndex));
  m->geom = dCreateTriMesh(nullptr, m->data, nullptr, nullptr, nullptr);
  m->triangles = nt;
  return m;
}

int intersect(void* h, const double* o, const double* d, double* t, int* first, int* hits, int max_hits, int* count) {
  init_thread();
  auto* m = static_cast<Mesh*>(h);
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double reach = std::fabs(o[0]) + std::fabs(o[1]) + std::fabs(o[2]) + 3 * m->extent;
  dGeomID ray = dCreateRay(nullptr, 2 * reach + len);
  dGeomRaySet(ray, o[0], o[1], o[2], d[0], d[1], d[2]);
  // Every triangle hit.
  std::vector<dContactGeom> all(static_cast<std::size_t>(std::min(m->triangles, 0xffff)) + 1);
  const int na = dCollide(ray, m->geom, static_cast<int>(all.size() - 1) & 0xffff, all.data(), sizeof(dContactGeom));
  *count = 0;
  for (int i = 0; i < na; ++i) {
    const int tri = all[i].side2 >= 0 ? all[i].side2 : all[i].side1;
    bool seen = false;
    for (int k = 0; k < *count; ++k) seen = seen || hits[k] == tri;
    if (!seen && *count < max_hits) hits[(*count)++] = tri;
  }
  // The closest.
  dGeomRaySetClosestHit(ray, 1);
  dContactGeom contact;
  const int n = dCollide(ray, m->geom, 1, &contact, sizeof contact);
  dGeomDestroy(ray);
  if (n == 0) return GRAZE_MISS;
  const int k = axis_of(d);
  *t = (contact.pos[k] - o[k]) / d[k];
  *first = contact.side2 >= 0 ? contact.side2 : contact.side1;
  return GRAZE_HIT;
}

void release(void* h) {
  auto* m = static_cast<Mesh*>(h);
  dGeomDestroy(m->geom);
  dGeomTriMeshDataDestroy(m->data);
  delete m;
}

}  // namespace

GRAZE_PLUGIN("ode") {
  table.sphere("ray-sphere", "ODE 0.16 dCollide of a ray geom and dCreateSphere (double; t from the contact point)",
               [](const double* o, const double* d, const double* c, double r, double* t) { return sphere(o, d, c, r, t); });
  table.mesh("ray-trimesh", "ODE 0.16 dCollide of a ray geom and dCreateTriMesh (double; closest hit)",
             [](const double* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt); },
             [](void* h, const double* o, const double* d, double* t, int* f, int* hs, int m, int* c) {
               return intersect(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
  table.polyhedron("ray-box", "ODE 0.16 dCollide of a ray geom and dCreateBox (double; boxes only; first surface point)",
                   [](const double* o, const double* d, const double* h, int n, double* t0, double*) {
                     return box(o, d, h, n, t0);
                   },
                   GRAZE_FIRST_SURFACE);
  table.box("ray-box", "ODE 0.16 dCollide of a ray geom and dCreateBox of the box's sides at its centre (first surface point)",
            [](const double* o, const double* d, const double* lo, const double* hi, double* t0, double*) {
              return box_family(o, d, lo, hi, t0);
            },
            GRAZE_FIRST_SURFACE);
  table.polyhedron("ray-convex",
                   "ODE 0.16 dCollide of a ray geom and dCreateConvex (double; unit planes; first surface point)",
                   [](const double* o, const double* d, const double* h, int n, double* t0, double*) {
                     return convex(o, d, h, n, t0);
                   },
                   GRAZE_FIRST_SURFACE);
}
