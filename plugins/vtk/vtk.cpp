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
// Omitted so far: the single primitives (vtkTriangle, vtkPolygon, vtkPlane,
// vtkBox::IntersectBox, vtkPolygon::PointInPolygon).
#include <vtkCellArray.h>
#include <vtkCellLocator.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkModifiedBSPTree.h>
#include <vtkNew.h>
#include <vtkOBBTree.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>

#include <algorithm>
#include <cmath>
#include <string>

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

void* prepare(const double* v, int nv, const long long* tri, int nt, Kind k) {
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
  m->locator->SetDataSet(m->data);
  m->locator->BuildLocator();
  m->cell = vtkSmartPointer<vtkGenericCell>::New();
  return m;
}

// The segment o → o + L d every hit at t >= 0 lies in.
double segment_length(const Mesh& m, const double* o, const double* d) {
  const double lo = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]), ld = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return 2 * (lo + m.far) / ld + 1;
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
}
