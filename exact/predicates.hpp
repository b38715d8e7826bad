// exact/predicates.hpp — internal to exact/: exact geometric predicates on
// points given by doubles, by CGAL's Exact_predicates_inexact_constructions
// kernel (Epick: a static floating-point filter, then interval arithmetic,
// then exact arithmetic — every sign exact). One translation unit
// (exact/predicates.cpp) holds the CGAL headers; these are plain functions.
#pragma once

#include <array>

namespace graze::exact::pred {

using P3 = std::array<double, 3>;
struct P2 {
  double x, y;
};

// Sign of det[q − p, r − p, s − p]: 0 when the four points are coplanar.
int orientation(const P3& p, const P3& q, const P3& r, const P3& s);
// The three points lie on one line (or coincide).
bool collinear(const P3& p, const P3& q, const P3& r);
// Sign of (b − a) × (c − a), the 2D orientation.
int orientation(const P2& a, const P2& b, const P2& c);
// Sign of (a − b)·(c − b): +1 when the angle at b is acute, 0 right, −1 obtuse.
int angle(const P2& a, const P2& b, const P2& c);

}  // namespace graze::exact::pred
