// gen/generators_quadric.cpp — the generators of the quadratic, sphere and quadric families.
#include "gen/generators.hpp"

#include "gen/geometry.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/quadric.hpp"
#include "src/families/sphere.hpp"

#include <cmath>

namespace graze::gen {

namespace {

using namespace geom;

// 3×3 rotation from a random unit quaternion (only + − × ÷ √).
using M3 = std::array<V, 3>;  // rows
M3 random_rotation(Rng& g) {
  double w, x, y, z, n2;
  do {
    w = g.uniform(-1, 1), x = g.uniform(-1, 1), y = g.uniform(-1, 1), z = g.uniform(-1, 1);
    n2 = w * w + x * x + y * y + z * z;
  } while (n2 > 1 || n2 < 0x1p-10);
  const double s = 2.0 / n2;
  return M3{V{1 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y)},
            V{s * (x * y + w * z), 1 - s * (x * x + z * z), s * (y * z - w * x)},
            V{s * (x * z - w * y), s * (y * z + w * x), 1 - s * (x * x + y * y)}};
}
V mul(const M3& m, V v) { return {dot(m[0], v), dot(m[1], v), dot(m[2], v)}; }

// ------------------------------------------------------------ sphere

Case sphere_case(V o, V d, V center, double r) { return Case::of(SphereCase{{o, d}, center, r}); }

// A direction from o whose line passes the centre at distance r (1 + rel)
// (rel > 0 on the miss side): at angle θ to the line from o to the centre,
// with D sin θ = r (1 + rel), D = |centre − o| > r (1 + rel). The rounding of
// d moves the line by about D·2^-53, so the nominal rel is only as good as
// (D/r)·2^-53; the oracle measures the exact one.
V grazing_direction(Rng& g, V o, V center, double r, double rel) {
  const V to_c = sub(center, o);
  const double D = std::sqrt(dot(to_c, to_c));
  const V u = scale(1.0 / D, to_c);
  const V w = perpendicular(g, u);
  const double s = r * (1.0 + rel) / D;
  return add(scale(std::sqrt((1.0 - s) * (1.0 + s)), u), scale(s, w));
}

Case sphere_uniform(Rng& g) {
  V center = box(g, 10);
  double r = g.uniform(0.1, 4);
  V o = box(g, 20);
  V target = add(center, scale(2 * r, g.in_ball3()));
  return sphere_case(o, sub(target, o), center, r);
}

Case sphere_grazing(Rng& g) {
  const long k = g.range(1, 52);
  const double side = g.sign();
  const double rel = side * std::ldexp(1.0, static_cast<int>(-k));
  V center = box(g, 4);
  double r = g.uniform(0.5, 2);
  V o = add(center, scale(r * g.uniform(2, 8), g.unit3()));
  Case c = sphere_case(o, grazing_direction(g, o, center, r, rel), center, r);
  c.grazing = rel;
  c.sweep_name = "log2_delta";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case sphere_far(Rng& g) {
  // k ≥ 1 and an origin jittered by at most r/4 per axis keep the origin
  // outside, at D ≥ 1.56 r > r (1 + rel) from the centre.
  const long k = g.range(1, 40);
  double r = g.uniform(0.5, 2);
  double L = std::ldexp(r, static_cast<int>(k));
  V center = scale(L, g.unit3());
  V o = box(g, 0.25 * r);
  Case c;
  if (g.coin()) {
    // Head on: aimed at a point well inside the ball.
    V target = add(center, scale(0.9 * r, g.in_ball3()));
    c = sphere_case(o, sub(target, o), center, r);
  } else {
    const double rel = g.sign() * std::ldexp(1.0, static_cast<int>(-g.range(1, 30)));
    c = sphere_case(o, grazing_direction(g, o, center, r, rel), center, r);
    c.grazing = rel;
  }
  c.sweep_name = "log2_L_over_r";
  c.sweep = static_cast<double>(k);
  return c;
}

Case sphere_near_surface(Rng& g) {
  V center = box(g, 8);
  double r = std::ldexp(g.uniform(0.5, 4), static_cast<int>(g.range(-8, 8)));
  center = scale(std::ldexp(1.0, static_cast<int>(g.range(-8, 8))), center);
  V u = g.unit3();
  V p = add(center, scale(r, u));
  static const long offsets[] = {0, 1, 2, 4, 16};
  const long n = offsets[g.below(5)];
  for (double& x : p) x = ulp_step(x, g.range(-n, n));
  V d;
  switch (g.below(3)) {
    case 0: {  // outward: a secondary ray leaving the surface
      V w = g.unit3();
      d = dot(w, u) >= 0 ? w : scale(-1, w);
      break;
    }
    case 1: {  // inward: refraction into the sphere
      V w = g.unit3();
      d = dot(w, u) <= 0 ? w : scale(-1, w);
      break;
    }
    default:  // along the tangent plane, tilted by 2^-k
      d = add(perpendicular(g, u), scale(g.sign() * std::ldexp(1.0, static_cast<int>(-g.range(1, 40))), u));
  }
  Case c = sphere_case(p, d, center, r);
  c.sweep_name = "ulps_off";
  c.sweep = static_cast<double>(n);
  return c;
}

// ------------------------------------------------------------ quadric

// A quadric (x − c)ᵀ R Λ Rᵀ (x − c) + h·Rᵀ(x − c) + k0 = 0 as A..K, with
// Λ = diag(l), h a linear term in the local frame (paraboloids).
std::array<double, 10> quadric_coefficients(const M3& R, V c, V l, V h_local, double k0) {
  // M = R diag(l) Rᵀ
  double M[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      M[i][j] = R[i][0] * l[0] * R[j][0] + R[i][1] * l[1] * R[j][1] + R[i][2] * l[2] * R[j][2];
  // linear term in world: h_w = R h_local; Q(x) = xᵀMx + (h_w − 2Mc)·x + cᵀMc − h_w·c + k0
  V hw = mul(R, h_local);
  V Mc = {M[0][0] * c[0] + M[0][1] * c[1] + M[0][2] * c[2], M[1][0] * c[0] + M[1][1] * c[1] + M[1][2] * c[2],
          M[2][0] * c[0] + M[2][1] * c[1] + M[2][2] * c[2]};
  V g = sub(hw, scale(2, Mc));
  double k = dot(c, Mc) - dot(hw, c) + k0;
  return {M[0][0], 2 * M[0][1], 2 * M[0][2], M[1][1], 2 * M[1][2], M[2][2], g[0], g[1], g[2], k};
}

Case quadric_case(V o, V d, const std::array<double, 10>& coef) { return Case::of(QuadricCase{{o, d}, coef}); }

enum class Shape { ellipsoid, hyperboloid1, hyperboloid2, cylinder, cone, paraboloid };

// A quadric of the given shape in its local frame: x²/α² ± y²/β² ± z²/γ² …,
// with a point P on it and the gradient there (all local).
struct LocalQuadric {
  V l{};        // diagonal
  V h{};        // linear term
  double k0 = 0;
  V p{}, grad{};
};
LocalQuadric local_quadric(Rng& g, Shape s) {
  const double al = g.uniform(0.5, 3), be = g.uniform(0.5, 3), ga = g.uniform(0.5, 3);
  const double ia = 1 / (al * al), ib = 1 / (be * be), ic = 1 / (ga * ga);
  LocalQuadric q;
  auto c2 = g.unit2();
  switch (s) {
    case Shape::ellipsoid: {
      V u = g.unit3();
      q.l = {ia, ib, ic}; q.k0 = -1; q.p = {al * u[0], be * u[1], ga * u[2]};
      break;
    }
    case Shape::hyperboloid1: {
      double t = g.uniform(-1.5, 1.5), rho = std::sqrt(1 + t * t);
      q.l = {ia, ib, -ic}; q.k0 = -1; q.p = {rho * al * c2[0], rho * be * c2[1], ga * t};
      break;
    }
    case Shape::hyperboloid2: {
      double px = g.uniform(-1, 1), py = g.uniform(-1, 1);
      q.l = {-ia, -ib, ic}; q.k0 = -1;
      q.p = {al * px, be * py, g.sign() * ga * std::sqrt(1 + px * px + py * py)};
      break;
    }
    case Shape::cylinder:
      q.l = {ia, ib, 0}; q.k0 = -1; q.p = {al * c2[0], be * c2[1], g.uniform(-3, 3)};
      break;
    case Shape::cone: {
      double t = g.sign() * g.uniform(0.25, 1.5);
      q.l = {ia, ib, -ic}; q.k0 = 0; q.p = {std::fabs(t) * al * c2[0], std::fabs(t) * be * c2[1], ga * t};
      break;
    }
    case Shape::paraboloid: {
      double px = g.uniform(-1, 1), py = g.uniform(-1, 1);
      q.l = {ia, ib, 0}; q.h = {0, 0, -1}; q.k0 = 0; q.p = {al * px, be * py, px * px + py * py};
      break;
    }
  }
  q.grad = {2 * q.l[0] * q.p[0] + q.h[0], 2 * q.l[1] * q.p[1] + q.h[1], 2 * q.l[2] * q.p[2] + q.h[2]};
  return q;
}

Case quadric_uniform(Rng& g) {
  switch (g.below(5)) {
    case 0: {  // general random coefficients
      std::array<double, 10> coef;
      for (double& x : coef) x = g.uniform(-1, 1);
      return quadric_case(box(g, 3), g.unit3(), coef);
    }
    case 1: {  // axis-aligned specials with exact degeneracies
      const double r = g.uniform(0.5, 2);
      switch (g.below(4)) {
        case 0:  // cylinder x² + y² = r², ray along the axis: a = 0, b = 0
          return quadric_case({g.uniform(-3, 3), g.uniform(-3, 3), g.uniform(-3, 3)}, {0, 0, g.sign()},
                              {1, 0, 0, 1, 0, 0, 0, 0, 0, -r * r});
        case 1: {  // cone x² + y² = z², ray along a generator: a = b = c = 0 (on-surface)
          const double s = g.uniform(0.5, 3);
          return quadric_case({s, 0, s}, {1, 0, 1}, {1, 0, 0, 1, 0, -1, 0, 0, 0, 0});
        }
        case 2: {  // cone, ray parallel to a generator: a = 0, linear root
          const double s = g.uniform(0.5, 3), off = g.uniform(-1, 1);
          return quadric_case({s, 0, s + off}, {1, 0, 1}, {1, 0, 0, 1, 0, -1, 0, 0, 0, 0});
        }
        default:  // the plane x + y + z = s as a degenerate quadric
          return quadric_case(box(g, 3), g.unit3(), {0, 0, 0, 0, 0, 0, 1, 1, 1, -g.uniform(-2, 2)});
      }
    }
    default: {  // a rotated, translated shape, ray aimed near its centre
      const Shape s = static_cast<Shape>(g.below(6));
      LocalQuadric q = local_quadric(g, s);
      const M3 R = random_rotation(g);
      const V c = box(g, 5);
      const V o = add(c, scale(g.uniform(4, 10), g.unit3()));
      const V target = add(c, scale(3, g.in_ball3()));
      return quadric_case(o, sub(target, o), quadric_coefficients(R, c, q.l, q.h, q.k0));
    }
  }
}

Case quadric_grazing(Rng& g) {
  const long k = g.range(1, 52);
  const double side = g.sign();
  const double rel = side * std::ldexp(1.0, static_cast<int>(-k));
  const Shape s = static_cast<Shape>(g.below(6));
  LocalQuadric q = local_quadric(g, s);
  // Tangent direction at P, origin offset along the normal by δ (relative
  // to the shape's size), backed off along the tangent.
  const V n = normalize(q.grad);
  const V t = perpendicular(g, n);
  const double size = 2.0;
  const V p_off = add(q.p, scale(rel * size, n));
  const V o_local = sub(p_off, scale(g.uniform(2, 6), t));
  const M3 R = random_rotation(g);
  const V c = box(g, 5);
  Case cs = quadric_case(add(mul(R, o_local), c), mul(R, t), quadric_coefficients(R, c, q.l, q.h, q.k0));
  cs.grazing = rel;
  cs.sweep_name = "log2_delta";
  cs.sweep = static_cast<double>(-k);
  return cs;
}

// ------------------------------------------------------------ quadratic

Case quadratic_case(double a, double b, double c) { return Case::of(QuadraticCase{{a, b, c}}); }

Case quadratic_uniform(Rng& g) { return quadratic_case(g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1)); }

Case quadratic_bitpattern(Rng& g) {
  double a = g.finite_bits(), b = g.finite_bits(), c = g.finite_bits();
  return quadratic_case(a, b, c);
}

// Herbie's sampling for single precision: the f32 routines then see their
// inputs exactly (over double bit patterns, most inputs overflow f32).
Case quadratic_bitpattern32(Rng& g) {
  const float a = g.finite_bits32(), b = g.finite_bits32(), c = g.finite_bits32();
  return quadratic_case(a, b, c);
}

}  // namespace

std::vector<Generator> quadratic_generators() {
  const Family* f = &QuadraticCase::family();
  return {
      {"quadratic/uniform", f, "a, b, c uniform in [-1, 1)", quadratic_uniform},
      {"quadratic/bitpattern", f, "a, b, c uniform over the bit patterns of finite doubles (Herbie's sampling)",
       quadratic_bitpattern},
      {"quadratic/bitpattern32", f,
       "a, b, c uniform over the bit patterns of finite floats (Herbie's sampling for f32)", quadratic_bitpattern32},
  };
}

std::vector<Generator> sphere_generators() {
  const Family* f = &SphereCase::family();
  return {
      {"sphere/uniform", f, "random spheres, rays aimed within 2r of the centre", sphere_uniform},
      {"sphere/grazing", f, "rays at relative distance 1 ± 2^-k from the centre, k = 1..52, both sides",
       sphere_grazing},
      {"sphere/far", f, "sphere at L/r = 2^k (k = 1..40) from the origin, head-on and grazing", sphere_far},
      {"sphere/near-surface", f, "origins on the surface or 1-16 ulps off it; outward, inward and tangent rays",
       sphere_near_surface},
  };
}

std::vector<Generator> quadric_generators() {
  const Family* f = &QuadricCase::family();
  return {
      {"quadric/uniform", f,
       "random coefficients; rotated ellipsoids, hyperboloids, cylinders, cones, paraboloids; axis "
       "and generator rays; planes",
       quadric_uniform},
      {"quadric/grazing", f, "tangent rays of rotated quadrics moved 2^-k (k = 1..52) off the tangent plane",
       quadric_grazing},
  };
}

}  // namespace graze::gen
