// exact/point_in_polygon.cpp — exact/point_in_polygon.hpp: the crossing
// number and winding number of a point, and the rings' validity, from
// exact orientation signs (exact/predicates.hpp) and coordinate
// comparisons.
#include "exact/point_in_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "exact/predicates.hpp"

namespace graze::exact {

const char* to_string(PipLocation l) {
  switch (l) {
    case PipLocation::outside: return "outside";
    case PipLocation::inside: return "inside";
    case PipLocation::boundary: return "boundary";
  }
  return "?";
}
const char* to_string(PipContact c) {
  switch (c) {
    case PipContact::none: return "none";
    case PipContact::edge: return "edge";
    case PipContact::vertex: return "vertex";
  }
  return "?";
}

namespace {

pred::P2 p2(const PipPoint& p) { return {p[0], p[1]}; }
int orient(const PipPoint& a, const PipPoint& b, const PipPoint& c) { return pred::orientation(p2(a), p2(b), p2(c)); }
bool same(const PipPoint& a, const PipPoint& b) { return a[0] == b[0] && a[1] == b[1]; }
// q in the closed box of a and b (exact comparisons).
bool in_box(const PipPoint& a, const PipPoint& b, const PipPoint& q) {
  return std::min(a[0], b[0]) <= q[0] && q[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= q[1] &&
         q[1] <= std::max(a[1], b[1]);
}
// Segments ab and cd have a common point.
bool segments_meet(const PipPoint& a, const PipPoint& b, const PipPoint& c, const PipPoint& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // a proper crossing
  return (o1 == 0 && in_box(a, b, c)) || (o2 == 0 && in_box(a, b, d)) || (o3 == 0 && in_box(c, d, a)) ||
         (o4 == 0 && in_box(c, d, b));
}
std::string ring_name(std::size_t r) { return r == 0 ? "polygon" : "holes[" + std::to_string(r - 1) + "]"; }
std::string edge_name(std::size_t r, std::size_t e, std::size_t n) {
  return ring_name(r) + " edge " + std::to_string(e) + " (vertices " + std::to_string(e) + "-" +
         std::to_string((e + 1) % n) + ")";
}

// The squared distance of q from segment ab, in long double (whose range
// holds the square of any double's difference: no hypot needed; the root is
// taken once, of the least).
long double distance2(const PipPoint& q, const PipPoint& a, const PipPoint& b) {
  const long double ux = static_cast<long double>(b[0]) - a[0], uy = static_cast<long double>(b[1]) - a[1];
  const long double wx = static_cast<long double>(q[0]) - a[0], wy = static_cast<long double>(q[1]) - a[1];
  const long double uu = ux * ux + uy * uy;
  long double s = uu > 0 ? (wx * ux + wy * uy) / uu : 0;
  s = std::clamp(s, 0.0L, 1.0L);
  const long double dx = wx - s * ux, dy = wy - s * uy;
  return dx * dx + dy * dy;
}

}  // namespace

PointInPolygonResult point_in_polygon(const PipPoint& q, const std::vector<PipRing>& rings, PipRule rule) {
  std::vector<const PipRing*> held;
  for (const PipRing& ring : rings) held.push_back(&ring);
  return point_in_polygon(q, held, rule);
}

PointInPolygonResult point_in_polygon(const PipPoint& q, const std::vector<const PipRing*>& rings, PipRule rule) {
  PointInPolygonResult r;
  long double nearest2 = std::numeric_limits<long double>::infinity(), longest2 = 0;
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const PipRing& ring = *rings[k];
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const PipPoint &a = ring[i], &b = ring[(i + 1) % n];
      auto on = [&](PipContact c, std::size_t index) {
        r.location = PipLocation::boundary;
        r.on = c;
        r.ring = static_cast<int>(k);
        r.index = static_cast<int>(index);
        r.winding = r.crossings = 0;
        r.grazing = 0;
        return r;
      };
      if (same(q, a)) return on(PipContact::vertex, i);
      if (same(q, b)) return on(PipContact::vertex, (i + 1) % n);
      // The orientation is asked only of an edge it can decide something
      // for: one whose box holds q (q on it?) or whose y range straddles
      // q's (a crossing?) — exact comparisons both, so nothing is guessed,
      // and a ring of 10^5 edges costs a few orientations a point.
      const bool upward = a[1] <= q[1] && b[1] > q[1], downward = a[1] > q[1] && b[1] <= q[1];
      const bool boxed = in_box(a, b, q);
      if (upward || downward || boxed) {
        const int o = orient(a, b, q);
        if (o == 0 && boxed) return on(PipContact::edge, i);
        // Sunday's rule with exact signs: an upward edge (a.y <= q.y < b.y)
        // with q strictly left counts +1, a downward one with q strictly
        // right −1; off the boundary each is a crossing of the ray to +x.
        if (upward && o > 0) ++r.winding, ++r.crossings;
        else if (downward && o < 0) --r.winding, ++r.crossings;
      }
      nearest2 = std::min(nearest2, distance2(q, a, b));
      const long double ux = static_cast<long double>(b[0]) - a[0], uy = static_cast<long double>(b[1]) - a[1];
      longest2 = std::max(longest2, ux * ux + uy * uy);
    }
  }
  const bool inside = rule == PipRule::nonzero ? r.winding != 0 : (r.crossings % 2) != 0;
  r.location = inside ? PipLocation::inside : PipLocation::outside;
  const long double nearest = std::sqrt(nearest2), longest = std::sqrt(longest2);
  r.grazing = longest > 0 ? static_cast<double>((inside ? -nearest : nearest) / longest) : 0.0;
  return r;
}

bool ring_turns_one_way(const PipRing& ring) {
  const std::size_t n = ring.size();
  bool pos = false, neg = false;
  for (std::size_t i = 0; i < n; ++i) {
    const int s = orient(ring[i], ring[(i + 1) % n], ring[(i + 2) % n]);
    pos = pos || s > 0;
    neg = neg || s < 0;
  }
  return !(pos && neg);
}

std::string rings_error(const std::vector<PipRing>& rings, bool simple) {
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const PipRing& ring = rings[k];
    const std::size_t n = ring.size();
    if (n < 3) return ring_name(k) + ": a ring needs at least 3 vertices (it has " + std::to_string(n) + ")";
    for (std::size_t i = 0; i < n; ++i)
      if (same(ring[i], ring[(i + 1) % n]))
        return ring_name(k) + ": vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide" +
               (i + 1 == n ? " (rings are closed implicitly: leave out the repeated first vertex)" : "");
    bool area = false;
    for (std::size_t i = 2; i < n && !area; ++i) area = orient(ring[0], ring[1], ring[i]) != 0;
    if (!area) return ring_name(k) + ": degenerate: all vertices are collinear (zero area)";
  }
  if (!simple) return {};
  // Every edge of every ring; consecutive edges of one ring meet at their
  // shared vertex (allowed) but must not fold back over each other.
  struct Edge {
    std::size_t ring, index, n;
    const PipPoint *a, *b;
    double lo_x, hi_x, lo_y, hi_y;
  };
  std::vector<Edge> edges;
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const PipRing& ring = rings[k];
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const PipPoint &a = ring[i], &b = ring[(i + 1) % n];
      edges.push_back({k, i, n, &a, &b, std::min(a[0], b[0]), std::max(a[0], b[0]), std::min(a[1], b[1]),
                       std::max(a[1], b[1])});
    }
  }
  using Key = std::pair<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, std::size_t>>;
  const Key none{{rings.size(), 0}, {0, 0}};
  Key first = none;
  std::string why;
  auto offer = [&](const Edge& e, const Edge& f, const std::string& what) {
    const Edge &x = std::make_pair(e.ring, e.index) < std::make_pair(f.ring, f.index) ? e : f;
    const Edge &y = &x == &e ? f : e;
    const Key key{{x.ring, x.index}, {y.ring, y.index}};
    if (key < first) {
      first = key;
      why = edge_name(x.ring, x.index, x.n) + " and " + edge_name(y.ring, y.index, y.n) + " " + what;
    }
  };
  std::vector<std::size_t> order(edges.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return edges[a].lo_x < edges[b].lo_x; });
  for (std::size_t u = 0; u < order.size(); ++u) {
    const Edge& e = edges[order[u]];
    for (std::size_t v = u + 1; v < order.size(); ++v) {
      const Edge& f = edges[order[v]];
      if (f.lo_x > e.hi_x) break;
      if (f.lo_y > e.hi_y || e.lo_y > f.hi_y) continue;
      if (e.ring == f.ring) {
        const std::size_t n = e.n;
        const bool e_then_f = (e.index + 1) % n == f.index, f_then_e = (f.index + 1) % n == e.index;
        if (e_then_f || f_then_e) {
          // Consecutive: a → b → c; a fold is c on the ray from b back towards a.
          const Edge& first_edge = e_then_f ? e : f;
          const Edge& second = e_then_f ? f : e;
          const PipPoint &a = *first_edge.a, &b = *first_edge.b, &c = *second.b;
          const bool fold = orient(a, b, c) == 0 && pred::angle(p2(a), p2(b), p2(c)) > 0;
          // (A triangle's edges are all consecutive; a fold needs the
          // vertices collinear, which rings_error refused above.)
          if (fold) offer(e, f, "fold back over each other at vertex " + std::to_string(second.index));
          continue;
        }
      }
      if (segments_meet(*e.a, *e.b, *f.a, *f.b)) offer(e, f, e.ring == f.ring ? "meet" : "meet (rings may not touch)");
    }
  }
  if (first != none) return why;
  // Rings that do not meet are nested or apart: every hole must lie inside
  // the outer ring and outside every other hole (a polygon with holes, as
  // OGC's simple features define it), tested by its first vertex.
  for (std::size_t k = 1; k < rings.size(); ++k) {
    const PipPoint& v = rings[k][0];
    if (point_in_polygon(v, {rings[0]}, PipRule::even_odd).location != PipLocation::inside)
      return ring_name(k) + ": not inside the polygon (a hole lies inside the outer ring)";
    for (std::size_t j = 1; j < rings.size(); ++j)
      if (j != k && point_in_polygon(v, {rings[j]}, PipRule::even_odd).location == PipLocation::inside)
        return ring_name(k) + ": inside " + ring_name(j) + " (holes may not nest)";
  }
  return {};
}

}  // namespace graze::exact
