// exact/point_in_polygon.hpp — where a 2D point lies against rings (an
// outer ring and its holes, closed implicitly), exactly: every decision is
// the sign of a polynomial in the input doubles — a coordinate comparison or
// the orientation (b − a) × (q − a) — taken by CGAL's exact predicates (a
// static floating-point filter, then interval arithmetic, then exact
// arithmetic: exact/predicates.hpp), so nothing is rounded anywhere. Plain
// structs in and out.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace graze::exact {

using PipPoint = std::array<double, 2>;
using PipRing = std::vector<PipPoint>;

enum class PipLocation { outside, inside, boundary };
enum class PipContact { none, edge, vertex };
const char* to_string(PipLocation l);
const char* to_string(PipContact c);

// The fill rule: even-odd (the parity of the crossings of every ring: for
// simple rings, inside the outer ring and outside every hole) or nonzero
// (the winding number of the rings as given, each ring's orientation
// counted).
enum class PipRule { even_odd, nonzero };

struct PointInPolygonResult {
  PipLocation location = PipLocation::outside;
  // On the boundary: a vertex (index) or an edge (index i: from vertex i to
  // vertex i + 1, the point strictly between them), of ring `ring` (0 the
  // outer ring, k the hole k − 1).
  PipContact on = PipContact::none;
  int ring = -1, index = -1;
  int winding = 0;    // Σ of every ring's winding number (off the boundary)
  int crossings = 0;  // edges crossing the ray to +x by the half-open rule (off the boundary)
  // The nearest edge's distance from the point over the longest edge,
  // negative inside, in long double (a figure for the grazing bins, not a
  // decision: every decision above is exact).
  double grazing = 0;
};

// The point against the rings under the rule. The rings are assumed valid
// (rings_error empty).
PointInPolygonResult point_in_polygon(const PipPoint& q, const std::vector<PipRing>& rings, PipRule rule);
// The same on rings held elsewhere (a large shared ring is not copied).
PointInPolygonResult point_in_polygon(const PipPoint& q, const std::vector<const PipRing*>& rings, PipRule rule);

// The first problem of the rings, named ("polygon", "holes[2]") with the
// vertices or edges involved; empty when they are valid. Always: at least 3
// vertices, no two consecutive vertices equal (the first repeated at the
// end is named so: rings are closed implicitly), not all collinear. With
// `simple`: no two edges of the rings meet except consecutive edges of one
// ring at their shared vertex, and those do not fold back over each other —
// checked by a sweep in x (only edges whose x ranges overlap are compared);
// the first offending pair in (ring, edge) order is named; and every hole
// lies inside the outer ring and outside the other holes.
std::string rings_error(const std::vector<PipRing>& rings, bool simple);

// Whether one ring (no holes) is convex: every turn of consecutive
// vertices the same way or straight (for a simple ring, convex).
bool ring_turns_one_way(const PipRing& ring);

}  // namespace graze::exact
