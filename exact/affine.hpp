// exact/affine.hpp — internal to exact/: modelling transforms x ↦ A x + b
// (exact/oracle.hpp's Affine) in exact dyadic arithmetic.
//
// Every double is a dyadic rational m 2^e, and sums and products of dyadics
// are dyadic, so A v + b, det A and the adjugate adj A are exact without a
// division. The inverse A⁻¹ = adj A / det A is not dyadic, but every oracle
// here is homogeneous: scaling the model space by det A (y'' = det·y) turns
// the model ray o' = A⁻¹(o − b), d' = A⁻¹ d into the dyadic
//   o'' = adj A (o − b),   d'' = adj A d,
// with the same parameter t (o' + t d' = (o'' + t d'') / det), and the model
// object into det·object (a sphere's centre det·c and radius |det|·r, a
// halfspace n·y + d ≤ 0 into s n·y'' + |det| d ≤ 0 with s = sign det). That
// is the model path. The world path maps the object instead: vertices
// A v + b; a halfspace to s adjᵀn·x + |det| d − s adjᵀn·b ≤ 0 (the inverse
// transpose, scaled by |det|); a quadric yᵀS y + 2gᵀy + K to
// det²·Q(A⁻¹(x − b)) (exact/quadric.cpp). Both give exact integer inputs to
// the same oracle cores, and must agree.
#pragma once

#include <gmpxx.h>

#include <array>

#include "exact/oracle.hpp"

namespace graze::exact::detail {

// m 2^e, m odd or zero (then e = 0).
struct Dyadic {
  mpz_class m = 0;
  long e = 0;
  bool operator!=(int z) const { return !(z == 0 && sgn(m) == 0); }
};
Dyadic dyadic(double x);
Dyadic operator+(const Dyadic& a, const Dyadic& b);
Dyadic operator-(const Dyadic& a, const Dyadic& b);
Dyadic operator-(const Dyadic& a);
Dyadic operator*(const Dyadic& a, const Dyadic& b);
inline int sign(const Dyadic& x) { return sgn(x.m); }
inline long low_exponent(const Dyadic& x) { return x.e; }
// x / 2^E as an exact integer (E ≤ x.e, or x = 0).
mpz_class scaled(const Dyadic& x, long E);
mpq_class to_q(const Dyadic& x);

using D3 = std::array<Dyadic, 3>;
Dyadic dot(const D3& a, const D3& b);
inline D3 d3(const double v[3]) { return {dyadic(v[0]), dyadic(v[1]), dyadic(v[2])}; }

struct ExactAffine {
  Dyadic A[3][3], b[3];
  Dyadic adj[3][3];  // adj A = det A · A⁻¹
  Dyadic det;
  int det_sign = 0;
  Dyadic abs_det;
};
ExactAffine exact_affine(const Affine& M);
// exact_affine after the contract's checks: finite entries, det ≠ 0
// (BadInput naming "transform" otherwise).
ExactAffine checked_affine(const Affine& M);

// A v + b.
D3 apply(const ExactAffine& M, const double v[3]);
// adj (o − b) and adj d: the model ray scaled by det (the model path).
void model_ray(const ExactAffine& M, const double o[3], const double d[3], D3& O, D3& Dd);
// det·v (a model point in the model path's scaled space).
D3 times_det(const ExactAffine& M, const double v[3]);
// s adjᵀ n, s = sign det: the world normal direction of a model normal n
// (A⁻ᵀ n scaled by |det|).
D3 inverse_transpose(const ExactAffine& M, const D3& n);

}  // namespace graze::exact::detail
