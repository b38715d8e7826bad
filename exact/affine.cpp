// exact/affine.cpp — exact dyadic arithmetic for modelling transforms
// (exact/affine.hpp), the transform's determinant sign and its exact inverse.
#include "exact/affine.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "exact/integers.hpp"
#include "exact/rounding.hpp"

namespace graze::exact {

namespace detail {

namespace {
Dyadic normalised(mpz_class m, long e) {
  if (sgn(m) == 0) return {};
  const mp_bitcnt_t z = mpz_scan1(m.get_mpz_t(), 0);
  if (z > 0) mpz_fdiv_q_2exp(m.get_mpz_t(), m.get_mpz_t(), z);
  return {std::move(m), e + static_cast<long>(z)};
}
mpz_class shifted(const mpz_class& m, long k) {  // m 2^k, k ≥ 0
  mpz_class r;
  mpz_mul_2exp(r.get_mpz_t(), m.get_mpz_t(), static_cast<mp_bitcnt_t>(k));
  return r;
}
}  // namespace

Dyadic dyadic(double x) {
  if (x == 0) return {};
  const long E = low_exponent(x);
  return normalised(detail::scaled(x, E), E);
}
Dyadic operator+(const Dyadic& a, const Dyadic& b) {
  if (sgn(a.m) == 0) return b;
  if (sgn(b.m) == 0) return a;
  const long e = std::min(a.e, b.e);
  return normalised(shifted(a.m, a.e - e) + shifted(b.m, b.e - e), e);
}
Dyadic operator-(const Dyadic& a) { return {mpz_class(-a.m), a.e}; }
Dyadic operator-(const Dyadic& a, const Dyadic& b) { return a + (-b); }
Dyadic operator*(const Dyadic& a, const Dyadic& b) {
  if (sgn(a.m) == 0 || sgn(b.m) == 0) return {};
  return {a.m * b.m, a.e + b.e};  // odd × odd is odd
}
mpz_class scaled(const Dyadic& x, long E) {
  if (sgn(x.m) == 0) return 0;
  if (x.e < E) throw std::logic_error("graze exact: a dyadic scaled below its last place");
  return shifted(x.m, x.e - E);
}
mpq_class to_q(const Dyadic& x) {
  mpq_class q(x.m);
  if (x.e > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(x.e));
  if (x.e < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-x.e));
  return q;
}
Dyadic dot(const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

ExactAffine exact_affine(const Affine& M) {
  ExactAffine X;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X.A[i][j] = dyadic(M.m[4 * i + j]);
    X.b[i] = dyadic(M.m[4 * i + 3]);
  }
  const auto& A = X.A;
  // adj[i][j] = cofactor(j, i).
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      X.adj[i][j] = A[r0][c0] * A[r1][c1] - A[r0][c1] * A[r1][c0];
    }
  X.det = A[0][0] * X.adj[0][0] + A[0][1] * X.adj[1][0] + A[0][2] * X.adj[2][0];
  X.det_sign = sign(X.det);
  X.abs_det = X.det_sign < 0 ? -X.det : X.det;
  return X;
}

ExactAffine checked_affine(const Affine& M) {
  for (int i = 0; i < 12; ++i)
    if (!std::isfinite(M.m[i]))
      throw BadInput("field \"transform[" + std::to_string(i) + "]\": not finite (NaN or infinity)");
  ExactAffine X = exact_affine(M);
  if (X.det_sign == 0) throw BadInput("field \"transform\": singular (det A = 0 exactly)");
  return X;
}

D3 apply(const ExactAffine& M, const double v[3]) {
  D3 r;
  const D3 x{dyadic(v[0]), dyadic(v[1]), dyadic(v[2])};
  for (int i = 0; i < 3; ++i) r[i] = M.A[i][0] * x[0] + M.A[i][1] * x[1] + M.A[i][2] * x[2] + M.b[i];
  return r;
}
void model_ray(const ExactAffine& M, const double o[3], const double d[3], D3& O, D3& Dd) {
  D3 f, u;
  for (int i = 0; i < 3; ++i) f[i] = dyadic(o[i]) - M.b[i], u[i] = dyadic(d[i]);
  for (int i = 0; i < 3; ++i) {
    O[i] = M.adj[i][0] * f[0] + M.adj[i][1] * f[1] + M.adj[i][2] * f[2];
    Dd[i] = M.adj[i][0] * u[0] + M.adj[i][1] * u[1] + M.adj[i][2] * u[2];
  }
}
D3 times_det(const ExactAffine& M, const double v[3]) {
  return {M.det * dyadic(v[0]), M.det * dyadic(v[1]), M.det * dyadic(v[2])};
}
D3 inverse_transpose(const ExactAffine& M, const D3& n) {
  D3 r;
  for (int j = 0; j < 3; ++j) {
    r[j] = M.adj[0][j] * n[0] + M.adj[1][j] * n[1] + M.adj[2][j] * n[2];
    if (M.det_sign < 0) r[j] = -r[j];
  }
  return r;
}

}  // namespace detail

int determinant_sign(const Affine& M) {
  for (double x : M.m)
    if (!std::isfinite(x)) return 0;
  return detail::exact_affine(M).det_sign;
}

int facing(const double d[3], const std::array<double, 3>* ring, const long long* index, int count,
           const Affine* transform) {
  using namespace detail;
  // n = Σ v_i × v_{i+1}: twice the vector area, its direction the winding's
  // by the right hand (for a triangle (v1 − v0) × (v2 − v0)); every product
  // and sum exact in dyadics, so the sign is exact.
  D3 n{};
  auto at = [&](int i) -> const std::array<double, 3>& { return ring[index ? index[i % count] : i % count]; };
  for (int i = 0; i < count; ++i) {
    const D3 a = d3(at(i).data()), b = d3(at(i + 1).data());
    n[0] = n[0] + (a[1] * b[2] - a[2] * b[1]);
    n[1] = n[1] + (a[2] * b[0] - a[0] * b[2]);
    n[2] = n[2] + (a[0] * b[1] - a[1] * b[0]);
  }
  if (!transform) return sign(dot(d3(d), n));
  // The world normal is s adjᵀ n (s = sign det), so d·(s adjᵀ n) = s (adj d)·n.
  const ExactAffine M = checked_affine(*transform);
  D3 u;
  for (int i = 0; i < 3; ++i)
    u[i] = M.adj[i][0] * dyadic(d[0]) + M.adj[i][1] * dyadic(d[1]) + M.adj[i][2] * dyadic(d[2]);
  return M.det_sign * sign(dot(u, n));
}

std::array<Rounded, 12> inverse(const Affine& M, unsigned formats) {
  const auto X = detail::exact_affine(M);
  if (X.det_sign == 0) throw BadInput("field \"transform\": singular (det = 0 exactly)");
  const mpq_class det = to_q(X.det);
  std::array<Rounded, 12> out;
  for (int i = 0; i < 3; ++i) {
    mpq_class t = 0;
    for (int j = 0; j < 3; ++j) {
      const mpq_class a = to_q(X.adj[i][j]) / det;
      t -= a * to_q(X.b[j]);
      detail::Mpfr g(a);
      out[4 * i + j] = detail::round_all(a, g.v, formats);
    }
    detail::Mpfr g(t);
    out[4 * i + 3] = detail::round_all(t, g.v, formats);
  }
  return out;
}

}  // namespace graze::exact
