// plugins/vtk/vtk.cpp — VTK 9.1 (Debian's libvtk9-dev), the ray casts of
// ParaView, 3D Slicer and PyVista, as graze mesh routines.
//
// Calls: per mesh (prepare) a vtkPolyData of the vertices (vtkPoints in
// double) and one triangle cell each, given to a locator by SetDataSet and
// built by BuildLocator: vtkOBBTree, vtkCellLocator, vtkStaticCellLocator or
// vtkModifiedBSPTree. Per ray the locator's first-hit query,
//   IntersectWithLine(p1, p2, tol, t, x, pcoords, subId, cellId, cell),
// its cellId the triangle hit. `tol` is the distance within which
// VTK's triangle test (vtkTriangle::IntersectWithLine) takes the line to
// meet a triangle it misses: the routines sweep it, relative to the model's
// size (its bounding box's diagonal) — tol-0 (pyvista's default before its
// #8698), tol-1e-12, tol-1e-9, tol-1e-6 and tol-1e-3 — the trade the
// pyvista and pymskt reports describe: too small and a ray through a shared
// edge misses both triangles, too large and a ray beside the mesh hits.
// vtk.obbtree-all is vtkOBBTree's every-hit query IntersectWithLine(p1, p2,
// points, cellIds) at the tree's own Tolerance as constructed (vtkLocator's
// default, what pymskt's #42 met): the hits sorted along the line, the first
// the answer; its t is the first point's (x − o)·d / d·d (that query gives
// points, not parameters: one more rounding), every cell reported.
//
// Mapping: VTK intersects segments: p1 = o, p2 = o + L d with L twice the
// farthest vertex's distance (in units of |d|) plus one, so that every hit
// t >= 0 is inside; graze's t = t_segment · L. VTK works in double: f64.
// The environment variable GRAZE_VTK_SEGMENT_SCALE (a number >= 1, read
// once) multiplies every L, so that the length's effect can be measured
// (docs/measure/library-vtk-segment.sh): VTK's parameter along a longer
// segment is a smaller number, and its tolerance and t are relative to it.
// vtk.obbtree-all-tol-X are the every-hit query with the tree's own
// Tolerance (SetTolerance, before BuildLocator) set to X of the model's
// size, X swept as for the first-hit routines.
//
// Single primitives, each on the segment o → o + L d (L from the
// primitive's farthest point as above; t = t_segment · L):
//   polygon/vtk.triangle       vtkTriangle::IntersectWithLine(p1, p2, tol = 0, ...) on a
//                              polygon of three vertices (others: not applicable);
//   polygon/vtk.polygon        vtkPolygon::IntersectWithLine(p1, p2, tol = 0, ...);
//   plane/vtk.plane            vtkPlane::IntersectWithLine(p1, p2, n, p0, t, x) with
//                              n = (a, b, c) and p0 = −d n / n·n (rounded: the
//                              plane as VTK takes it, a normal and a point), on
//                              a segment 2^64 times longer (a plane has no far
//                              side: a near-parallel ray meets it far away);
//   box/vtk.intersect-box      vtkBox::IntersectBox(bounds, o, L d, coord, t): the
//                              first surface point; from inside it answers the
//                              origin itself (t = 0), not the exit: GRAZE_NO_INSIDE;
//   point-in-polygon/vtk.point-in-polygon  vtkPolygon::PointInPolygon(x, n, pts,
//                              bounds, normal (0, 0, 1)) on each ring at z = 0,
//                              holes by parity (inside the outer ring and no
//                              hole); VTK states nothing on the boundary (and
//                              answers −1 for a degenerate ring: not applicable).
#include <vtkCellArray.h>
#include <vtkCellLocator.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkModifiedBSPTree.h>
#include <vtkNew.h>
#include <vtkOBBTree.h>
#include <vtkBox.h>
#include <vtkPlane.h>
#include <vtkPoints.h>
#include <vtkPolygon.h>
#include <vtkTriangle.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <graze/plugin.hpp>

namespace {

enum Kind { kObb, kCell, kStatic, kBsp };
constexpr double kTolerances[] = {0, 1e-12, 1e-9, 1e-6, 1e-3};

struct Mesh {
  vtkSmartPointer<vtkPolyData> data;
  vtkSmartPointer<vtkAbstractCellLocator> locator;
  vtkSmartPointer<vtkGenericCell> cell;
  double far = 0;   // the farthest vertex's distance from the origin
  double size = 0;  // the bounding box's diagonal
};

vtkSmartPointer<vtkAbstractCellLocator> locator_of(Kind k) {
  switch (k) {
    case kObb: return vtkSmartPointer<vtkOBBTree>::New();
    case kCell: return vtkSmartPointer<vtkCellLocator>::New();
    case kStatic: return vtkSmartPointer<vtkStaticCellLocator>::New();
    case kBsp: return vtkSmartPointer<vtkModifiedBSPTree>::New();
  }
  return nullptr;
}

// GRAZE_VTK_SEGMENT_SCALE, or 1 where it is not set or not a number >= 1.
double segment_scale() {
  static const double scale = [] {
    const char* e = std::getenv("GRAZE_VTK_SEGMENT_SCALE");
    if (!e) return 1.0;
    char* end = nullptr;
    const double x = std::strtod(e, &end);
    return end != e && *end == 0 && x >= 1 && std::isfinite(x) ? x : 1.0;
  }();
  return scale;
}

void* prepare(const double* v, int nv, const long long* tri, int nt, Kind k, double tree_tolerance = -1) {
  auto* m = new Mesh;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(nv);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < nv; ++i) {
    points->SetPoint(i, v + 3 * i);
    m->far = std::max(m->far, std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]));
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], v[3 * i + c]), hi[c] = std::max(hi[c], v[3 * i + c]);
  }
  m->size = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  vtkNew<vtkCellArray> cells;
  for (int i = 0; i < nt; ++i) {
    const vtkIdType ids[3] = {tri[3 * i], tri[3 * i + 1], tri[3 * i + 2]};
    cells->InsertNextCell(3, ids);
  }
  m->data = vtkSmartPointer<vtkPolyData>::New();
  m->data->SetPoints(points);
  m->data->SetPolys(cells);
  m->locator = locator_of(k);
  if (tree_tolerance >= 0) m->locator->SetTolerance(tree_tolerance * m->size);
  m->locator->SetDataSet(m->data);
  m->locator->BuildLocator();
  m->cell = vtkSmartPointer<vtkGenericCell>::New();
  return m;
}

// The segment o → o + L d every hit at t >= 0 lies in.
double segment_length(const Mesh& m, const double* o, const double* d) {
  const double lo = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]), ld = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return segment_scale() * (2 * (lo + m.far) / ld + 1);
}

int first_hit(void* h, const double* o, const double* d, double* t, int* tri, double relative_tol) {
  auto* m = static_cast<Mesh*>(h);
  const double L = segment_length(*m, o, d);
  const double p2[3] = {o[0] + L * d[0], o[1] + L * d[1], o[2] + L * d[2]};
  double s = 0, x[3], pcoords[3];
  int sub = 0;
  vtkIdType cell = -1;
  if (!m->locator->IntersectWithLine(o, p2, relative_tol * m->size, s, x, pcoords, sub, cell, m->cell)) return GRAZE_MISS;
  *t = s * L;
  *tri = static_cast<int>(cell);
  return GRAZE_HIT;
}

int every_hit(void* h, const double* o, const double* d, double* t, int* tri, int* hits, int max_hits, int* count) {
  auto* m = static_cast<Mesh*>(h);
  const double L = segment_length(*m, o, d);
  const double p2[3] = {o[0] + L * d[0], o[1] + L * d[1], o[2] + L * d[2]};
  vtkNew<vtkPoints> points;
  vtkNew<vtkIdList> ids;
  *count = 0;
  static_cast<vtkOBBTree*>(m->locator.Get())->IntersectWithLine(o, p2, points, ids);
  for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i) {
    const int c = static_cast<int>(ids->GetId(i));
    if (std::find(hits, hits + *count, c) == hits + *count && *count < max_hits) hits[(*count)++] = c;
  }
  if (points->GetNumberOfPoints() == 0) return GRAZE_MISS;
  double x[3];
  points->GetPoint(0, x);
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  *t = ((x[0] - o[0]) * d[0] + (x[1] - o[1]) * d[1] + (x[2] - o[2]) * d[2]) / dd;
  *tri = static_cast<int>(ids->GetId(0));
  return GRAZE_HIT;
}

void release(void* h) { delete static_cast<Mesh*>(h); }

// ---- single primitives

double norm(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
// The segment length for a primitive whose points are within `far` of the origin.
double length_for(double far, const double* o, const double* d) {
  return segment_scale() * (2 * (norm(o) + far) / norm(d) + 1);
}

int polygon_hit(const double* o, const double* d, const double* v, int n, double* t, bool triangle_only) {
  if (triangle_only && n != 3) return GRAZE_NOT_APPLICABLE;
  double far = 0;
  for (int i = 0; i < n; ++i) far = std::max(far, norm(v + 3 * i));
  const double L = length_for(far, o, d);
  const double p2[3] = {o[0] + L * d[0], o[1] + L * d[1], o[2] + L * d[2]};
  vtkSmartPointer<vtkCell> cell;
  if (triangle_only) cell = vtkSmartPointer<vtkTriangle>::New();
  else cell = vtkSmartPointer<vtkPolygon>::New();
  cell->GetPointIds()->SetNumberOfIds(n);
  cell->GetPoints()->SetNumberOfPoints(n);
  for (int i = 0; i < n; ++i) {
    cell->GetPointIds()->SetId(i, i);
    cell->GetPoints()->SetPoint(i, v + 3 * i);
  }
  double s = 0, x[3], pcoords[3];
  int sub = 0;
  double p1[3] = {o[0], o[1], o[2]};
  if (!cell->IntersectWithLine(p1, p2, 0.0, s, x, pcoords, sub)) return GRAZE_MISS;
  *t = s * L;
  return GRAZE_HIT;
}

int plane_hit(const double* o, const double* d, const double* q, double* t) {
  double n[3] = {q[0], q[1], q[2]};
  const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  if (nn == 0) return GRAZE_NOT_APPLICABLE;
  double p0[3] = {-q[3] * n[0] / nn, -q[3] * n[1] / nn, -q[3] * n[2] / nn};
  // A plane has no farthest point: a ray at 2^-k to it meets it 2^k of its
  // height away. The segment reaches 2^64 times the scene's size (a hit
  // beyond is missed: stated), VTK's parameter along it is t / L.
  const double L = 0x1p64 * length_for(norm(p0), o, d);
  double p1[3] = {o[0], o[1], o[2]}, p2[3] = {o[0] + L * d[0], o[1] + L * d[1], o[2] + L * d[2]}, s = 0, x[3];
  if (!vtkPlane::IntersectWithLine(p1, p2, n, p0, s, x)) return GRAZE_MISS;
  *t = s * L;
  return GRAZE_HIT;
}

int box_hit(const double* o, const double* d, const double* lo, const double* hi, double* t0) {
  double bounds[6] = {lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]};
  const double far = std::max(norm(lo), norm(hi));
  const double L = length_for(far, o, d);
  double origin[3] = {o[0], o[1], o[2]}, dir[3] = {L * d[0], L * d[1], L * d[2]}, coord[3], s = 0;
  if (!vtkBox::IntersectBox(bounds, origin, dir, coord, s)) return GRAZE_MISS;
  *t0 = s * L;
  return GRAZE_HIT;
}

int point_in_polygon(const double* q, const double* xy, const int* sizes, int rings, int rule) {
  if (rule != GRAZE_EVEN_ODD) return GRAZE_NOT_APPLICABLE;
  double x[3] = {q[0], q[1], 0}, normal[3] = {0, 0, 1};
  bool inside = false;
  std::vector<double> pts;
  for (int k = 0; k < rings; xy += 2 * sizes[k], ++k) {
    pts.assign(3 * static_cast<std::size_t>(sizes[k]), 0.0);
    double bounds[6] = {INFINITY, -INFINITY, INFINITY, -INFINITY, 0, 0};
    for (int i = 0; i < sizes[k]; ++i) {
      pts[3 * i] = xy[2 * i], pts[3 * i + 1] = xy[2 * i + 1];
      bounds[0] = std::min(bounds[0], xy[2 * i]), bounds[1] = std::max(bounds[1], xy[2 * i]);
      bounds[2] = std::min(bounds[2], xy[2 * i + 1]), bounds[3] = std::max(bounds[3], xy[2 * i + 1]);
    }
    const int r = vtkPolygon::PointInPolygon(x, sizes[k], pts.data(), bounds, normal);
    if (r < 0) return GRAZE_NOT_APPLICABLE;
    if (r == 1) inside = !inside;
  }
  return inside ? GRAZE_HIT : GRAZE_MISS;
}

const char* kNames[] = {"obbtree", "cell-locator", "static-cell-locator", "bsp-tree"};
const char* kClasses[] = {"vtkOBBTree", "vtkCellLocator", "vtkStaticCellLocator", "vtkModifiedBSPTree"};
const char* kTolNames[] = {"0", "1e-12", "1e-9", "1e-6", "1e-3"};

template <int K, int T> void add(graze::plugin::Table& table) {
  static const std::string name = std::string(kNames[K]) + "-tol-" + kTolNames[T];
  static const std::string about = std::string("VTK 9.1 ") + kClasses[K] +
                                   "::IntersectWithLine(p1, p2, tol, ...), the first hit, tol = " + kTolNames[T] +
                                   " of the model's size (a segment o + [0, L] d; t = t_segment * L)";
  table.mesh(name.c_str(), about.c_str(),
             [](const double* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt, Kind(K)); },
             [](void* h, const double* o, const double* d, double* t, int* f, int*, int, int* c) {
               *c = 0;
               return first_hit(h, o, d, t, f, kTolerances[T]);
             },
             [](void* h) { release(h); });
}
template <int K> void add_sweep(graze::plugin::Table& table) {
  add<K, 0>(table), add<K, 1>(table), add<K, 2>(table), add<K, 3>(table), add<K, 4>(table);
}
// vtkOBBTree's every-hit query at its own Tolerance = kTolerances[T] of the model's size.
template <int T> void add_every_hit(graze::plugin::Table& table) {
  static const std::string name = std::string("obbtree-all-tol-") + kTolNames[T];
  static const std::string about = std::string("VTK 9.1 vtkOBBTree::IntersectWithLine(p1, p2, points, cellIds), the "
                                               "tree's Tolerance = ") +
                                   kTolNames[T] + " of the model's size: every hit, the first the answer";
  table.mesh(name.c_str(), about.c_str(),
             [](const double* v, int nv, const long long* tri, int nt) {
               return prepare(v, nv, tri, nt, kObb, kTolerances[T]);
             },
             [](void* h, const double* o, const double* d, double* t, int* f, int* hs, int m, int* c) {
               return every_hit(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
}

}  // namespace

GRAZE_PLUGIN("vtk") {
  add_sweep<kObb>(table);
  add_sweep<kCell>(table);
  add_sweep<kStatic>(table);
  add_sweep<kBsp>(table);
  table.mesh("obbtree-all",
             "VTK 9.1 vtkOBBTree::IntersectWithLine(p1, p2, points, cellIds) at the tree's default Tolerance: every hit, "
             "the first the answer (t from its point)",
             [](const double* v, int nv, const long long* tri, int nt) { return prepare(v, nv, tri, nt, kObb); },
             [](void* h, const double* o, const double* d, double* t, int* f, int* hs, int m, int* c) {
               return every_hit(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release(h); }, GRAZE_REPORTS_HITS);
  add_every_hit<0>(table), add_every_hit<1>(table), add_every_hit<2>(table), add_every_hit<3>(table),
      add_every_hit<4>(table);
  table.polygon("triangle", "VTK 9.1 vtkTriangle::IntersectWithLine(p1, p2, tol = 0, ...) (three vertices only)",
                [](const double* o, const double* d, const double* v, int n, double* t) { return polygon_hit(o, d, v, n, t, true); });
  table.polygon("polygon", "VTK 9.1 vtkPolygon::IntersectWithLine(p1, p2, tol = 0, ...)",
                [](const double* o, const double* d, const double* v, int n, double* t) { return polygon_hit(o, d, v, n, t, false); });
  table.plane("plane", "VTK 9.1 vtkPlane::IntersectWithLine(p1, p2, n, p0, t, x), p0 = -d n / n.n",
              [](const double* o, const double* d, const double* q, double* t) { return plane_hit(o, d, q, t); });
  table.box("intersect-box", "VTK 9.1 vtkBox::IntersectBox(bounds, o, L d, coord, t) (first surface point)",
            [](const double* o, const double* d, const double* lo, const double* hi, double* t0, double*) {
              return box_hit(o, d, lo, hi, t0);
            },
            GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE);
  table.point_in_polygon("point-in-polygon", "VTK 9.1 vtkPolygon::PointInPolygon on each ring at z = 0, holes by parity",
                         [](const double* q, const double* xy, const int* n, int rings, int rule) {
                           return point_in_polygon(q, xy, n, rings, rule);
                         });
}
