// exact/quadric.cpp — the exact oracle for the quadric family: the bare
// quadratic, general quadrics and spheres.
//
// The ray's quadratic a t² + b t + c is formed exactly in rationals from the
// given doubles; the verdict follows from exact signs; roots live in Q(√Δ) as
// CGAL Root_of_2 values (make_root_of_2), compared exactly with 0 and with
// rounding midpoints.
#include <stdexcept>

#include "exact/oracle.hpp"
#include "exact/rounding.hpp"

namespace graze::exact {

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
  Mpfr A(k.a), B(k.b), C(k.c), s(k.disc), q, x1, x2;
  mpfr_sqrt(s.v, s.v, MPFR_RNDN);
  if (sgn(k.b) >= 0) mpfr_add(q.v, B.v, s.v, MPFR_RNDN);
  else mpfr_sub(q.v, B.v, s.v, MPFR_RNDN);
  mpfr_div_si(q.v, q.v, -2, MPFR_RNDN);
  mpfr_div(x1.v, q.v, A.v, MPFR_RNDN);
  mpfr_div(x2.v, C.v, q.v, MPFR_RNDN);
  const bool first_is_smaller = mpfr_lessequal_p(x1.v, x2.v);
  mpfr_set(out, (first_is_smaller == smaller) ? x1.v : x2.v, MPFR_RNDN);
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
  return r;
}

struct QVec {
  Q x, y, z;
};
QVec qvec(const double v[3]) { return {Q(v[0]), Q(v[1]), Q(v[2])}; }
Q qdot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

}  // namespace

RayQuadricResult sphere(const SphereInput& in, unsigned formats) {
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

RayQuadricResult quadric(const QuadricInput& in, unsigned formats) {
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

QuadraticResult quadratic(double a, double b, double c, unsigned formats) {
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

std::optional<Rounded> herbie_quadratic(double a, double b, double c, int sign, unsigned formats) {
  ExactQuadratic k{Q(a), Q(b), Q(c)};
  if (sgn(k.a) == 0 || sgn(k.disc) < 0) return std::nullopt;
  if (sgn(k.disc) == 0) return detail::round_all(Q(-k.b / (2 * k.a)), formats);
  // (−b + s√Δ)/(2a) is the larger root when s/(2a) > 0, else the smaller.
  const bool larger = (sign > 0) == (sgn(k.a) > 0);
  const Root value(Q(-k.b / (2 * k.a)), Q(Q(sign) / (2 * k.a)), k.disc);
  Mpfr g;
  guess_root(g.v, k, !larger);
  Rounded r = detail::round_all(value, g.v, formats);
  return r;
}

}  // namespace graze::exact
