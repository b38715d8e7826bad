// gen/generators_implicit.cpp — the generators of the implicit family:
// tori swept the ways their root finders fail, and the other named shapes.
#include "gen/generators.hpp"

#include "gen/geometry.hpp"
#include "src/families/implicit.hpp"

#include <cmath>

namespace graze::gen {

namespace {

using namespace geom;

struct Frame {
  int axis;
  V a, b, c;  // the axis and two unit vectors across it
};
Frame frame(int axis) {
  V e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  return {axis, e[axis], e[(axis + 1) % 3], e[(axis + 2) % 3]};
}

Case torus_case(V o, V d, V center, int axis, double R, double r) {
  ImplicitCase c;
  c.ray = {o, d};
  c.shape = exact::ImplicitShape::torus;
  c.center = center;
  c.axis = axis;
  c.R = R;
  c.r = r;
  return Case::of(std::move(c));
}

struct Torus {
  Frame f;
  V center;
  double R, r;
};
Torus random_torus(Rng& g, double rmin = 0.1, double rmax = 0.9) {
  Torus t{frame(static_cast<int>(g.range(0, 2))), box(g, 4), g.uniform(1, 3), 0};
  t.r = t.R * g.uniform(rmin, rmax);
  return t;
}
// The point at angles (φ, θ), given as unit 2-vectors, and its normal.
V on_torus(const Torus& t, std::array<double, 2> phi, std::array<double, 2> theta, V* normal = nullptr) {
  const V radial = add(scale(phi[0], t.f.b), scale(phi[1], t.f.c));
  if (normal) *normal = add(scale(theta[0], radial), scale(theta[1], t.f.a));
  return add(t.center, add(scale(t.R + t.r * theta[0], radial), scale(t.r * theta[1], t.f.a)));
}

Case torus_uniform(Rng& g) {
  const Torus t = random_torus(g);
  const double ext = t.R + t.r;
  const V o = add(t.center, scale(ext * g.uniform(1.5, 6), g.unit3()));
  const V target = add(t.center, scale(1.2 * ext, g.in_ball3()));
  return torus_case(o, sub(target, o), t.center, t.f.axis, t.R, t.r);
}

// A line tangent to the tube at a point P, moved off by δ = ±r 2^-k along
// the normal; it misses locally where δ and the normal curvature κ along
// it have the same sign (outer part: κ > 0; inner, saddle part: either).
Case torus_silhouette(Rng& g) {
  const Torus t = random_torus(g, 0.2, 0.8);
  const long k = g.range(1, 52);
  const bool outer = g.coin();
  for (;;) {
    auto theta = g.unit2();
    theta[0] = outer ? std::fabs(theta[0]) : -std::fabs(theta[0]);
    const auto phi = g.unit2();
    V n;
    const V P = on_torus(t, phi, theta, &n);
    const V w = perpendicular(g, n);
    const V radial = add(scale(phi[0], t.f.b), scale(phi[1], t.f.c));
    const V meridian = add(scale(-theta[1], radial), scale(theta[0], t.f.a));
    const V parallel = add(scale(-phi[1], t.f.b), scale(phi[0], t.f.c));
    const double ca = dot(w, meridian), sa = dot(w, parallel);
    const double kappa = ca * ca / t.r + sa * sa * theta[0] / (t.R + t.r * theta[0]);
    if (std::fabs(kappa) * t.r < 0.05) continue;  // near an asymptotic direction: cubic contact
    const double side = g.sign();
    const double delta = side * t.r * std::ldexp(1.0, static_cast<int>(-k));
    const V foot = add(P, scale(delta, n));
    const V o = sub(foot, scale((t.R + t.r) * g.uniform(2, 6), w));
    Case c = torus_case(o, w, t.center, t.f.axis, t.R, t.r);
    c.grazing = (kappa > 0 ? side : -side) * std::ldexp(1.0, static_cast<int>(-k));
    c.sweep_name = "log2_delta";
    c.sweep = static_cast<double>(-k);
    return c;
  }
}

Case torus_hole(Rng& g) {
  const Torus t = random_torus(g, 0.1, 0.7);
  const auto phi = g.unit2();
  const V radial = add(scale(phi[0], t.f.b), scale(phi[1], t.f.c));
  const double lateral = (t.R - t.r) * g.uniform(0, 1.3);
  const V d = add(t.f.a, scale(g.uniform(0, 0.25), g.in_ball3()));
  const V o = sub(add(t.center, scale(lateral, radial)), scale((t.R + t.r) * g.uniform(2, 5), d));
  Case c = torus_case(o, d, t.center, t.f.axis, t.R, t.r);
  c.sweep_name = "lateral_over_hole";
  c.sweep = std::floor(lateral / (t.R - t.r) * 8) / 8;
  return c;
}

Case torus_thin(Rng& g) {
  const long k = g.range(1, 30);
  Torus t{frame(static_cast<int>(g.range(0, 2))), box(g, 2), g.uniform(1, 2), 0};
  t.r = std::ldexp(t.R, static_cast<int>(-k));
  const auto phi = g.unit2();
  const V ring = add(t.center, scale(t.R, add(scale(phi[0], t.f.b), scale(phi[1], t.f.c))));
  const V target = add(ring, scale(2 * t.r, g.in_ball3()));
  const V o = add(t.center, scale((t.R + t.r) * g.uniform(2, 5), g.unit3()));
  Case c = torus_case(o, sub(target, o), t.center, t.f.axis, t.R, t.r);
  c.sweep_name = "log2_r_over_R";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case torus_far(Rng& g) {
  const long k = g.range(1, 40);
  Torus t = random_torus(g);
  t.center = scale(std::ldexp(t.R, static_cast<int>(k)), g.unit3());
  const V o = box(g, 0.25 * t.R);
  const V target = add(t.center, scale(1.2 * (t.R + t.r), g.in_ball3()));
  Case c = torus_case(o, sub(target, o), t.center, t.f.axis, t.R, t.r);
  c.sweep_name = "log2_L_over_R";
  c.sweep = static_cast<double>(k);
  return c;
}

// In the torus's plane, at distance h = (R − r)(1 ± 2^-k) from the axis:
// tangent to the inner equator, where the second and third roots meet.
Case torus_equator(Rng& g) {
  const Torus t = random_torus(g, 0.2, 0.8);
  const long k = g.range(1, 52);
  const double side = g.sign();
  const auto phi = g.unit2();
  const V radial = add(scale(phi[0], t.f.b), scale(phi[1], t.f.c));
  const V w = add(scale(-phi[1], t.f.b), scale(phi[0], t.f.c));
  const double h = (t.R - t.r) * (1 + side * std::ldexp(1.0, static_cast<int>(-k)));
  const V o = sub(add(t.center, scale(h, radial)), scale((t.R + t.r) * g.uniform(2, 4), w));
  Case c = torus_case(o, w, t.center, t.f.axis, t.R, t.r);
  c.grazing = side * std::ldexp(1.0, static_cast<int>(-k));  // > 0: the middle roots are complex
  c.sweep_name = "log2_delta";
  c.sweep = static_cast<double>(-k);
  return c;
}

Case tanglecube_uniform(Rng& g) {
  ImplicitCase c;
  c.shape = exact::ImplicitShape::tanglecube;
  c.center = box(g, 2);
  c.scale = g.uniform(0.5, 2);
  const V o = add(c.center, scale(4 * c.scale * g.uniform(1.5, 4), g.unit3()));
  const V target = add(c.center, scale(2.5 * c.scale, g.in_ball3()));
  c.ray = {o, sub(target, o)};
  return Case::of(std::move(c));
}

Case superellipsoid_uniform(Rng& g) {
  ImplicitCase c;
  c.shape = exact::ImplicitShape::superellipsoid;
  c.center = box(g, 3);
  c.radii = {g.uniform(0.5, 2), g.uniform(0.5, 2), g.uniform(0.5, 2)};
  static const int ns[] = {2, 4, 6};
  c.exponent = ns[g.below(3)];
  const int n = c.exponent;
  const V o = add(c.center, scale(6 * g.uniform(1.2, 3), g.unit3()));
  const V u = g.in_ball3();
  const V target = add(c.center, V{1.2 * c.radii[0] * u[0], 1.2 * c.radii[1] * u[1], 1.2 * c.radii[2] * u[2]});
  c.ray = {o, sub(target, o)};
  Case out = Case::of(std::move(c));
  out.sweep_name = std::string("exponent");
  out.sweep = n;
  return out;
}

}  // namespace

std::vector<Generator> implicit_generators() {
  const Family* f = &ImplicitCase::family();
  return {
      {"implicit/torus-uniform", f, "random tori (r/R 0.1-0.9, any axis), rays aimed within 1.2 (R + r) of the centre",
       torus_uniform},
      {"implicit/torus-silhouette", f,
       "lines tangent to the tube (outer and inner part) moved r 2^-k off along the normal, k = 1..52, both sides",
       torus_silhouette},
      {"implicit/torus-hole", f, "rays along and near the axis, through the hole or grazing its wall", torus_hole},
      {"implicit/torus-thin", f, "thin tori r/R = 2^-k (k = 1..30), rays aimed at the tube", torus_thin},
      {"implicit/torus-far", f, "torus at L/R = 2^k (k = 1..40) from the origin", torus_far},
      {"implicit/torus-equator", f,
       "rays in the torus's plane at (R - r)(1 +- 2^-k) from the axis: tangent to the inner equator, roots meet in pairs",
       torus_equator},
      {"implicit/tanglecube-uniform", f, "tanglecubes (x^4 - 5x^2 + ... + 11.8 scaled by s), random rays",
       tanglecube_uniform},
      {"implicit/superellipsoid-uniform", f, "superellipsoids with n = 2, 4, 6 (degree 6 beyond closed forms)",
       superellipsoid_uniform},
  };
}

}  // namespace graze::gen
