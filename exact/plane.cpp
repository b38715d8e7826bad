// exact/plane.cpp — the plane family's oracle: integers over common powers
// of two, t = −N/D as a ratio of integers, correctly rounded.
//
// With n, d = A·2^E, Dd·2^E and o, u = O·2^F, U·2^F (F ≤ 0, so that 2^−F is
// an integer): N = 2^(E+F) (A·O + Dd·2^−F) and D = 2^(E+F) (A·U), so the
// verdict is the signs of two integers and t* = −(A·O + Dd·2^−F) / (A·U).
#include "exact/plane.hpp"

#include <algorithm>
#include <cmath>

#include "exact/integers.hpp"
#include "exact/preconditions.hpp"

namespace graze::exact {

std::string_view to_string(PlaneVerdict v) {
  switch (v) {
    case PlaneVerdict::miss: return "miss";
    case PlaneVerdict::hit: return "hit";
    case PlaneVerdict::origin_on: return "origin-on";
    case PlaneVerdict::in_plane: return "in-plane";
  }
  return "?";
}

PlaneResult plane(const PlaneInput& in, unsigned formats) {
  pre::ray(in.o, in.d);
  for (double x : in.plane) pre::finite(x, "plane");
  if (in.plane[0] == 0 && in.plane[1] == 0 && in.plane[2] == 0)
    throw BadInput("field \"plane\": the normal (a, b, c) is zero");

  // Step 1: integers.
  const long E = detail::common_exponent({in.plane[0], in.plane[1], in.plane[2], in.plane[3]});
  const long F = std::min(0L, detail::common_exponent({in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]}));
  mpz_class A[3], O[3], U[3];
  for (int i = 0; i < 3; ++i) {
    A[i] = detail::scaled(in.plane[i], E);
    O[i] = detail::scaled(in.o[i], F);
    U[i] = detail::scaled(in.d[i], F);
  }
  const mpz_class Dd = detail::scaled(in.plane[3], E) * detail::pow2(-F);
  const mpz_class n0 = A[0] * O[0], n1 = A[1] * O[1], n2 = A[2] * O[2];
  const mpz_class d0 = A[0] * U[0], d1 = A[1] * U[1], d2 = A[2] * U[2];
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
  } else if (r.verdict == PlaneVerdict::origin_on) {
    r.has_t = true;
    if (formats & kF32) r.t.f32 = 0;
    if (formats & kF64) r.t.f64 = 0;
    if (formats & kF80) r.t.f80 = 0;
  }

  // Step 4: the figures.
  r.cancellation_bits =
      std::max(detail::sum_cancellation({n0, n1, n2, Dd}), detail::sum_cancellation({d0, d1, d2}));
  if (sD == 0) {
    r.grazing = 0;
  } else {
    // D / (|A| |U|) in MPFR, rounded to double.
    const mpz_class AA = A[0] * A[0] + A[1] * A[1] + A[2] * A[2], UU = U[0] * U[0] + U[1] * U[1] + U[2] * U[2];
    detail::Mpfr num(D.get_mpz_t()), aa(AA.get_mpz_t()), uu(UU.get_mpz_t()), g;
    mpfr_mul(g.v, aa.v, uu.v, MPFR_RNDN);
    mpfr_sqrt(g.v, g.v, MPFR_RNDN);
    mpfr_div(g.v, num.v, g.v, MPFR_RNDN);
    const double s = std::fabs(mpfr_get_d(g.v, MPFR_RNDN));
    r.grazing = r.verdict == PlaneVerdict::hit ? -s : s;
  }
  return r;
}

}  // namespace graze::exact
