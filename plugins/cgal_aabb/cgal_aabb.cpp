// plugins/cgal_aabb/cgal_aabb.cpp — CGAL's AABB tree as graze mesh routines:
// what a CGAL user gets from a ray query without an exact-constructions
// kernel.
//
// Calls: per mesh, std::vector<K::Triangle_3> of the mesh's triangles,
// CGAL::AABB_tree<AABB_traits<K, AABB_triangle_primitive<K, iterator>>>
// built at once (tree.build()); per ray, tree.first_intersection(K::Ray_3(o,
// d)) for the first hit and tree.all_intersected_primitives(ray) for every
// triangle hit. K is Exact_predicates_inexact_constructions_kernel (exact
// predicates, so do_intersect and the hit list are exact, but the hit point
// is a double construction) or Simple_cartesian<double> (nothing exact).
//
// Mapping: first_intersection gives a point (or, for a ray in a triangle's
// plane, a segment: its source) and the primitive: the triangle is the
// primitive's index, and t = (p_k − o_k) / d_k along the axis k where |d| is
// largest (one subtraction and one division, in double, on CGAL's point).
// Routines are f64. Left out: Epeck (exact constructions: graze's own
// oracle is the exact answer), other primitives.
//
// Points in polygons: CGAL::bounded_side_2(begin, end, point, traits) on
// each ring (ON_BOUNDED_SIDE, ON_BOUNDARY, ON_UNBOUNDED_SIDE: three-valued,
// GRAZE_BOUNDARY_REPORTED), the rings composed as a polygon with holes is:
// on any ring's boundary is boundary, else inside the outer ring and
// outside every hole. bounded_side_2 wants a simple ring, so a case with a
// fill rule (rings that may self-intersect) is not applicable. Kernels:
// Simple_cartesian<T> in f32, f64 and f80 (its orientation a rounded
// determinant) and Epick in f64 (exact predicates: it should score zero).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <cmath>
#include <iterator>
#include <vector>

#include <graze/plugin.hpp>

namespace {

template <class K>
struct Mesh {
  using Triangle = typename K::Triangle_3;
  using Iterator = typename std::vector<Triangle>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<Triangle> triangles;
  Tree tree;
};

template <class K>
void* prepare(const double* v, int, const long long* tri, int nt) {
  auto* m = new Mesh<K>;
  auto p = [&](long long i) { return typename K::Point_3(v[3 * i], v[3 * i + 1], v[3 * i + 2]); };
  m->triangles.reserve(static_cast<std::size_t>(nt));
  for (int i = 0; i < nt; ++i) m->triangles.emplace_back(p(tri[3 * i]), p(tri[3 * i + 1]), p(tri[3 * i + 2]));
  m->tree.rebuild(m->triangles.begin(), m->triangles.end());
  m->tree.build();  // now, so that queries from several threads only read it
  return m;
}

template <class K>
int intersect(void* h, const double* o, const double* d, double* t, int* first, int* hits, int max_hits, int* count) {
  auto* m = static_cast<Mesh<K>*>(h);
  const typename K::Point_3 origin(o[0], o[1], o[2]);
  const typename K::Ray_3 ray(origin, typename K::Vector_3(d[0], d[1], d[2]));
  std::vector<typename Mesh<K>::Iterator> ids;
  m->tree.all_intersected_primitives(ray, std::back_inserter(ids));
  *count = 0;
  for (const auto& id : ids)
    if (*count < max_hits) hits[(*count)++] = static_cast<int>(id - m->triangles.cbegin());
  const auto x = m->tree.first_intersection(ray);
  if (!x) return GRAZE_MISS;
  typename K::Point_3 p;
  if (const auto* pt = boost::get<typename K::Point_3>(&x->first)) p = *pt;
  else if (const auto* sg = boost::get<typename K::Segment_3>(&x->first)) p = sg->source();
  else return GRAZE_NOT_APPLICABLE;
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(d[i]) > std::fabs(d[k])) k = i;
  *t = (CGAL::to_double(p[k]) - o[k]) / d[k];
  *first = static_cast<int>(x->second - m->triangles.cbegin());
  return GRAZE_HIT;
}

template <class K>
void release(void* h) {
  delete static_cast<Mesh<K>*>(h);
}

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Cartesian = CGAL::Simple_cartesian<double>;

// The point against the rings by bounded_side_2 in kernel K.
template <class K, class T>
int bounded_side(const T* q, const T* xy, const int* sizes, int rings, int rule) {
  if (rule != GRAZE_EVEN_ODD) return GRAZE_NOT_APPLICABLE;
  using P = typename K::Point_2;
  const P point(q[0], q[1]);
  bool inside = false;
  std::vector<P> ring;
  for (int k = 0; k < rings; ++k) {
    ring.clear();
    for (int i = 0; i < sizes[k]; ++i, xy += 2) ring.emplace_back(xy[0], xy[1]);
    const CGAL::Bounded_side b = CGAL::bounded_side_2(ring.begin(), ring.end(), point, K());
    if (b == CGAL::ON_BOUNDARY) return GRAZE_BOUNDARY;
    if (k == 0) inside = b == CGAL::ON_BOUNDED_SIDE;
    else if (b == CGAL::ON_BOUNDED_SIDE) inside = false;
  }
  return inside ? GRAZE_HIT : GRAZE_MISS;
}

}  // namespace

GRAZE_PLUGIN("cgal") {
  const unsigned flags = GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS;
  table.mesh("aabb-epick", "CGAL 5.5 AABB_tree::first_intersection, Exact_predicates_inexact_constructions_kernel",
             [](const double* v, int nv, const long long* t, int nt) { return prepare<Epick>(v, nv, t, nt); },
             [](void* h, const double* o, const double* d, double* t, int* f, int* hs, int m, int* c) {
               return intersect<Epick>(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release<Epick>(h); }, flags);
  table.mesh("aabb-cartesian", "CGAL 5.5 AABB_tree::first_intersection, Simple_cartesian<double>",
             [](const double* v, int nv, const long long* t, int nt) { return prepare<Cartesian>(v, nv, t, nt); },
             [](void* h, const double* o, const double* d, double* t, int* f, int* hs, int m, int* c) {
               return intersect<Cartesian>(h, o, d, t, f, hs, m, c);
             },
             [](void* h) { release<Cartesian>(h); }, flags);
  const unsigned pip = GRAZE_THREAD_SAFE | GRAZE_BOUNDARY_REPORTED;
  table.point_in_polygon("bounded-side-cartesian",
                         "CGAL 5.5 bounded_side_2, Simple_cartesian<T> (rounded orientation); holes composed",
                         [](const auto* q, const auto* xy, const int* n, int rings, int rule) {
                           using T = std::remove_cv_t<std::remove_pointer_t<decltype(q)>>;
                           return bounded_side<CGAL::Simple_cartesian<T>, T>(q, xy, n, rings, rule);
                         },
                         pip);
  table.point_in_polygon("bounded-side-epick",
                         "CGAL 5.5 bounded_side_2, Exact_predicates_inexact_constructions_kernel; holes composed",
                         [](const double* q, const double* xy, const int* n, int rings, int rule) {
                           return bounded_side<Epick, double>(q, xy, n, rings, rule);
                         },
                         pip);
}
