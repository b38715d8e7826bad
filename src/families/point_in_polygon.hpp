// src/families/point_in_polygon.hpp — the point-in-polygon family (a 2D
// point against a ring and its holes: the inside test alone, as map, CAD,
// game and GIS code calls it): its case struct. Everything else of the
// family is in src/families/point_in_polygon.cpp.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exact/point_in_polygon.hpp"
#include "src/family.hpp"
#include "src/shared.hpp"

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
  // The outer ring, closed implicitly; shared between the cases of a large
  // ring (a coastline) until one of them changes it.
  Shared<std::array<double, 2>> polygon;
  std::vector<std::vector<std::array<double, 2>>> holes;    // optional
  // "rule": absent, the rings must be simple and the even-odd rule holds;
  // given ("even-odd" or "nonzero"), the rings may self-intersect.
  std::optional<exact::PipRule> rule;
  exact::PipRule fill() const { return rule.value_or(exact::PipRule::even_odd); }
  std::vector<exact::PipRing> rings() const;
  static const Family& family();
};

// A built-in ring a case may name instead of listing its vertices
// ("polygon": "koch:8"): made once, checked valid once, and shared by every
// case that names it or is generated on it. "koch:L" (L = 1..8) is the Koch
// snowflake of level L, 3·4^L vertices (koch:8: 196 608, a coastline's
// size) in [−1, 1]², computed by correctly rounded +, −, ×, / and √ only
// (the same numbers on every machine).
struct NamedRing {
  std::string name;
  Shared<std::array<double, 2>> ring;
  // Its vertices rounded to float, and what is wrong with that ring (empty:
  // valid), for the f32 routines: made once too.
  Shared<std::array<double, 2>> ring32;
  std::string error32;
  bool convex = false, convex32 = false;  // exact::ring_turns_one_way of each
};
const NamedRing* find_named_ring(std::string_view name);  // nullptr for a name that is none
// The named ring the case's outer ring still is (shared with it, not changed
// since; *f32 says whether it is its float rounding), or nullptr.
const NamedRing* named_ring_of(const PointInPolygonCase& c, bool* f32 = nullptr);

}  // namespace graze
