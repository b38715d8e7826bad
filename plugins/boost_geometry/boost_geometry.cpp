// plugins/boost_geometry/boost_geometry.cpp — Boost.Geometry's point in
// polygon (Debian's libboost-dev 1.74, header-only) as graze
// point-in-polygon routines.
//
// Calls: the rings into bg::model::polygon<bg::model::d2::point_xy<T>> (outer
// ring, then each hole as an inner ring), bg::correct(polygon) — which
// Boost's documentation asks of user data: it orients and closes the
// rings as the type declares (clockwise, closed), by the sign of an area
// in T — then bg::within(point, polygon) (the interior: a boundary point is
// outside, GRAZE_BOUNDARY_OPEN) or bg::covered_by(point, polygon) (the
// closure: a boundary point is inside, GRAZE_BOUNDARY_CLOSED), with the
// default strategy (the winding strategy for Cartesian points). f32, f64
// and f80. A case with a fill rule (rings that may self-intersect) is not
// applicable: Boost's polygons are simple by definition.
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <graze/plugin.hpp>

namespace {

namespace bg = boost::geometry;

template <class T>
bg::model::polygon<bg::model::d2::point_xy<T>> polygon_of(const T* xy, const int* sizes, int rings) {
  bg::model::polygon<bg::model::d2::point_xy<T>> p;
  p.inners().resize(static_cast<std::size_t>(rings > 0 ? rings - 1 : 0));
  for (int k = 0; k < rings; ++k) {
    auto& ring = k == 0 ? p.outer() : p.inners()[static_cast<std::size_t>(k - 1)];
    for (int i = 0; i < sizes[k]; ++i, xy += 2) ring.emplace_back(xy[0], xy[1]);
  }
  bg::correct(p);
  return p;
}

template <bool Closed, class T>
int locate(const T* q, const T* xy, const int* sizes, int rings, int rule) {
  if (rule != GRAZE_EVEN_ODD) return GRAZE_NOT_APPLICABLE;
  const auto p = polygon_of(xy, sizes, rings);
  const bg::model::d2::point_xy<T> point(q[0], q[1]);
  const bool in = Closed ? bg::covered_by(point, p) : bg::within(point, p);
  return in ? GRAZE_HIT : GRAZE_MISS;
}

}  // namespace

GRAZE_PLUGIN("boost") {
  table.point_in_polygon("within", "Boost.Geometry 1.74 within(point, polygon) after correct(): the interior",
                         [](const auto* q, const auto* xy, const int* n, int rings, int rule) {
                           return locate<false>(q, xy, n, rings, rule);
                         },
                         GRAZE_THREAD_SAFE | GRAZE_BOUNDARY_OPEN);
  table.point_in_polygon("covered-by", "Boost.Geometry 1.74 covered_by(point, polygon) after correct(): the closure",
                         [](const auto* q, const auto* xy, const int* n, int rings, int rule) {
                           return locate<true>(q, xy, n, rings, rule);
                         },
                         GRAZE_THREAD_SAFE | GRAZE_BOUNDARY_CLOSED);
}
