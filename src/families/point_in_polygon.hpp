// src/families/point_in_polygon.hpp — the point-in-polygon family (a 2D
// point against a ring and its holes: the inside test alone, as map, CAD,
// game and GIS code calls it): its case struct. Everything else of the
// family is in src/families/point_in_polygon.cpp.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "exact/point_in_polygon.hpp"
#include "src/family.hpp"

namespace graze {

// A point-in-polygon routine's Routine::param: bits of what it promises.
// kPipConvexOnly: correct on one convex ring only (judged there alone); the
// boundary contract: kPipReported (it says boundary: three-valued),
// kPipClosed (a boundary point is inside), kPipOpen (it is outside); none:
// no promise, boundary points not judged.
inline constexpr int kPipConvexOnly = 1, kPipReported = 2, kPipClosed = 4, kPipOpen = 8;
// The param of a plugin routine from its flags (GRAZE_BOUNDARY_*; 0 for
// other flags, and for every other family's routines).
int point_in_polygon_param(unsigned plugin_flags);

struct PointInPolygonCase {
  std::array<double, 2> point{};
  std::vector<std::array<double, 2>> polygon;               // the outer ring, closed implicitly
  std::vector<std::vector<std::array<double, 2>>> holes;    // optional
  // "rule": absent, the rings must be simple and the even-odd rule holds;
  // given ("even-odd" or "nonzero"), the rings may self-intersect.
  std::optional<exact::PipRule> rule;
  exact::PipRule fill() const { return rule.value_or(exact::PipRule::even_odd); }
  std::vector<exact::PipRing> rings() const;
  static const Family& family();
};

}  // namespace graze
