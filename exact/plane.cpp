// exact/plane.cpp — the plane family's oracle: integers over common powers
// of two, t = −N/D as a ratio of integers, correctly rounded.
//
// With n, d = A·2^E, Dd·2^E and o, u = O·2^F, U·2^F (F ≤ 0, so that 2^−F is
// an integer): N = 2^(E+F) (A·O + Dd·2^−F) and D = 2^(E+F) (A·U), so the
// verdict is the signs of two integers and t* = −(A·O + Dd·2^−F) / (A·U).
#include "exact/real.hpp"
#include "exact/plane.hpp"

#include <algorithm>
#include <cmath>

#include "exact/affine.hpp"
#include "exact/integers.hpp"
#include "exact/normals.hpp"
#include "exact/preconditions.hpp"
#include "exact/filter.hpp"

namespace graze::exact {

// The filters' decisions made here, counted by name (exact/filter/decisions.hpp).
namespace decision {
const filter::Decision plane_signs{"plane.signs"};  // a plane: the signs of N and D
const filter::Decision plane_round{"plane.round"};  // a plane: t rounded, the cancellation and the grazing
}  // namespace decision

std::string_view to_string(PlaneVerdict v) {
  switch (v) {
    case PlaneVerdict::miss: return "miss";
    case PlaneVerdict::hit: return "hit";
    case PlaneVerdict::origin_on: return "origin-on";
    case PlaneVerdict::in_plane: return "in-plane";
  }
  return "?";
}

// The filtered stage (exact/filter.hpp), answering the case whole or not
// at all: N = n·o + d and D = n·u bounded (each product exact), their signs
// decided (an exact zero only where every operation was exact), t = −N/D
// rounded, the cancellation of both sums, and the grazing figure
// D / √(|n|² |u|²). The exact stage computes that figure in MPFR at 192 bits
// (three roundings: relative error ≤ 3 · 2^-192 < 2^-188) and rounds it to
// double once, so where the enclosure widened by 2^-188 |g| lies strictly
// between two double midpoints, both give the same double. The exact t and
// the normal are left to the exact stage (as is every transformed case).
namespace {

bool filtered_plane(const PlaneInput& in, unsigned formats, PlaneResult& out) {
  using namespace filter;
  using filter::sign;
  using filter::sqrt;
  if (formats & (kExactT | kNormal)) return false;
  if (!all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]) ||
      !all_in_range(in.plane[0], in.plane[1], in.plane[2], in.plane[3]))
    return decided(decision::plane_signs, false);  // beyond the filter's range
  BV terms[7];
  for (int k = 0; k < 3; ++k) terms[k] = prod_exact(in.plane[k], in.o[k]), terms[4 + k] = prod_exact(in.plane[k], in.d[k]);
  terms[3] = exact(in.plane[3]);
  const BV N = add(add(add(terms[0], terms[1]), terms[2]), terms[3]);
  const BV D = add(add(terms[4], terms[5]), terms[6]);
  const int sN = sign(N), sD = sign(D);
  if (!decided(decision::plane_signs, sN != 2 && sD != 2)) return false;
  PlaneResult r;
  if (sD == 0) {
    r.verdict = sN == 0 ? PlaneVerdict::in_plane : PlaneVerdict::miss;
  } else if (sN == 0) {
    r.verdict = PlaneVerdict::origin_on;
  } else {
    r.verdict = sN * sD < 0 ? PlaneVerdict::hit : PlaneVerdict::miss;
  }
  bool ok = true;
  if (r.verdict == PlaneVerdict::hit) {
    r.has_t = true;
    ok = round_all(div(neg(N), D), formats, r.t);
  } else if (r.verdict == PlaneVerdict::origin_on) {
    r.has_t = true;
    if (formats & kF32) r.t.f32 = 0;
    if (formats & kF64) r.t.f64 = 0;
    if (formats & kF80) r.t.f80 = 0;
  }
  ok = ok && max_cancellation(terms, 4, N, terms + 4, 3, D, r.cancellation_bits);
  if (sD == 0) {
    r.grazing = 0;
  } else if (ok) {
    BV n[3], u[3];
    for (int k = 0; k < 3; ++k) n[k] = exact(in.plane[k]), u[k] = exact(in.d[k]);
    BV g = div(D, sqrt(mul(dot3(n, n), dot3(u, u))));
    g.err = up(g.err + 0x1p-188 * mag(g));
    double s = 0;
    ok = round<double>(g, s);
    s = std::fabs(s);
    r.grazing = r.verdict == PlaneVerdict::hit ? -s : s;
  }
  if (!decided(decision::plane_round, ok)) return false;
  out = std::move(r);
  return true;
}

}  // namespace

PlaneResult plane(const PlaneInput& in, unsigned formats, Method m) {
  pre::ray(in.o, in.d);
  for (double x : in.plane) pre::finite(x, "plane");
  if (in.plane[0] == 0 && in.plane[1] == 0 && in.plane[2] == 0)
    throw BadInput("field \"plane\": the normal (a, b, c) is zero");
  if (m == Method::filtered && !in.transform) {
    PlaneResult r;
    if (filtered_plane(in, formats, r)) return r;
  }

  // Step 1: integers. Under a transform the terms are exact dyadics
  // (exact/affine.hpp): the model path's s n·y'' + |det| d = 0 against the
  // ray adj(o − b) + t adj d, or the world path's plane n_w = s adjᵀn,
  // d_w = |det| d − n_w·b against the world ray, over one power of two.
  mpz_class A[3], U[3];  // the normal and the direction, for the grazing figure
  mpz_class n0, n1, n2, Dd, d0, d1, d2;
  detail::D3 normal;  // the world normal direction, under a transform
  if (!in.transform) {
    const long E = detail::common_exponent({in.plane[0], in.plane[1], in.plane[2], in.plane[3]});
    const long F = std::min(0L, detail::common_exponent({in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]}));
    mpz_class O[3];
    for (int i = 0; i < 3; ++i) {
      A[i] = detail::scaled(in.plane[i], E);
      O[i] = detail::scaled(in.o[i], F);
      U[i] = detail::scaled(in.d[i], F);
    }
    Dd = detail::scaled(in.plane[3], E) * detail::pow2(-F);
    n0 = A[0] * O[0], n1 = A[1] * O[1], n2 = A[2] * O[2];
    d0 = A[0] * U[0], d1 = A[1] * U[1], d2 = A[2] * U[2];
  } else {
    const detail::ExactAffine X = detail::checked_affine(*in.transform);
    detail::D3 O, V, n{detail::dyadic(in.plane[0]), detail::dyadic(in.plane[1]), detail::dyadic(in.plane[2])};
    detail::Dyadic d = X.abs_det * detail::dyadic(in.plane[3]);
    normal = detail::inverse_transpose(X, n);
    if (in.space == Space::model) {
      detail::model_ray(X, in.o, in.d, O, V);
      if (X.det_sign < 0) n = {-n[0], -n[1], -n[2]};
    } else {
      O = detail::d3(in.o), V = detail::d3(in.d);
      n = normal;
      d = d - detail::dot(normal, {X.b[0], X.b[1], X.b[2]});
    }
    const detail::Dyadic t[7] = {n[0] * O[0], n[1] * O[1], n[2] * O[2], d, n[0] * V[0], n[1] * V[1], n[2] * V[2]};
    const long E = detail::common_exponent(t, t + 7);
    n0 = detail::scaled(t[0], E), n1 = detail::scaled(t[1], E), n2 = detail::scaled(t[2], E);
    Dd = detail::scaled(t[3], E);
    d0 = detail::scaled(t[4], E), d1 = detail::scaled(t[5], E), d2 = detail::scaled(t[6], E);
    const long En = detail::common_exponent(n.begin(), n.end()), Ev = detail::common_exponent(V.begin(), V.end());
    for (int i = 0; i < 3; ++i) A[i] = detail::scaled(n[i], En), U[i] = detail::scaled(V[i], Ev);
  }
  const mpz_class N = n0 + n1 + n2 + Dd, D = d0 + d1 + d2;

  // Step 2: the verdict from two exact signs.
  PlaneResult r;
  const int sN = sgn(N), sD = sgn(D);
  if (sD == 0) {
    r.verdict = sN == 0 ? PlaneVerdict::in_plane : PlaneVerdict::miss;
  } else if (sN == 0) {
    r.verdict = PlaneVerdict::origin_on;
  } else {
    r.verdict = sN * sD < 0 ? PlaneVerdict::hit : PlaneVerdict::miss;  // t* = −N/D > 0
  }

  // Step 3: t, correctly rounded (0 exactly on the plane).
  if (r.verdict == PlaneVerdict::hit) {
    r.has_t = true;
    r.t = detail::round_ratio(sD > 0 ? mpz_class(-N) : N, abs(D), formats);
    if (formats & kExactT) r.t_exact = detail::rational_real(sD > 0 ? mpz_class(-N) : N, abs(D), r.t);
  } else if (r.verdict == PlaneVerdict::origin_on) {
    r.has_t = true;
    if (formats & kF32) r.t.f32 = 0;
    if (formats & kF64) r.t.f64 = 0;
    if (formats & kF80) r.t.f80 = 0;
    if (formats & kExactT) r.t_exact = detail::rational_real(detail::Q(0), r.t);
  }

  // Step 4: the figures.
  r.cancellation_bits =
      std::max(detail::sum_cancellation({n0, n1, n2, Dd}), detail::sum_cancellation({d0, d1, d2}));
  if (sD == 0) {
    r.grazing = 0;
  } else {
    // D / (|A| |U|) in MPFR, rounded to double.
    const mpz_class AA = A[0] * A[0] + A[1] * A[1] + A[2] * A[2], UU = U[0] * U[0] + U[1] * U[1] + U[2] * U[2];
    const mpz_class DA = A[0] * U[0] + A[1] * U[1] + A[2] * U[2];  // D on the scale of A and U
    detail::Mpfr num(DA.get_mpz_t()), aa(AA.get_mpz_t()), uu(UU.get_mpz_t()), g;
    mpfr_mul(g.v, aa.v, uu.v, MPFR_RNDN);
    mpfr_sqrt(g.v, g.v, MPFR_RNDN);
    mpfr_div(g.v, num.v, g.v, MPFR_RNDN);
    const double s = std::fabs(mpfr_get_d(g.v, MPFR_RNDN));
    r.grazing = r.verdict == PlaneVerdict::hit ? -s : s;
  }
  if ((formats & kNormal) && r.has_t) {
    if (!in.transform) {
      r.normal = detail::unit_normal(A, formats);
    } else {
      const long En = detail::common_exponent(normal.begin(), normal.end());
      const mpz_class n[3] = {detail::scaled(normal[0], En), detail::scaled(normal[1], En), detail::scaled(normal[2], En)};
      r.normal = detail::unit_normal(n, formats);
    }
  }
  return r;
}

}  // namespace graze::exact
