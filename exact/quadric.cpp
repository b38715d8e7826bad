// exact/quadric.cpp — the exact oracle for the quadric family: the bare
// quadratic, general quadrics and spheres.
//
// The ray's quadratic a t² + b t + c is formed exactly in rationals from the
// given doubles; the verdict follows from exact signs; roots live in Q(√Δ) as
// CGAL Root_of_2 values (make_root_of_2), compared exactly with 0 and with
// rounding midpoints.
#include <algorithm>
#include <atomic>
#include <initializer_list>
#include <stdexcept>

#include "exact/real.hpp"
#include "exact/affine.hpp"
#include "exact/oracle.hpp"
#include "exact/normals.hpp"
#include "exact/preconditions.hpp"
#include "exact/integers.hpp"
#include "exact/filter.hpp"
#include "exact/sphere_filter.hpp"
#include "exact/rounding.hpp"

namespace graze::exact {

// The filters' decisions made here, counted by name (exact/filter/decisions.hpp).
namespace decision {
const filter::Decision quadric_signs{"quadric.signs"};  // the signs of a, b, c and Δ (verdict, which root is first)
const filter::Decision quadric_roots{"quadric.roots"};  // each root correctly rounded to each requested format
const filter::Decision quadric_figures{"quadric.figures"};  // the cancellation and the grazing parameter
}  // namespace decision

using detail::Mpfr;
using detail::Q;
using detail::Root;

std::string_view to_string(RayVerdict v) {
  switch (v) {
    case RayVerdict::miss: return "miss";
    case RayVerdict::hit: return "hit";
    case RayVerdict::tangent: return "tangent";
    case RayVerdict::on_surface: return "on-surface";
  }
  return "?";
}

std::string_view to_string(QuadraticVerdict v) {
  switch (v) {
    case QuadraticVerdict::none: return "none";
    case QuadraticVerdict::one: return "one";
    case QuadraticVerdict::two: return "two";
    case QuadraticVerdict::linear: return "linear";
    case QuadraticVerdict::degenerate: return "degenerate";
  }
  return "?";
}

namespace {

// a x² + b x + c with exact rational coefficients and its discriminant.
struct ExactQuadratic {
  Q a, b, c, disc;
  ExactQuadratic(Q a_, Q b_, Q c_) : a(std::move(a_)), b(std::move(b_)), c(std::move(c_)) {
    disc = b * b - 4 * a * c;
  }
};

// A first guess at one of the two simple roots (a ≠ 0, Δ > 0), from the
// stable form with the exact Δ: q = −(b + sign(b)√Δ)/2, roots q/a and c/q.
// No subtraction of nearly equal values happens, so the guess carries
// nearly the full working precision.
void guess_root(mpfr_t out, const ExactQuadratic& k, bool smaller) {
  const Mpfr A(k.a), B(k.b), C(k.c), D(k.disc);
  detail::stable_root_guess(out, A.v, B.v, C.v, D.v, sgn(k.b), smaller);
}

// A simple root of k exactly (a ≠ 0, Δ > 0) and correctly rounded.
struct SimpleRoot {
  Root value;
  Rounded rounded;
};
SimpleRoot simple_root(const ExactQuadratic& k, bool smaller, unsigned formats) {
  SimpleRoot r{CGAL::make_root_of_2(k.a, k.b, k.c, smaller), {}};
  Mpfr g;
  guess_root(g.v, k, smaller);
  r.rounded = detail::round_all(r.value, g.v, formats);
  return r;
}

double grazing_from_discriminant(const ExactQuadratic& k) {
  Q b2 = k.b * k.b, ac4 = abs(Q(4 * k.a * k.c));
  Q big = b2 > ac4 ? b2 : ac4;
  if (sgn(big) == 0) return 0.0;
  return detail::to_double_rn(Q(-k.disc / big));
}

// The verdict and roots of the ray's quadratic; grazing left to the caller.
RayQuadricResult solve_ray(const ExactQuadratic& k, unsigned formats) {
  RayQuadricResult r;
  if (sgn(k.a) == 0) {
    if (sgn(k.b) == 0) {
      // Every t is a root (the ray lies on the surface) or none is.
      if (sgn(k.c) == 0) {
        r.verdict = RayVerdict::on_surface;
        r.has_t = true;
        r.t = detail::round_all(Q(0), formats);
        if (formats & kExactT) r.t_exact = detail::rational_real(Q(0), r.t);
      }
      return r;
    }
    const Q t = -k.c / k.b;
    r.root_count = 1;
    r.roots[0] = detail::round_all(t, formats);
    if (sgn(t) >= 0) {
      r.verdict = RayVerdict::hit;
      r.has_t = true;
      r.t = r.roots[0];
      if (formats & kExactT) r.t_exact = detail::rational_real(t, r.t);
    }
    return r;
  }
  r.discriminant_sign = sgn(k.disc);
  r.cancellation_bits = detail::cancellation_bits(Q(k.b * k.b), Q(4 * k.a * k.c));
  r.grazing = grazing_from_discriminant(k);
  if (r.discriminant_sign < 0) return r;
  if (r.discriminant_sign == 0) {
    const Q t = -k.b / (2 * k.a);
    r.root_count = 1;
    r.roots[0] = detail::round_all(t, formats);
    if (sgn(t) >= 0) {
      r.verdict = RayVerdict::tangent;
      r.has_t = true;
      r.t = r.roots[0];
      if (formats & kExactT) r.t_exact = detail::rational_real(t, r.t);
    }
    return r;
  }
  SimpleRoot lo = simple_root(k, true, formats), hi = simple_root(k, false, formats);
  r.root_count = 2;
  r.roots[0] = lo.rounded;
  r.roots[1] = hi.rounded;
  if (CGAL::sign(lo.value) >= 0) {
    r.verdict = RayVerdict::hit;
    r.has_t = true;
    r.t = lo.rounded;
  } else if (CGAL::sign(hi.value) >= 0) {
    r.verdict = RayVerdict::hit;
    r.has_t = true;
    r.t = hi.rounded;
  }
  if (r.has_t && (formats & kExactT)) r.t_exact = detail::quadratic_real(k.a, k.b, k.c, CGAL::sign(lo.value) >= 0, r.t);
  return r;
}

struct QVec {
  Q x, y, z;
};
QVec qvec(const double v[3]) { return {Q(v[0]), Q(v[1]), Q(v[2])}; }
Q qdot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// ================================================================ reference

RayQuadricResult reference_sphere(const SphereInput& in, unsigned formats) {
  const QVec o = qvec(in.o), d = qvec(in.d), c = qvec(in.center);
  const QVec f{o.x - c.x, o.y - c.y, o.z - c.z};
  const Q r(in.radius);
  const Q dd = qdot(d, d), fd = qdot(f, d), ff = qdot(f, f), rr = r * r;
  ExactQuadratic k(dd, 2 * fd, ff - rr);
  RayQuadricResult res = solve_ray(k, formats);
  // Grazing: (h − r)/r with h the distance of the line from the centre.
  // e = h²/r² − 1 = −(Δ/4)/(a r²) exactly; δ = e / (√(1 + e) + 1).
  const Q e = -(fd * fd - dd * (ff - rr)) / (dd * rr);
  const double ed = detail::to_double_rn(e);
  const double h_over_r = std::sqrt(detail::to_double_rn(Q(e + 1)));
  res.grazing = ed / (h_over_r + 1.0);
  return res;
}

RayQuadricResult reference_quadric(const QuadricInput& in, unsigned formats) {
  const Q A(in.coef[0]), B(in.coef[1]), C(in.coef[2]), D(in.coef[3]), E(in.coef[4]),
      F(in.coef[5]), G(in.coef[6]), H(in.coef[7]), J(in.coef[8]), K(in.coef[9]);
  const Q ox(in.o[0]), oy(in.o[1]), oz(in.o[2]), dx(in.d[0]), dy(in.d[1]), dz(in.d[2]);
  Q a = A * dx * dx + B * dx * dy + C * dx * dz + D * dy * dy + E * dy * dz + F * dz * dz;
  Q b = 2 * (A * ox * dx + D * oy * dy + F * oz * dz) + B * (ox * dy + oy * dx) +
        C * (ox * dz + oz * dx) + E * (oy * dz + oz * dy) + G * dx + H * dy + J * dz;
  Q c = A * ox * ox + B * ox * oy + C * ox * oz + D * oy * oy + E * oy * oz + F * oz * oz +
        G * ox + H * oy + J * oz + K;
  return solve_ray(ExactQuadratic(std::move(a), std::move(b), std::move(c)), formats);
}

QuadraticResult reference_quadratic(double a, double b, double c, unsigned formats) {
  ExactQuadratic k{Q(a), Q(b), Q(c)};
  QuadraticResult r;
  if (sgn(k.a) == 0) {
    if (sgn(k.b) == 0) {
      r.verdict = QuadraticVerdict::degenerate;
      return r;
    }
    r.verdict = QuadraticVerdict::linear;
    r.root_count = 1;
    r.roots[0] = detail::round_all(Q(-k.c / k.b), formats);
    return r;
  }
  r.cancellation_bits = detail::cancellation_bits(Q(k.b * k.b), Q(4 * k.a * k.c));
  r.grazing = grazing_from_discriminant(k);
  const int s = sgn(k.disc);
  if (s < 0) {
    r.verdict = QuadraticVerdict::none;
  } else if (s == 0) {
    r.verdict = QuadraticVerdict::one;
    r.root_count = 1;
    r.roots[0] = detail::round_all(Q(-k.b / (2 * k.a)), formats);
  } else {
    r.verdict = QuadraticVerdict::two;
    r.root_count = 2;
    r.roots[0] = simple_root(k, true, formats).rounded;
    r.roots[1] = simple_root(k, false, formats).rounded;
  }
  return r;
}

std::optional<Rounded> reference_herbie(double a, double b, double c, int sign, unsigned formats) {
  ExactQuadratic k{Q(a), Q(b), Q(c)};
  if (sgn(k.a) == 0 || sgn(k.disc) < 0) return std::nullopt;
  if (sgn(k.disc) == 0) return detail::round_all(Q(-k.b / (2 * k.a)), formats);
  const bool larger = herbie_is_larger_root(a, sign);
  const Root value(Q(-k.b / (2 * k.a)), Q(Q(sign) / (2 * k.a)), k.disc);
  Mpfr g;
  guess_root(g.v, k, !larger);
  Rounded r = detail::round_all(value, g.v, formats);
  return r;
}

// ================================================================ fast
//
// Integers on scaled doubles. Every double is M 2^e with M a 53-bit integer;
// over a common exponent E ≤ every e, each input is the integer x / 2^E and
// a, b, c become integers A, B, C over one common power of two, which the
// roots, the cancellation and the grazing parameter do not see (they are
// ratios). No gcd is ever taken.

std::atomic<unsigned long long> g_filtered{0}, g_exact{0};

using detail::common_exponent;
using detail::round_ratio;
using detail::scaled;

struct Z3 {
  mpz_class x, y, z;
};
Z3 z3(const double v[3], long E) { return {scaled(v[0], E), scaled(v[1], E), scaled(v[2], E)}; }
mpz_class zdot(const Z3& a, const Z3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// MPFR copies of exact integers at the guess precision (relative error
// ≤ u = 2^-192 each).
struct Approx {
  Mpfr A, B, C, D;
  Approx(const mpz_class& a, const mpz_class& b, const mpz_class& c, const mpz_class& d) {
    mpfr_set_z(A.v, a.get_mpz_t(), MPFR_RNDN);
    mpfr_set_z(B.v, b.get_mpz_t(), MPFR_RNDN);
    mpfr_set_z(C.v, c.get_mpz_t(), MPFR_RNDN);
    mpfr_set_z(D.v, d.get_mpz_t(), MPFR_RNDN);
  }
};

// Error bound of the stable-form guess. With u = 2^-192 and each of A, B, C,
// Δ, √, +, /, / rounded to nearest once (relative error ≤ u), and b and √Δ
// of the same sign (no cancellation in b + sign(b)√Δ), each root carries a
// relative error below 8u. Near a double root the two approximations may be
// ordered wrongly, but only when the roots are within 16u of each other, so
// the one taken is within 24u of the one wanted. 2^-186 = 64u covers both.
constexpr int kRootRelExp = -186;
struct IntQuadratic {
  mpz_class A, B, C, D;  // D = B² − 4AC
};

Rounded round_simple_root(const IntQuadratic& k, const Approx& ap, bool smaller, unsigned formats) {
  if (formats == 0) return {};
  Mpfr g;
  detail::stable_root_guess(g.v, ap.A.v, ap.B.v, ap.C.v, ap.D.v, sgn(k.B), smaller);
  return detail::round_all_filtered(g.v, kRootRelExp, formats, [&] {
    return CGAL::make_root_of_2(Q(k.A), Q(k.B), Q(k.C), smaller);
  });
}

double int_grazing(const IntQuadratic& k) {
  mpz_class b2 = k.B * k.B, ac4 = 4 * k.A * k.C;
  mpz_class big = abs(b2) > abs(ac4) ? mpz_class(abs(b2)) : mpz_class(abs(ac4));
  if (sgn(big) == 0) return 0.0;
  return detail::ratio_rn(mpz_class(-k.D), big);
}

RayQuadricResult integer_solve_ray(const IntQuadratic& k, unsigned formats) {
  RayQuadricResult r;
  if (sgn(k.A) == 0) {
    if (sgn(k.B) == 0) {
      if (sgn(k.C) == 0) {
        r.verdict = RayVerdict::on_surface;
        r.has_t = true;
        r.t = detail::round_all(Q(0), formats);
        if (formats & kExactT) r.t_exact = detail::rational_real(Q(0), r.t);
      }
      return r;
    }
    r.root_count = 1;
    r.roots[0] = round_ratio(mpz_class(-k.C), k.B, formats);
    if (sgn(k.C) * sgn(k.B) <= 0) {  // −C/B ≥ 0
      r.verdict = RayVerdict::hit;
      r.has_t = true;
      r.t = r.roots[0];
      if (formats & kExactT) r.t_exact = detail::rational_real(mpz_class(-k.C), k.B, r.t);
    }
    return r;
  }
  r.discriminant_sign = sgn(k.D);
  r.cancellation_bits = detail::cancellation_bits(mpz_class(k.B * k.B), mpz_class(4 * k.A * k.C));
  r.grazing = int_grazing(k);
  if (r.discriminant_sign < 0) return r;
  if (r.discriminant_sign == 0) {
    r.root_count = 1;
    r.roots[0] = round_ratio(mpz_class(-k.B), mpz_class(2 * k.A), formats);
    if (sgn(k.B) * sgn(k.A) <= 0) {  // −B/2A ≥ 0
      r.verdict = RayVerdict::tangent;
      r.has_t = true;
      r.t = r.roots[0];
      if (formats & kExactT) r.t_exact = detail::rational_real(mpz_class(-k.B), mpz_class(2 * k.A), r.t);
    }
    return r;
  }
  // Two simple roots r1 < r2. Vieta: product P = C/A, sum S = −B/A.
  // r1 ≥ 0 iff P ≥ 0 and S ≥ 0; r2 < 0 iff P > 0 and S < 0.
  const int P = sgn(k.C) * sgn(k.A), S = -sgn(k.B) * sgn(k.A);
  const bool first = P >= 0 && S >= 0;
  const bool second = !(P > 0 && S < 0);
  Approx ap(k.A, k.B, k.C, k.D);
  r.root_count = 2;
  r.roots[0] = round_simple_root(k, ap, true, formats);
  r.roots[1] = round_simple_root(k, ap, false, formats);
  if (first || second) {
    r.verdict = RayVerdict::hit;
    r.has_t = true;
    r.t = first ? r.roots[0] : r.roots[1];
    if (formats & kExactT) r.t_exact = detail::quadratic_real(Q(k.A), Q(k.B), Q(k.C), first, r.t);
  }
  return r;
}

IntQuadratic int_quadratic(mpz_class A, mpz_class B, mpz_class C) {
  IntQuadratic k{std::move(A), std::move(B), std::move(C), 0};
  k.D = k.B * k.B - 4 * k.A * k.C;
  return k;
}

// The sphere's quadratic in scaled integers, and 4 a r² on the same scale.
IntQuadratic sphere_int(const SphereInput& in, mpz_class& den) {
  const long E = common_exponent({in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2], in.center[0],
                                  in.center[1], in.center[2], in.radius});
  const Z3 o = z3(in.o, E), d = z3(in.d, E), c = z3(in.center, E);
  const Z3 f{o.x - c.x, o.y - c.y, o.z - c.z};
  const mpz_class R = scaled(in.radius, E);
  const mpz_class dd = zdot(d, d), rr = R * R;
  den = 4 * dd * rr;
  return int_quadratic(dd, 2 * zdot(d, f), zdot(f, f) - rr);
}
// e = h²/r² − 1 = −Δ / (4 a r²); δ = e / (√(1 + e) + 1), as in the reference.
double sphere_grazing(const IntQuadratic& k, const mpz_class& den) {
  const double ed = detail::ratio_rn(mpz_class(-k.D), den);
  const double h_over_r = std::sqrt(detail::ratio_rn(mpz_class(den - k.D), den));
  return ed / (h_over_r + 1.0);
}

RayQuadricResult integer_sphere(const SphereInput& in, unsigned formats) {
  mpz_class den;
  const IntQuadratic k = sphere_int(in, den);
  RayQuadricResult res = integer_solve_ray(k, formats);
  res.grazing = sphere_grazing(k, den);
  return res;
}

IntQuadratic quadric_int(const QuadricInput& in) {
  const double* q = in.coef;
  const long Ek = common_exponent({q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8], q[9]});
  // Ex ≤ 0, so that the linear terms and K scale up by integer powers of 2.
  const long Ex = std::min(0L, common_exponent({in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]}));
  mpz_class K[10];
  for (int i = 0; i < 10; ++i) K[i] = scaled(q[i], Ek);
  const Z3 o = z3(in.o, Ex), d = z3(in.d, Ex);
  const mpz_class s = detail::pow2(-Ex);
  const auto& [A, B, C, D, E, F, G, H, J, KK] = K;
  const mpz_class &ox = o.x, &oy = o.y, &oz = o.z, &dx = d.x, &dy = d.y, &dz = d.z;
  mpz_class a = A * dx * dx + B * dx * dy + C * dx * dz + D * dy * dy + E * dy * dz + F * dz * dz;
  mpz_class b = 2 * (A * ox * dx + D * oy * dy + F * oz * dz) + B * (ox * dy + oy * dx) +
                C * (ox * dz + oz * dx) + E * (oy * dz + oz * dy) + s * (G * dx + H * dy + J * dz);
  mpz_class c = A * ox * ox + B * ox * oy + C * ox * oz + D * oy * oy + E * oy * oz + F * oz * oz +
                s * (G * ox + H * oy + J * oz) + s * s * KK;
  return int_quadratic(std::move(a), std::move(b), std::move(c));
}
RayQuadricResult integer_quadric(const QuadricInput& in, unsigned formats) { return integer_solve_ray(quadric_int(in), formats); }

IntQuadratic int_quadratic_of(double a, double b, double c) {
  const long E = common_exponent({a, b, c});
  return int_quadratic(scaled(a, E), scaled(b, E), scaled(c, E));
}

QuadraticResult integer_quadratic(double a, double b, double c, unsigned formats) {
  const IntQuadratic k = int_quadratic_of(a, b, c);
  QuadraticResult r;
  if (sgn(k.A) == 0) {
    if (sgn(k.B) == 0) {
      r.verdict = QuadraticVerdict::degenerate;
      return r;
    }
    r.verdict = QuadraticVerdict::linear;
    r.root_count = 1;
    r.roots[0] = round_ratio(mpz_class(-k.C), k.B, formats);
    return r;
  }
  r.cancellation_bits = detail::cancellation_bits(mpz_class(k.B * k.B), mpz_class(4 * k.A * k.C));
  r.grazing = int_grazing(k);
  const int s = sgn(k.D);
  if (s < 0) {
    r.verdict = QuadraticVerdict::none;
  } else if (s == 0) {
    r.verdict = QuadraticVerdict::one;
    r.root_count = 1;
    r.roots[0] = round_ratio(mpz_class(-k.B), mpz_class(2 * k.A), formats);
  } else {
    Approx ap(k.A, k.B, k.C, k.D);
    r.verdict = QuadraticVerdict::two;
    r.root_count = 2;
    r.roots[0] = round_simple_root(k, ap, true, formats);
    r.roots[1] = round_simple_root(k, ap, false, formats);
  }
  return r;
}

std::optional<Rounded> integer_herbie(double a, double b, double c, int sign, unsigned formats) {
  const IntQuadratic k = int_quadratic_of(a, b, c);
  if (sgn(k.A) == 0 || sgn(k.D) < 0) return std::nullopt;
  if (sgn(k.D) == 0) return round_ratio(mpz_class(-k.B), mpz_class(2 * k.A), formats);
  const bool larger = herbie_is_larger_root(a, sign);
  Approx ap(k.A, k.B, k.C, k.D);
  return round_simple_root(k, ap, !larger, formats);
}

// ================================================================ filtered
//
// The filtered stage (exact/filter.hpp has the arithmetic and its bounds):
// the quadratic a t² + 2h t + c (h = b/2, exact) in double-word values with
// proven error bounds. Signs decide the verdict as the integer method does
// (Vieta), Δ' = h² − a c = Δ/4 decides how many roots; the roots by the
// stable form q = −(h + sign(h)√Δ'), roots q/a and c/q (no cancellation in
// q: h and sign(h)√Δ' share a sign), each rounded where its enclosure
// proves it; the cancellation and the grazing parameter are the same
// ratios as the exact stage's (the factor 4 cancels) rounded the same way.
// Any step it cannot prove returns false, and the caller answers by the
// integer method — but for the figures alone: where their bounds cannot prove
// them (near tangency, where Δ cancels beyond double-word precision), they
// come from the exact integers, the verdict and roots staying filtered.
// Not filtered (the integer method answers): a = 0 or Δ = 0
// exactly, and the exact-t, normal and transformed paths.

namespace flt = filter;
using flt::BV;


// What the filtered solve proves, in the terms of both result structs.
struct FilteredSolve {
  bool linear = false;  // a = 0 exactly: one root −c/b, or none (b = 0)
  int disc_sign = 0;
  bool first = false, second = false;  // Vieta: the smaller root ≥ 0; some root ≥ 0
  int root_count = 0;
  Rounded roots[2];
  double cancellation_bits = 0, grazing = 0;
  BV big;  // max(h², |ac|), for the figures' second try (filtered_sphere)
};

// One simple root: v rounded to the formats, or the error-free zero.
bool filtered_root(const BV& v, unsigned formats, Rounded& out) {
  if (flt::sign(v) == 0) {
    out = detail::round_all(Q(0), formats);
    return true;
  }
  return flt::round_all(v, formats, out);
}

// The figures from Δ' (disc, of sign sd ≠ 0), max(h², |ac|) (big) and, for
// a sphere, a and r² (r2) and |f × d|² (cross2, where given): the
// cancellation log2(big / |Δ'|) ≥ 0 and the grazing, each as the exact
// stage rounds it; false where a rounding is unproven (the outputs then
// unspecified).
bool filtered_figures(const BV& big, const BV& disc, int sd, const BV& a, const BV* r2, const BV* cross2,
                      double& cancellation, double& grazing) {
  const BV adisc = sd > 0 ? disc : flt::neg(disc);
  double bits = 0;
  bool ok = flt::log2_ratio(big, adisc, bits);
  cancellation = std::max(0.0, bits);
  if (ok && r2) {
    // e = −Δ'/(a r²), and (a r² − Δ')/(a r²) = 1 + e (from e's enclosure:
    // one more bounded sum, no second division), each rounded to double.
    const BV ar2 = flt::mul(a, *r2);
    const BV e = flt::div(flt::neg(disc), ar2);
    ok = flt::round<double>(e, grazing);
    double one_plus_e = 0;
    // (round_d: a line through the centre gives an error-free 0.)
    ok = ok && flt::round_d(cross2 ? flt::div(*cross2, ar2) : flt::add(flt::exact(1), e), one_plus_e);
    grazing = grazing / (std::sqrt(one_plus_e) + 1.0);
  } else if (ok) {
    ok = flt::round<double>(flt::div(flt::neg(disc), big), grazing);
  }
  return ok;
}

// `r2` (the sphere's r², with its a) asks for the sphere's grazing figure
// (h − r)/r; without it, −Δ / max(b², |4ac|).
// The figures, when the filter cannot prove them, from the exact integers
// (the integer method's own computation); `figures_exact` says so.
// `cross2`, given with r2 (a sphere's |f × d|², Lagrange's identity:
// Δ' = a r² − |f × d|²), gives another enclosure of Δ' (the tighter is
// used) and the grazing's 1 + e = |f × d|²/(a r²) without the cancellation
// of 1 − Δ'/(a r²) on a line near the centre.
bool filtered_solve(const BV& a, const BV& h, const BV& c, const BV* r2, unsigned formats, FilteredSolve& out,
                    bool& figures_exact, const BV* cross2 = nullptr, bool count_figures = true,
                    const BV* disc_given = nullptr) {
  figures_exact = false;
  if (flt::sign(a) == 0) {
    // a = 0 exactly (every operation forming it exact): the linear root
    // −c/b = −c/(2h), hit when it is ≥ 0; no discriminant, no figures (NaN).
    const int sh = flt::sign(h), sc = flt::sign(c);
    if (!flt::decided(decision::quadric_signs, sh != 2 && sc != 2)) return false;
    out.linear = true;
    out.cancellation_bits = out.grazing = std::numeric_limits<double>::quiet_NaN();
    if (sh == 0) {  // b = 0: every t a root (c = 0) or none
      out.first = sc == 0;
      return true;
    }
    out.root_count = 1;
    out.first = sc * sh <= 0;
    const BV root = flt::div(flt::neg(c), flt::add(h, h));
    return flt::decided(decision::quadric_roots, filtered_root(root, formats, out.roots[0]));
  }
  const BV h2 = flt::mul(h, h), ac = flt::mul(a, c);
  // Δ' as h² − ac, or as a r² − |f × d|² where that is tighter.
  BV disc = flt::sub(h2, ac);
  if (disc_given) {
    if (disc_given->err < disc.err) disc = *disc_given;
  } else if (cross2 && r2) {
    const BV lagrange = flt::sub(flt::mul(a, *r2), *cross2);
    if (lagrange.err < disc.err) disc = lagrange;
  }
  const int sa = flt::sign(a), sh = flt::sign(h), sc = flt::sign(c), sd = flt::sign(disc), sac = flt::sign(ac);
  // max(h², |ac|): h² − |ac| is Δ' itself when ac ≥ 0.
  const int sbig = sac >= 0 ? sd : flt::sign(flt::add(h2, ac));
  if (!flt::decided(decision::quadric_signs, sa != 0 && sa != 2 && sh != 2 && sc != 2 && sd != 0 && sd != 2 &&
                                                  sac != 2 && sbig != 2))
    return false;
  out.disc_sign = sd;
  const int P = sc * sa, S = -sh * sa;
  out.first = P >= 0 && S >= 0;
  out.second = !(P > 0 && S < 0);
  if (sd > 0 && formats == 0) {
    out.root_count = 2;  // no format asked: the roots stay unrounded (NaN), as the fast stage leaves them
  } else if (sd > 0) {
    const BV root = flt::sqrt(disc);
    const BV q = sh >= 0 ? flt::neg(flt::add(h, root)) : flt::sub(root, h);
    const int sq = flt::sign(q);
    bool ok = sq == 1 || sq == -1;
    if (ok) {
      const BV x1 = flt::div(q, a), x2 = flt::div(c, q);
      // q/a is the smaller root when a and q have opposite signs.
      const bool x1_smaller = (sa > 0) == (sq < 0);
      ok = filtered_root(x1_smaller ? x1 : x2, formats, out.roots[0]) &&
           filtered_root(x1_smaller ? x2 : x1, formats, out.roots[1]);
    }
    if (!flt::decided(decision::quadric_roots, ok)) return false;
    out.root_count = 2;
  }
  // Figures: cancellation log2(max(h², |ac|) / |Δ'|) ≥ 0, and the grazing.
  out.big = sbig >= 0 ? h2 : (sac >= 0 ? ac : flt::neg(ac));
  const bool ok = filtered_figures(out.big, disc, sd, a, r2, cross2, out.cancellation_bits, out.grazing);
  figures_exact = !ok;
  if (count_figures) flt::count(decision::quadric_figures, ok);
  return true;
}

// The exact figures of an integer quadratic (A ≠ 0), as integer_solve_ray
// computes them.
void exact_figures(const IntQuadratic& k, double& cancellation, double& grazing) {
  cancellation = detail::cancellation_bits(mpz_class(k.B * k.B), mpz_class(4 * k.A * k.C));
  grazing = int_grazing(k);
}

bool filtered_ray(const BV& a, const BV& h, const BV& c, const BV* r2, unsigned formats, RayQuadricResult& r,
                  bool& figures_exact, const BV* cross2 = nullptr, BV* big = nullptr,
                  const BV* disc_given = nullptr) {
  FilteredSolve s;
  // (With `big` asked for, the caller tries the figures again and counts them.)
  if (!filtered_solve(a, h, c, r2, formats, s, figures_exact, cross2, big == nullptr, disc_given)) return false;
  if (big) *big = s.big;
  if (s.linear) {
    if (s.root_count == 0) {
      if (s.first) {  // the ray lies on the surface
        r.verdict = RayVerdict::on_surface;
        r.has_t = true;
        r.t = detail::round_all(Q(0), formats);
      }
      return true;
    }
    r.root_count = 1;
    r.roots[0] = s.roots[0];
    if (s.first) {
      r.verdict = RayVerdict::hit;
      r.has_t = true;
      r.t = s.roots[0];
    }
    return true;
  }
  r.discriminant_sign = s.disc_sign;
  r.cancellation_bits = s.cancellation_bits;
  r.grazing = s.grazing;
  r.root_count = s.root_count;
  r.roots[0] = s.roots[0], r.roots[1] = s.roots[1];
  if (s.root_count == 2 && (s.first || s.second)) {
    r.verdict = RayVerdict::hit;
    r.has_t = true;
    r.t = s.first ? s.roots[0] : s.roots[1];
  }
  return true;
}

BV half(const BV& x) { return {x.hi / 2, x.lo / 2, x.err / 2}; }  // exact in the filter's range

// A value whose bound exceeds this fraction of it is recomputed the more
// accurate way (filtered_sphere): a cheap test, the dearer form only where
// the first kept fewer than 80 bits (an f80 rounding needs some 66).
constexpr double kNearRel = 0x1p-80;

// The filtered answers write into `r`, a fresh result (the caller's return
// value: a result is some 250 bytes, copied twice through an optional before).
bool filtered_sphere(const SphereInput& in, unsigned formats, RayQuadricResult& r) {
  if (!flt::all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2], in.center[0], in.center[1],
                         in.center[2], in.radius))
    return flt::decided(decision::quadric_signs, false);  // beyond the filter's range
  BV f[3], d[3];
  for (int i = 0; i < 3; ++i) f[i] = flt::sum_exact(in.o[i], -in.center[i]), d[i] = flt::exact(in.d[i]);
  const BV a = flt::add(flt::add(flt::prod_exact(in.d[0], in.d[0]), flt::prod_exact(in.d[1], in.d[1])),
                        flt::prod_exact(in.d[2], in.d[2]));
  const BV h = flt::dot3(f, d);
  const BV r2 = flt::prod_exact(in.radius, in.radius);
  BV c = flt::sub(flt::dot3(f, f), r2);
  // Where c = |f|² − r² cancels (an origin near the surface: its small
  // root c/q needs c to its own precision, not its terms'), c from the
  // error-free expansion of its terms: f_i = fh_i + fl_i exactly, so
  // f_i² = fh² + 2 fh fl + fl², each product a 2Prod, and −r² (2Prod).
  if (!(c.err <= kNearRel * std::fabs(c.hi))) {
    double t[20];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      const flt::DW p = flt::two_prod(f[i].hi, f[i].hi), q = flt::two_prod(f[i].hi, f[i].lo),
                    l = flt::two_prod(f[i].lo, f[i].lo);
      t[n++] = p.hi, t[n++] = p.lo, t[n++] = 2 * q.hi, t[n++] = 2 * q.lo, t[n++] = l.hi, t[n++] = l.lo;
    }
    t[n++] = -r2.hi, t[n++] = -r2.lo;
    const BV better = flt::distilled_sum(t, n);
    if (better.err < c.err) c = better;
  }
  // Where Δ' = h² − ac cancels beyond what a far sphere leaves (h² and ac
  // both ≈ a|f|²), Δ' by Lagrange's identity instead: h² − ac =
  // (f·d)² − |d|²(|f|² − r²) = a r² − |f × d|², each component of f × d
  // from the error-free expansion of its four products (f_y d_z − f_z d_y
  // with f = fh + fl), so that only the grazing's own cancellation
  // (a r² against |f × d|²) remains: filtered_solve forms it from |f × d|²
  // and takes the tighter.
  // The same |f × d|² gives the grazing's 1 + e = |f × d|²/(a r²) where
  // the line passes so near the centre that 1 − Δ'/(a r²) cancels.
  // Which, by plain doubles (only the choice of form rests on them; each
  // form's bound is rigorous): h² − ac losing more than 26 of double-word's
  // ~106 bits, or Δ' within 2^-30 of a r².
  const double hh = h.hi * h.hi, acd = a.hi * c.hi, de = hh - acd;
  BV cross2, disc_accurate;
  bool lagrange = false, accurate = false;
  const bool disc_cancels = !(std::fabs(de) >= 0x1p-26 * std::max(std::fabs(hh), std::fabs(acd)));
  const bool through_centre = de >= (1 - 0x1p-30) * (a.hi * r2.hi);
  // Near tangency (Δ' below 2^-40 a r², by plain doubles: only the choice
  // rests on them), where the double-word Lagrange form would leave Δ' too
  // few bits for the figures: the accurate form (filter::sphere_lagrange) for the
  // signs, the roots and the figures at once.
  if (!through_centre && !(std::fabs(de) >= 0x1p-40 * (a.hi * r2.hi)) &&
      flt::sphere_lagrange(f, in.d, r2, disc_accurate)) {
    accurate = true;  // (1 + e from e: no |f × d|², which only a line near the centre needs)
  } else if (disc_cancels || through_centre) {
    BV cross[3];
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const flt::DW p1 = flt::two_prod(f[j].hi, in.d[k]), p2 = flt::two_prod(f[j].lo, in.d[k]),
                    p3 = flt::two_prod(f[k].hi, in.d[j]), p4 = flt::two_prod(f[k].lo, in.d[j]);
      double t[8] = {p1.hi, p1.lo, p2.hi, p2.lo, -p3.hi, -p3.lo, -p4.hi, -p4.lo};
      cross[i] = flt::distilled_sum(t, 8);
    }
    cross2 = flt::dot3(cross, cross);
    lagrange = true;
  }
  bool figures_exact = false;
  BV big;
  if (!filtered_ray(a, h, c, &r2, formats, r, figures_exact, lagrange ? &cross2 : nullptr, &big,
                    accurate ? &disc_accurate : nullptr))
    return false;
  // Where the figures' bounds still fail (near tangency, where neither
  // double-word nor the accurate form above leaves Δ' the bits a figure's
  // rounding needs; rare since the accurate form), Δ' = a r² − |f × d|²
  // exactly, as an expansion (exact/filter.hpp): each component of f × d the exact sum of
  // four 2Prods (f = fh + fl exactly), its square by the products of its
  // components, a r² = Σ d_i² r² by 2Prods of 2Prods; then Δ' and |f × d|²
  // bounded to their own ~2^-104 and the figures as before. The integers
  // only where even these leave a rounding on a midpoint.
  if (figures_exact && r.discriminant_sign != 0) {
    flt::Expansion cross2x, ar2x;
    for (int i = 0; i < 3; ++i) {
      const flt::Expansion ci = flt::cross_component(f, in.d, i);
      for (int p = 0; p < ci.n; ++p) {  // ci² = Σ c_p² + 2 Σ_{p<q} c_p c_q
        cross2x.add_product(ci.e[p], ci.e[p]);
        for (int q = p + 1; q < ci.n; ++q) cross2x.add_product(2 * ci.e[p], ci.e[q]);
      }
      const flt::DW di2 = flt::two_prod(in.d[i], in.d[i]);
      ar2x.add_product(di2.lo, r2.lo), ar2x.add_product(di2.lo, r2.hi);
      ar2x.add_product(di2.hi, r2.lo), ar2x.add_product(di2.hi, r2.hi);
    }
    const flt::Expansion discx = flt::combined(ar2x, 1, cross2x, -1);
    if (!discx.overflow && discx.sign() == r.discriminant_sign) {
      const BV disc = flt::bounded(discx), cross = flt::bounded(cross2x);
      double bits = 0, grazing = 0;
      if (filtered_figures(big, disc, r.discriminant_sign, a, &r2, &cross, bits, grazing)) {
        r.cancellation_bits = bits, r.grazing = grazing;
        figures_exact = false;
      }
    }
  }
  flt::count(decision::quadric_figures, !figures_exact);
  if (figures_exact) {
    mpz_class den;
    const IntQuadratic k = sphere_int(in, den);
    double grazing_unused = 0;
    exact_figures(k, r.cancellation_bits, grazing_unused);
    r.grazing = sphere_grazing(k, den);
  }
  return true;
}

bool filtered_quadric(const QuadricInput& in, unsigned formats, RayQuadricResult& r) {
  const double* q = in.coef;
  if (!flt::all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]) ||
      !flt::all_in_range(q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8], q[9]))
    return flt::decided(decision::quadric_signs, false);  // beyond the filter's range
  using flt::exact;
  using flt::mul;
  using flt::add;
  using flt::prod_exact;
  const double ox = in.o[0], oy = in.o[1], oz = in.o[2], dx = in.d[0], dy = in.d[1], dz = in.d[2];
  auto m3 = [](double x, double y, double z) { return mul(prod_exact(x, y), exact(z)); };
  // a = A dx² + B dx dy + C dx dz + D dy² + E dy dz + F dz²
  const BV a = add(add(add(m3(q[0], dx, dx), m3(q[1], dx, dy)), add(m3(q[2], dx, dz), m3(q[3], dy, dy))),
                   add(m3(q[4], dy, dz), m3(q[5], dz, dz)));
  // h = b/2 = A ox dx + D oy dy + F oz dz + (B(ox dy + oy dx) + C(ox dz + oz dx) + E(oy dz + oz dy)
  //     + G dx + H dy + J dz)/2
  const BV sq = add(add(m3(q[0], ox, dx), m3(q[3], oy, dy)), m3(q[5], oz, dz));
  const BV mixed = add(add(add(mul(exact(q[1]), add(prod_exact(ox, dy), prod_exact(oy, dx))),
                               mul(exact(q[2]), add(prod_exact(ox, dz), prod_exact(oz, dx)))),
                           mul(exact(q[4]), add(prod_exact(oy, dz), prod_exact(oz, dy)))),
                       add(add(prod_exact(q[6], dx), prod_exact(q[7], dy)), prod_exact(q[8], dz)));
  const BV h = add(sq, half(mixed));
  // c = A ox² + B ox oy + C ox oz + D oy² + E oy oz + F oz² + G ox + H oy + J oz + K
  const BV c = add(add(add(add(m3(q[0], ox, ox), m3(q[1], ox, oy)), add(m3(q[2], ox, oz), m3(q[3], oy, oy))),
                       add(m3(q[4], oy, oz), m3(q[5], oz, oz))),
                   add(add(add(prod_exact(q[6], ox), prod_exact(q[7], oy)), prod_exact(q[8], oz)), exact(q[9])));
  bool figures_exact = false;
  if (!filtered_ray(a, h, c, nullptr, formats, r, figures_exact)) return false;
  if (figures_exact) exact_figures(quadric_int(in), r.cancellation_bits, r.grazing);
  return true;
}

std::optional<QuadraticResult> filtered_quadratic_in_range(double a, double b, double c, unsigned formats) {
  FilteredSolve s;
  bool figures_exact = false;
  if (!filtered_solve(flt::exact(a), flt::exact(b / 2), flt::exact(c), nullptr, formats, s, figures_exact))
    return std::nullopt;
  if (figures_exact) exact_figures(int_quadratic_of(a, b, c), s.cancellation_bits, s.grazing);
  QuadraticResult r;
  if (s.linear) {
    r.verdict = s.root_count == 1 ? QuadraticVerdict::linear : QuadraticVerdict::degenerate;
    r.root_count = s.root_count;
    r.roots[0] = s.roots[0];
    return r;
  }
  r.verdict = s.disc_sign > 0 ? QuadraticVerdict::two : QuadraticVerdict::none;
  r.root_count = s.root_count;
  r.roots[0] = s.roots[0], r.roots[1] = s.roots[1];
  r.cancellation_bits = s.cancellation_bits;
  r.grazing = s.grazing;
  return r;
}

// A quadratic beyond the filter's range (Herbie's bit patterns: exponents
// anywhere in ±1074) scaled into it, where the exponents allow: with
// A = a 2^(2k+s), B = b 2^(k+s), C = c 2^s (exact: every scaled value is
// normal), A y² + B y + C = 2^s (a (2^k y)² + b (2^k y) + c), so the roots
// are y = t 2^-k; the verdict, the cancellation (max(B², |4AC|)/|B² − 4AC|)
// and the grazing parameter (−Δ/max(B², |4AC|)) are unchanged, Δ and both
// terms scaling by 2^(2k+2s). For a k, s is filter::RangeShift's on the
// exponents of a 2^2k, b 2^k and c; k is tried at 0 and where it equalises
// two of them (each pair's, and its neighbours: the spread is piecewise
// linear in k). A root rounded for y is t's rounding times 2^k wherever
// both are normal numbers of the format (the grid and its midpoints scale
// alike); where t is not (a subnormal or overflowing root), the exact stage
// answers.
struct QuadraticShift {
  int s = 0, k = 0;
};
std::optional<QuadraticShift> quadratic_shift(double a, double b, double c) {
  const double x[3] = {a, b, c};
  const int per_k[3] = {2, 1, 0};  // how the exponent of each moves with k
  int e[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    if (x[i] != 0) e[i] = flt::binary_exponent(x[i]);
  for (int k0 : {0, (e[2] - e[0]) / 2, e[2] - e[1], e[1] - e[0]})
    for (int k = k0 - 1; k <= k0 + 1; ++k) {
      flt::RangeShift range;
      for (int i = 0; i < 3; ++i)
        if (x[i] != 0) range.add_exponent(e[i] + per_k[i] * k);
      QuadraticShift sh{0, k};
      if (range.shift(sh.s)) return sh;
    }
  return std::nullopt;
}
// t's rounding in F from y's (t = y 2^k): y's rounding times 2^k where both
// are normal numbers of F; a zero only for a root that is exactly zero
// (`exact_zero`): a y that rounds to zero, or to a subnormal, in F has
// lost what t's rounding needs (regression: a root near 2^355 scaled to
// y below binary32's range was given as 0 in f32, not +inf); else false.
template <class F>
bool unscaled(F& x, int k, bool exact_zero) {
  if (std::isnan(x)) return true;  // a format not asked for
  if (x == 0) return exact_zero;
  if (std::isinf(x) || std::fabs(x) < std::numeric_limits<F>::min()) return false;
  x = std::ldexp(x, k);
  return std::isfinite(x) && std::fabs(x) >= std::numeric_limits<F>::min();
}

std::optional<QuadraticResult> filtered_quadratic(double a, double b, double c, unsigned formats) {
  if (flt::all_in_range(a, b, c)) return filtered_quadratic_in_range(a, b, c, formats);
  const auto sh = quadratic_shift(a, b, c);
  if (!sh) return flt::decided(decision::quadric_signs, false), std::nullopt;  // beyond the range, unscalable
  auto r = filtered_quadratic_in_range(std::ldexp(a, 2 * sh->k + sh->s), std::ldexp(b, sh->k + sh->s),
                                       std::ldexp(c, sh->s), formats);
  if (!r) return r;
  // With c = 0 one root is exactly 0: the smaller where −b/a > 0, else the
  // larger (the first where the other is absent: a or b zero).
  const int zero_root = c != 0 ? -1 : (a == 0 || b == 0 || (a > 0) != (b > 0)) ? 0 : 1;
  for (int i = 0; i < r->root_count; ++i) {
    const bool z = i == zero_root;
    if (!unscaled(r->roots[i].f32, sh->k, z) || !unscaled(r->roots[i].f64, sh->k, z) ||
        !unscaled(r->roots[i].f80, sh->k, z))
      return flt::decided(decision::quadric_roots, false), std::nullopt;
  }
  return r;
}

// ================================================================ transforms, normals
//
// A quadric yᵀS y + 2gᵀy + K in dyadics (exact/affine.hpp): under a
// transform, the model path scales model space by det (S, det·g, det²·K
// against the ray adj(o − b) + t adj d), the world path maps the quadric
// (det²·Q(A⁻¹(x − b)): S' = WᵀSW, g' = WᵀS w + det Wᵀg, K' = wᵀS w +
// 2 det gᵀw + det² K with W = adj A, w = −W b) against the world ray. Both
// give the ray's quadratic a t² + b t + c exactly, times a positive factor.

using detail::D3;
using detail::Dyadic;
using detail::dyadic;
using detail::ExactAffine;
using detail::d3;

struct DQuadric {
  Dyadic S[3][3];
  D3 g;
  Dyadic K;
};
Dyadic half(const Dyadic& x) { return sgn(x.m) == 0 ? x : Dyadic{x.m, x.e - 1}; }

DQuadric dquadric_of_sphere(const double c[3], double r) {
  DQuadric q;
  for (int i = 0; i < 3; ++i) {
    q.S[i][i] = dyadic(1);
    q.g[i] = -dyadic(c[i]);
  }
  const D3 C = d3(c);
  q.K = detail::dot(C, C) - dyadic(r) * dyadic(r);
  return q;
}
DQuadric dquadric_of(const double k[10]) {  // A B C D E F G H J K
  DQuadric q;
  q.S[0][0] = dyadic(k[0]), q.S[1][1] = dyadic(k[3]), q.S[2][2] = dyadic(k[5]);
  q.S[0][1] = q.S[1][0] = half(dyadic(k[1]));
  q.S[0][2] = q.S[2][0] = half(dyadic(k[2]));
  q.S[1][2] = q.S[2][1] = half(dyadic(k[4]));
  q.g = {half(dyadic(k[6])), half(dyadic(k[7])), half(dyadic(k[8]))};
  q.K = dyadic(k[9]);
  return q;
}
D3 mulv(const Dyadic S[3][3], const D3& v) {
  D3 r;
  for (int i = 0; i < 3; ++i) r[i] = S[i][0] * v[0] + S[i][1] * v[1] + S[i][2] * v[2];
  return r;
}
D3 mulTv(const Dyadic W[3][3], const D3& v) {  // Wᵀ v
  D3 r;
  for (int j = 0; j < 3; ++j) r[j] = W[0][j] * v[0] + W[1][j] * v[1] + W[2][j] * v[2];
  return r;
}
DQuadric model_scaled(const DQuadric& q, const ExactAffine& X) {
  DQuadric m = q;
  for (auto& x : m.g) x = X.det * x;
  m.K = X.det * X.det * q.K;
  return m;
}
DQuadric world_quadric(const DQuadric& q, const ExactAffine& X) {
  DQuadric w;
  const auto& W = X.adj;
  Dyadic SW[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) SW[i][j] = q.S[i][0] * W[0][j] + q.S[i][1] * W[1][j] + q.S[i][2] * W[2][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w.S[i][j] = W[0][i] * SW[0][j] + W[1][i] * SW[1][j] + W[2][i] * SW[2][j];
  const D3 wv = [&] {
    D3 r = mulv(W, {X.b[0], X.b[1], X.b[2]});
    for (auto& x : r) x = -x;
    return r;
  }();
  const D3 Sw = mulv(q.S, wv), WtSw = mulTv(W, Sw), Wtg = mulTv(W, q.g);
  for (int i = 0; i < 3; ++i) w.g[i] = WtSw[i] + X.det * Wtg[i];
  w.K = detail::dot(wv, Sw) + dyadic(2) * X.det * detail::dot(q.g, wv) + X.det * X.det * q.K;
  return w;
}
struct DRay {
  Dyadic a, b, c;
};
DRay along(const DQuadric& q, const D3& O, const D3& U) {
  const D3 SO = mulv(q.S, O), SU = mulv(q.S, U);
  return {detail::dot(U, SU), dyadic(2) * (detail::dot(U, SO) + detail::dot(q.g, U)),
          detail::dot(O, SO) + dyadic(2) * detail::dot(q.g, O) + q.K};
}
IntQuadratic int_of(const DRay& k) {
  const Dyadic all[3] = {k.a, k.b, k.c};
  const long E = common_exponent(all, all + 3);
  return int_quadratic(detail::scaled(k.a, E), detail::scaled(k.b, E), detail::scaled(k.c, E));
}

// The quadric's gradient (S y + g) at the first root t ≥ 0 of the ray
// O + t U, mapped by `map`ᵀ when given (the model path's adjᵀ), as a
// correctly rounded unit vector. t is rational (a linear or double root,
// or t = 0 on the surface) or (−b + σ√Δ)/2a with σ chosen by Vieta, as the
// solver chose the root.
Normal quadric_normal(const DQuadric& q, const D3& O, const D3& U, const DRay& k, const Dyadic (*map)[3],
                      unsigned formats) {
  // In integers (rationals would spend most of the time reducing
  // fractions): a, b, c over one power of two and α, β over another (t is
  // a ratio of the first, N = α + tβ homogeneous in the second); then
  // N scaled by the positive 2|a| (or |b| for a linear root) is
  //   sgn(a)·[(2aα − bβ) + σβ√Δ]   (simple root, σ as Vieta chose it)
  //   sgn(a)·(2aα − bβ)            (double root, t = −b/2a)
  //   sgn(b)·(bα − cβ)             (linear, t = −c/b), α (t = 0 on the surface).
  // k is the ray's quadratic along(q, O, U), as the solver had it.
  D3 alpha = mulv(q.S, O), beta = mulv(q.S, U);
  for (int i = 0; i < 3; ++i) alpha[i] = alpha[i] + q.g[i];
  if (map) alpha = mulTv(map, alpha), beta = mulTv(map, beta);
  const Dyadic kk[3] = {k.a, k.b, k.c};
  const long Ek = common_exponent(kk, kk + 3);
  const mpz_class a = detail::scaled(k.a, Ek), b = detail::scaled(k.b, Ek), c = detail::scaled(k.c, Ek);
  Dyadic ab[6];
  for (int i = 0; i < 3; ++i) ab[i] = alpha[i], ab[3 + i] = beta[i];
  const long Eg = common_exponent(ab, ab + 6);
  mpz_class A[3], B[3];
  for (int i = 0; i < 3; ++i) A[i] = detail::scaled(alpha[i], Eg), B[i] = detail::scaled(beta[i], Eg);
  mpz_class D = 0;
  detail::QS n[3];
  if (sgn(a) == 0) {
    for (int i = 0; i < 3; ++i) n[i].a = sgn(b) == 0 ? Q(A[i]) : Q(sgn(b) * (b * A[i] - c * B[i]));
  } else {
    D = b * b - 4 * a * c;
    int sigma = 0;
    if (sgn(D) <= 0) {
      D = 0;
    } else {
      const int P = sgn(c) * sgn(a), Ssum = -sgn(b) * sgn(a);
      const bool smaller = P >= 0 && Ssum >= 0;
      sigma = smaller ? -sgn(a) : sgn(a);
    }
    for (int i = 0; i < 3; ++i) {
      n[i].a = Q(sgn(a) * (2 * a * A[i] - b * B[i]));
      n[i].b = Q(sgn(a) * sigma * B[i]);
    }
  }
  return detail::unit_normal(n, Q(D), formats);
}

// The transformed (or, with X = nullptr, plain) ray × quadric on the model
// or world path; `sphere_r2` > 0 asks for the sphere's grazing figure
// (h − r)/r on the model path.
RayQuadricResult solve_quadric(const DQuadric& model, const double o[3], const double d[3], const ExactAffine* X,
                               Space space, unsigned formats, Method m, const Dyadic* sphere_r) {
  DQuadric q;
  D3 O, U;
  const Dyadic(*map)[3] = nullptr;
  if (!X) {
    q = model, O = d3(o), U = d3(d);
  } else if (space == Space::model) {
    q = model_scaled(model, *X);
    detail::model_ray(*X, o, d, O, U);
    map = X->adj;
  } else {
    q = world_quadric(model, *X);
    O = d3(o), U = d3(d);
  }
  const DRay k = along(q, O, U);
  RayQuadricResult r;
  if (m != Method::reference) r = integer_solve_ray(int_of(k), formats);
  else r = solve_ray(ExactQuadratic(to_q(k.a), to_q(k.b), to_q(k.c)), formats);
  if (sphere_r && (!X || space == Space::model)) {
    // e = h²/r² − 1 = −Δ / (4 a r²) for the (scaled) model sphere.
    const Q a = to_q(k.a), b = to_q(k.b), c = to_q(k.c);
    const Q R = X ? Q(to_q(X->abs_det) * to_q(*sphere_r)) : to_q(*sphere_r);
    const Q den = 4 * a * R * R, e = -(b * b - 4 * a * c) / den;
    const double ed = detail::to_double_rn(e);
    r.grazing = ed / (std::sqrt(detail::to_double_rn(Q(e + 1))) + 1.0);
  }
  if ((formats & kNormal) && r.has_t) r.normal = quadric_normal(q, O, U, k, map, formats);
  return r;
}

}  // namespace

namespace detail {
void count_filtered(bool decided) { (decided ? g_filtered : g_exact).fetch_add(1, std::memory_order_relaxed); }
}  // namespace detail

FilterStats filter_stats() { return {g_filtered.load(), g_exact.load()}; }

RayQuadricResult sphere(const SphereInput& in, unsigned formats, Method m) {
  pre::ray(in.o, in.d);
  pre::finite3(in.center, "center");
  pre::finite(in.radius, "radius");
  if (!(in.radius > 0)) throw BadInput("field \"radius\": must be > 0");
  // One result returned on every path (built in the caller's slot); a
  // filter that fails may have written into it, so the exact stage
  // replaces it whole.
  RayQuadricResult r;
  if (in.transform || (formats & kNormal)) {
    std::optional<ExactAffine> X;
    if (in.transform) X = detail::checked_affine(*in.transform);
    const Dyadic radius = dyadic(in.radius);
    r = solve_quadric(dquadric_of_sphere(in.center, in.radius), in.o, in.d, X ? &*X : nullptr, in.space, formats, m,
                      &radius);
  } else if (!(m == Method::filtered && !(formats & kExactT) && filtered_sphere(in, formats, r))) {
    r = m == Method::reference ? reference_sphere(in, formats) : integer_sphere(in, formats);
  }
  return r;
}
RayQuadricResult quadric(const QuadricInput& in, unsigned formats, Method m) {
  pre::ray(in.o, in.d);
  bool all_zero = true;
  for (double c : in.coef) {
    pre::finite(c, "coef");
    all_zero = all_zero && c == 0;
  }
  if (all_zero) throw BadInput("field \"coef\": every coefficient is zero (not a surface)");
  RayQuadricResult r;  // as in sphere()
  if (in.transform || (formats & kNormal)) {
    std::optional<ExactAffine> X;
    if (in.transform) X = detail::checked_affine(*in.transform);
    r = solve_quadric(dquadric_of(in.coef), in.o, in.d, X ? &*X : nullptr, in.space, formats, m, nullptr);
  } else if (!(m == Method::filtered && !(formats & kExactT) && filtered_quadric(in, formats, r))) {
    r = m == Method::reference ? reference_quadric(in, formats) : integer_quadric(in, formats);
  }
  return r;
}
QuadraticResult quadratic(double a, double b, double c, unsigned formats, Method m) {
  for (double x : {a, b, c}) pre::finite(x, "coef");
  if (m == Method::filtered)
    if (auto r = filtered_quadratic(a, b, c, formats)) return *r;
  return m == Method::reference ? reference_quadratic(a, b, c, formats) : integer_quadratic(a, b, c, formats);
}
std::optional<Rounded> herbie_quadratic(double a, double b, double c, int sign, unsigned formats, Method m) {
  for (double x : {a, b, c}) pre::finite(x, "coef");
  // Filtered: the quadratic's two proven roots (smaller first), of which
  // (−b + sign √Δ)/2a is the one herbie_is_larger_root picks. The filter
  // never proves Δ = 0, a = 0 or Δ < 0 gives no root.
  if (m == Method::filtered)
    if (auto r = filtered_quadratic(a, b, c, formats)) {
      if (r->verdict != QuadraticVerdict::two) return std::nullopt;
      return r->roots[herbie_is_larger_root(a, sign) ? 1 : 0];
    }
  return m == Method::reference ? reference_herbie(a, b, c, sign, formats) : integer_herbie(a, b, c, sign, formats);
}

}  // namespace graze::exact
