// exact/plane.hpp — the exact oracle of the plane family: a ray o + t u
// against the plane a x + b y + c z + d = 0. Plain structs of doubles; no
// CGAL or GMP type crosses this header (exact/oracle.hpp's conventions:
// exact signs, correct rounding, BadInput for a violated precondition).
#pragma once

#include <limits>
#include <string_view>

#include "exact/oracle.hpp"

namespace graze::exact {

// Along the ray the plane reads N + t D = 0 with N = n·o + d, D = n·u.
//  hit        D ≠ 0 and t* = −N/D > 0
//  miss       t* < 0, or D = 0 with N ≠ 0 (parallel, off the plane)
//  origin-on  N = 0, D ≠ 0: the origin lies on the plane (t = 0); boundary
//  in-plane   N = D = 0: the ray lies in the plane; boundary
enum class PlaneVerdict { miss, hit, origin_on, in_plane };
std::string_view to_string(PlaneVerdict v);  // "miss", "hit", "origin-on", "in-plane"

struct PlaneInput {
  double o[3], d[3];
  double plane[4];  // a, b, c, d
  const Affine* transform = nullptr;
  Space space = Space::model;
};

struct PlaneResult {
  PlaneVerdict verdict = PlaneVerdict::miss;
  bool has_t = false;  // hit, origin-on
  Rounded t;
  ExactRealPtr t_exact;  // with kExactT: t exactly
  // Exact cancellation of N and of D, the larger, in bits
  // (log2(max |term| / |sum|)); +inf where one is exactly 0 with nonzero terms.
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  // The sine of the angle between the ray and the plane, D / (|n| |u|),
  // signed: < 0 on the hit side (t* > 0), > 0 on the miss side, 0 for a
  // parallel ray. Rounded to double: a figure, not a decision.
  double grazing = std::numeric_limits<double>::quiet_NaN();
  Normal normal;  // with kNormal: (a, b, c) mapped by the inverse transpose (hit, origin-on)
};

// Preconditions (BadInput otherwise): finite inputs, u ≠ 0, (a, b, c) ≠ 0.
PlaneResult plane(const PlaneInput& in, unsigned formats = kAllFormats, Method m = Method::integer);

}  // namespace graze::exact
