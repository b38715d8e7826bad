// plugins/geos/geos.cpp — GEOS, the geometry engine under PostGIS, shapely
// and QGIS, as graze point-in-polygon routines, through its C API (Debian's
// libgeos-dev 3.11 ships that API alone; it is also the one shapely and
// PostGIS call).
//
// Calls: the rings into GEOSGeom_createPolygon_r (the outer ring the shell,
// each further ring a hole; every ring closed by repeating its first vertex,
// as GEOS asks), the point by GEOSGeom_createPointFromXY_r, then
//   geos.prepared-contains  GEOSPreparedContains_r(GEOSPrepare_r(polygon), point):
//                           the prepared-geometry path (an indexed locator,
//                           IndexedPointInAreaLocator, built once per
//                           polygon), the interior — a boundary point is
//                           outside (GRAZE_BOUNDARY_OPEN);
//   geos.prepared-covers    GEOSPreparedCovers_r: the closure (GRAZE_BOUNDARY_CLOSED);
//   geos.relate             GEOSRelate_r(point, polygon), the DE-9IM matrix
//                           without preparation: the point's interior meets
//                           the polygon's interior (inside) or its boundary
//                           (boundary), else outside (GRAZE_BOUNDARY_REPORTED).
// The prepared polygon is kept per thread while the cases' rings are the
// same (compared value by value), as a user prepares a polygon once and
// queries many points; its building is timed with the case that builds it.
// f64 only (GEOS's coordinates are doubles). A case with a fill rule (rings
// that may self-intersect) is not applicable: GEOS's polygons are valid by
// contract. A GEOS exception (the C API's return 2) is not an answer: the
// routine aborts, so the case is a crash finding that names it.
#include <geos_c.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include <graze/plugin.hpp>

namespace {

void quiet(const char*, void*) {}

// One thread's GEOS context and the polygon it prepared last.
struct Engine {
  GEOSContextHandle_t ctx = GEOS_init_r();
  std::vector<double> xy;
  std::vector<int> sizes;
  GEOSGeometry* polygon = nullptr;
  const GEOSPreparedGeometry* prepared = nullptr;

  Engine() {
    GEOSContext_setErrorMessageHandler_r(ctx, quiet, nullptr);
    GEOSContext_setNoticeMessageHandler_r(ctx, quiet, nullptr);
  }
  ~Engine() {
    drop();
    GEOS_finish_r(ctx);
  }
  void drop() {
    if (prepared) GEOSPreparedGeom_destroy_r(ctx, prepared);
    if (polygon) GEOSGeom_destroy_r(ctx, polygon);
    prepared = nullptr, polygon = nullptr;
  }
  GEOSGeometry* ring(const double* v, int n) {
    GEOSCoordSequence* s = GEOSCoordSeq_create_r(ctx, static_cast<unsigned>(n) + 1, 2);
    if (!s) std::abort();
    for (int i = 0; i <= n; ++i) {
      const double* p = v + 2 * (i % n);
      if (!GEOSCoordSeq_setXY_r(ctx, s, static_cast<unsigned>(i), p[0], p[1])) std::abort();
    }
    GEOSGeometry* g = GEOSGeom_createLinearRing_r(ctx, s);  // takes s
    if (!g) std::abort();
    return g;
  }
  // The polygon of these rings, built (and prepared) unless it is the last one.
  void use(const double* v, const int* n, int rings) {
    std::size_t total = 0;
    for (int k = 0; k < rings; ++k) total += 2 * static_cast<std::size_t>(n[k]);
    if (polygon && sizes.size() == static_cast<std::size_t>(rings) && xy.size() == total &&
        std::equal(sizes.begin(), sizes.end(), n) && std::memcmp(xy.data(), v, total * sizeof(double)) == 0)
      return;
    drop();
    xy.assign(v, v + total);
    sizes.assign(n, n + rings);
    GEOSGeometry* shell = ring(v, n[0]);
    std::vector<GEOSGeometry*> holes;
    const double* at = v + 2 * n[0];
    for (int k = 1; k < rings; at += 2 * n[k], ++k) holes.push_back(ring(at, n[k]));
    polygon = GEOSGeom_createPolygon_r(ctx, shell, holes.data(), static_cast<unsigned>(holes.size()));
    if (!polygon) std::abort();
    prepared = GEOSPrepare_r(ctx, polygon);
    if (!prepared) std::abort();
  }
};

Engine& engine() {
  thread_local Engine e;
  return e;
}

enum class Ask { contains, covers, relate };

int locate(Ask ask, const double* q, const double* xy, const int* sizes, int rings, int rule) {
  if (rule != GRAZE_EVEN_ODD || rings < 1) return GRAZE_NOT_APPLICABLE;
  Engine& e = engine();
  e.use(xy, sizes, rings);
  GEOSGeometry* point = GEOSGeom_createPointFromXY_r(e.ctx, q[0], q[1]);
  if (!point) std::abort();
  int out;
  if (ask == Ask::relate) {
    char* m = GEOSRelate_r(e.ctx, point, e.polygon);
    if (!m || std::strlen(m) != 9) std::abort();
    out = m[0] != 'F' ? GRAZE_HIT : m[1] != 'F' ? GRAZE_BOUNDARY : GRAZE_MISS;
    GEOSFree_r(e.ctx, m);
  } else {
    const char r = ask == Ask::contains ? GEOSPreparedContains_r(e.ctx, e.prepared, point)
                                        : GEOSPreparedCovers_r(e.ctx, e.prepared, point);
    if (r != 0 && r != 1) std::abort();
    out = r ? GRAZE_HIT : GRAZE_MISS;
  }
  GEOSGeom_destroy_r(e.ctx, point);
  return out;
}

}  // namespace

GRAZE_PLUGIN("geos") {
  table.point_in_polygon("prepared-contains", "GEOS 3.11 GEOSPreparedContains_r(prepared polygon, point): the interior",
                         [](const double* q, const double* xy, const int* n, int rings, int rule) {
                           return locate(Ask::contains, q, xy, n, rings, rule);
                         },
                         GRAZE_THREAD_SAFE | GRAZE_BOUNDARY_OPEN);
  table.point_in_polygon("prepared-covers", "GEOS 3.11 GEOSPreparedCovers_r(prepared polygon, point): the closure",
                         [](const double* q, const double* xy, const int* n, int rings, int rule) {
                           return locate(Ask::covers, q, xy, n, rings, rule);
                         },
                         GRAZE_THREAD_SAFE | GRAZE_BOUNDARY_CLOSED);
  table.point_in_polygon("relate", "GEOS 3.11 GEOSRelate_r(point, polygon), the DE-9IM matrix: inside, boundary or outside",
                         [](const double* q, const double* xy, const int* n, int rings, int rule) {
                           return locate(Ask::relate, q, xy, n, rings, rule);
                         },
                         GRAZE_THREAD_SAFE | GRAZE_BOUNDARY_REPORTED);
}
