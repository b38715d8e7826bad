// exact/polygon_stage.hpp — what the polygon and mesh oracles' stages
// share (internal to exact/): the integer geometry of a ray and its
// vertices, a polygon prepared and shot, the point located, and each
// stage's entry. exact/polygon.cpp holds the polygon's integer stage and
// oracle, exact/mesh.cpp the mesh's, exact/polygon_filtered.cpp the
// filtered stages of both; exact/polygon_vertices.hpp the validity checks
// written once for integer and double vertices.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "exact/affine.hpp"
#include "exact/integers.hpp"
#include "exact/normals.hpp"
#include "exact/oracle.hpp"
#include "exact/predicates.hpp"
#include "exact/rounding.hpp"
#include "num/vec3.hpp"
#include "exact/filter/decisions.hpp"

namespace graze::exact {
// The filters' decisions of the polygon and mesh stages, counted by name
// (exact/filter/decisions.hpp).
namespace decision {
inline const filter::Decision triangle_cull{"mesh.cull"};  // a mesh triangle the line provably misses (Plücker sides)
inline const filter::Decision triangle_degenerate{"mesh.degenerate"};  // a culled mesh triangle's area provably nonzero
inline const filter::Decision triangle_crossing{"mesh.crossing"};  // a mesh triangle not culled: crossed strictly inside, t signed
inline const filter::Decision mesh_first{"mesh.first"};  // the first of the crossed triangles, its t rounded, its figures
inline const filter::Decision polygon_triangle{"polygon.triangle"};  // a triangle polygon: crossed inside or missed, t signed
inline const filter::Decision polygon_round{"polygon.round"};  // a polygon: t rounded, the cancellation and the grazing
inline const filter::Decision polygon_valid{"polygon.valid"};  // a polygon of 4+ vertices: validity, its normal's dominant axes
inline const filter::Decision polygon_locate{"polygon.locate"};  // a polygon of 4+ vertices: t signed, the plane point inside or outside
}  // namespace decision
}  // namespace graze::exact

namespace graze::exact::polygon_stage {

// Scratch space of n values, on the stack for the small polygons most
// cases have (no heap allocation per case for them).
template <class T, int N = 16>
struct Scratch {
  T local[N];
  std::vector<T> heap;
  T* p;
  explicit Scratch(int n) : p(n <= N ? local : (heap.resize(static_cast<std::size_t>(n)), heap.data())) {}
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  T& operator[](int i) { return p[i]; }
  T* data() { return p; }
};

using Z = mpz_class;
using Z3 = std::array<Z, 3>;

struct ZPoint2 {
  Z x, y;
};

using num::cross3;
using num::dot3;
using num::sub3;



inline bool is_zero(const Z3& a) { return sgn(a[0]) == 0 && sgn(a[1]) == 0 && sgn(a[2]) == 0; }

inline Z orient(const ZPoint2& a, const ZPoint2& b, const ZPoint2& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// The orientation's sign, on integers or (exactly, by CGAL's filtered
// predicates) on doubles: the checks below are written once for both.
inline int orient_sign(const ZPoint2& a, const ZPoint2& b, const ZPoint2& c) { return sgn(orient(a, b, c)); }

inline int orient_sign(const pred::P2& a, const pred::P2& b, const pred::P2& c) { return pred::orientation(a, b, c); }

// The sign of (b − a)·(c − b): negative where the path a → b → c turns back.
inline int turn_dot_sign(const ZPoint2& a, const ZPoint2& b, const ZPoint2& c) {
  return sgn(Z((b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y)));
}

inline int turn_dot_sign(const pred::P2& a, const pred::P2& b, const pred::P2& c) { return -pred::angle(a, b, c); }

template <class T>
bool between(const T& a, const T& b, const T& x) {
  return (a <= x && x <= b) || (b <= x && x <= a);
}

// c on the closed segment [a, b], given orient(a, b, c) = 0.
template <class P>
bool on_segment(const P& a, const P& b, const P& c) {
  return between(a.x, b.x, c.x) && between(a.y, b.y, c.y);
}

// Closed segments [a, b] and [c, d] meet.
template <class P>
bool segments_meet(const P& a, const P& b, const P& c, const P& d) {
  const int o1 = orient_sign(a, b, c), o2 = orient_sign(a, b, d), o3 = orient_sign(c, d, a), o4 = orient_sign(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) || (o3 == 0 && on_segment(c, d, a)) ||
         (o4 == 0 && on_segment(c, d, b));
}

// The scaled integer geometry of a ray and a set of vertices: the points
// (o and the vertices) are integers times 2^E, the direction u times 2^Eu,
// each exponent common to its own inputs — the direction's scale does not
// touch the points' integers (a direction 1 ulp off an axis has a
// subnormal component: over one exponent every coordinate would be 1 100
// bits). Every sign the
// exact stages take is homogeneous in u, the plane point o q + u p is in
// the points' units, and t = (p/q) 2^(E − Eu) (round_t). A vertex becomes
// integers only when it is first used (a mesh's culled triangles never pay
// for it).
struct ScaledGeometry {
  Z3 o, u;
  long E = 0, Eu = 0;
  const std::array<double, 3>* src = nullptr;
  mutable std::vector<std::optional<Z3>> cache;
  // A large indexed mesh's vertices, by index (a slot per vertex would cost
  // every ray the whole mesh); a node's value does not move either.
  bool sparse = false;
  mutable std::unordered_map<long long, Z3> sparse_cache;
  const Z3& vertex(long long i) const {
    if (sparse) {
      auto [it, made] = sparse_cache.try_emplace(i);
      if (made) it->second = Z3{detail::scaled(src[i][0], E), detail::scaled(src[i][1], E), detail::scaled(src[i][2], E)};
      return it->second;
    }
    auto& c = cache[static_cast<std::size_t>(i)];
    if (!c) c = Z3{detail::scaled(src[i][0], E), detail::scaled(src[i][1], E), detail::scaled(src[i][2], E)};
    return *c;
  }
};

ScaledGeometry scale_all(const double o[3], const double d[3], const std::array<double, 3>* vs, int n);
// The same over an index's vertices: their common exponent taken from it
// (the same E as scale_all's), the vertices cached sparsely.
ScaledGeometry scale_indexed(const double o[3], const double d[3], const MeshIndex& index);
// Under a transform (exact/affine.hpp): the model path's ray adj(o − b),
// adj d against the vertices det·v, or the world path's ray against A v + b.
ScaledGeometry scale_transformed(const double o[3], const double d[3], const std::array<double, 3>* vs, int n,
                         const detail::ExactAffine& X, Space space);

inline int dominant_axis(const Z3& n) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (abs(n[i]) > abs(n[k])) k = i;
  return k;
}

inline ZPoint2 project(const Z3& p, int k) { return k == 0 ? ZPoint2{p[1], p[2]} : k == 1 ? ZPoint2{p[2], p[0]} : ZPoint2{p[0], p[1]}; }

// Where the plane point lies, for a polygon given by its projected vertices
// and the projected point P q (all over the common factor q).
struct Location {
  PolygonVerdict verdict = PolygonVerdict::miss;
  int index = -1;
};

inline double to_d(const Z& num, const Z& den) { return detail::ratio_rn(num, den); }

// A polygon's validity, normal and projection, on any exact representation
// of its vertices: K gives the vertex count n and
//   same(i, j)        vertices i and j coincide
//   plane_triple()    the first k ≥ 2 with v0, v1, vk not collinear (−1: none)
//   off_plane(i)      vertex i is off the plane of v0, v1 and that vk
//   plane_axis()      the dominant axis of (v1 − v0) × (vk − v0)
//   newell(N)         Newell's normal N, its dominant axis (the first of
//                     equal magnitudes; for a triangle the cross product)
//   proj(i, axis)     vertex i projected along the axis (a point with
//                     ordered .x, .y, and orient_sign, turn_dot_sign)
// where plane_axis and newell return −1 for a zero vector and −2 when they
// cannot decide (the double-word representation's bounds): the result is
// then `undecided`, and only the integer representation, which always
// decides, answers.
template <class P2, class N3>
struct PreparedOf {
  std::string error;
  N3 normal;
  int axis = 2;
  std::vector<P2> proj;
  bool convex = false;
  bool undecided = false;
};

using Prepared = PreparedOf<ZPoint2, Z3>;

// The ray against a prepared polygon: the plane parameter p / q (q > 0) and
// where the point lies.
struct PlaneHit {
  PolygonVerdict verdict = PolygonVerdict::miss;
  int where = -1;
  bool has_t = false;
  Z p, q;
  double cancellation = std::numeric_limits<double>::quiet_NaN();
  double grazing = std::numeric_limits<double>::quiet_NaN();
};

// Some of a mesh's triangles by position: a list's (ascending), or all
// of them (list = nullptr).
struct TriangleRange {
  const int* list = nullptr;
  int size = 0;
  int operator[](int k) const { return list ? list[k] : k; }
};
// The triangles that may have mesh vertex vtx, ascending: the index's list,
// or every triangle. The caller tests each for vtx either way.
inline TriangleRange triangles_at(const MeshInput& in, long long vtx) {
  if (!in.index) return {nullptr, in.triangle_count};
  const int b = in.index->at_start[vtx], e = in.index->at_start[vtx + 1];
  return {in.index->at.data() + b, e - b};
}

// The link of mesh vertex vtx — the opposite edges x → y of the triangles
// around it, in triangle order — where every one of those triangles faces
// the same way along the ray (`face(x, y)`: the sign of (x − V)·((y − V) ×
// u), nonzero and one sign, which `sign` returns) and the link is one
// cycle: 1; 0 where not; 2 where `face` could not tell (2).
template <class Face>
int vertex_link(const MeshInput& in, long long vtx, Face face, std::vector<std::pair<long long, long long>>& link,
                int& sign) {
  sign = 0;
  const TriangleRange around = triangles_at(in, vtx);
  for (int n = 0; n < around.size; ++n) {
    const auto& t = in.triangles[around[n]];
    for (int j = 0; j < 3; ++j)
      if (t[j] == vtx) {
        const long long x = t[(j + 1) % 3], y = t[(j + 2) % 3];
        const int o = face(x, y);
        if (o == 2) return 2;
        if (o == 0 || (sign != 0 && o != sign)) return 0;
        sign = o;
        link.push_back({x, y});
      }
  }
  if (link.size() < 3) return 0;
  for (const auto& e : link) {  // one cycle: every start is exactly one end
    int ends = 0;
    for (const auto& f : link) ends += f.second == e.first;
    if (ends != 1) return 0;
  }
  return 1;
}

// The polygon's integer stage (exact/polygon.cpp).
Normal face_normal(const Z3& N, const detail::ExactAffine* X, Space space, unsigned formats);
void round_t(const ScaledGeometry& s, const Z& p, const Z& q, unsigned formats, Rounded& t, ExactRealPtr& t_exact);
std::vector<Z3> all_vertices(const ScaledGeometry& s);
Location locate(const std::vector<ZPoint2>& poly, const ZPoint2& pq, const Z& q);
double grazing_of(const std::array<double, 2>* poly, int n, double px, double py, bool inside);
double grazing_of(const std::vector<ZPoint2>& poly, const ZPoint2& pq, const Z& q, bool inside);
Prepared prepare(const std::vector<Z3>& v);
Prepared prepare_valid(const std::vector<Z3>& v, bool convex);
PlaneHit shoot(const ScaledGeometry& s, const std::vector<Z3>& v, const Prepared& pr);
bool quick_triangle(const ScaledGeometry& s, const Z3* v[3], const int known[3], PlaneHit& sh);
void annotate(const ScaledGeometry& s, const std::vector<Z3>& v, const Prepared& pr, PlaneHit& sh);
bool in_plane_ray_meets(const ScaledGeometry& s, const Prepared& pr);

// The mesh's integer stage (exact/mesh.cpp).
int edge_thirds(const MeshInput& in, std::pair<long long, long long> e, long long third[2]);
bool vertex_on_border(const MeshInput& in, long long vtx);
bool vertex_crossing(const MeshInput& in, const ScaledGeometry& s, long long vtx);

// The filtered stages (exact/polygon_filtered.cpp): each answers a case
// whole, or returns false and the exact stage answers.
bool filtered_triangle(const PolygonInput& in, unsigned formats, PolygonResult& out);
// `valid_convex`: where the filtered stage found the polygon valid, whether
// it is convex (the exact stage then needs none of the checks again).
bool filtered_polygon(const PolygonInput& in, unsigned formats, PolygonResult& out,
                      std::optional<bool>& valid_convex);
bool valid_by_doubles(const std::array<double, 3>* vertices, int count, std::string* error, bool& decided);
// `tried`: the triangles to try, ascending (an index's candidates), or
// nullptr for all; `sides` are given in that order.
bool filtered_mesh(const MeshInput& in, const std::vector<int>* tried, unsigned formats, MeshResult& r,
                   std::vector<std::array<int, 3>>& sides);

}  // namespace graze::exact::polygon_stage
