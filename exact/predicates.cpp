// exact/predicates.cpp — see predicates.hpp.
#include "exact/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace graze::exact::pred {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_3 p3(const P3& p) { return {p[0], p[1], p[2]}; }
K::Point_2 p2(const P2& p) { return {p.x, p.y}; }
}  // namespace

int orientation(const P3& p, const P3& q, const P3& r, const P3& s) {
  return static_cast<int>(CGAL::orientation(p3(p), p3(q), p3(r), p3(s)));
}
bool collinear(const P3& p, const P3& q, const P3& r) { return CGAL::collinear(p3(p), p3(q), p3(r)); }
int orientation(const P2& a, const P2& b, const P2& c) {
  return static_cast<int>(CGAL::orientation(p2(a), p2(b), p2(c)));
}
int angle(const P2& a, const P2& b, const P2& c) {
  // CGAL::angle: ACUTE (1), RIGHT (0), OBTUSE (-1), by the sign of (a − b)·(c − b).
  return static_cast<int>(CGAL::angle(p2(a), p2(b), p2(c)));
}

}  // namespace graze::exact::pred
