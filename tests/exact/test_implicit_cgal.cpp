// The implicit oracle against an independent method on every implicit
// generator: p(t) rebuilt by exact interpolation of f(o + t d) at t = 0..6
// (f evaluated from each shape's definition in rationals, not through the
// oracle's expansion), its real roots isolated by CGAL's
// Algebraic_kernel_d_1 (Descartes, not graze's Sturm sequences), and the
// oracle's verdict, multiplicities and correctly rounded roots compared.
#include <gtest/gtest.h>

#include <CGAL/Algebraic_kernel_d_1.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Gmpz.h>
#include <gmpxx.h>

#include <cmath>
#include <vector>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "src/families/implicit.hpp"
#include "campaign/runner.hpp"

namespace {

using AK = CGAL::Algebraic_kernel_d_1<CGAL::Gmpz>;
using graze::ImplicitCase;
using graze::exact::ImplicitShape;

mpq_class power(const mpq_class& x, int n) {
  mpq_class r = 1;
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

// f at the point o + t d, from the shape's definition.
mpq_class f_at(const ImplicitCase& c, const mpq_class& t) {
  mpq_class p[3], X[3];
  for (int i = 0; i < 3; ++i) {
    p[i] = mpq_class(c.ray.o[i]) + t * mpq_class(c.ray.d[i]);
    X[i] = p[i] - mpq_class(c.center[i]);
  }
  switch (c.shape) {
    case ImplicitShape::terms: {
      mpq_class s = 0;
      for (const auto& m : c.terms) s += mpq_class(m.coef) * power(p[0], m.i) * power(p[1], m.j) * power(p[2], m.k);
      return s;
    }
    case ImplicitShape::torus: {
      const mpq_class R(c.R), r(c.r);
      const mpq_class q = X[0] * X[0] + X[1] * X[1] + X[2] * X[2] + R * R - r * r;
      mpq_class across = 0;
      for (int a = 0; a < 3; ++a)
        if (a != c.axis) across += X[a] * X[a];
      return q * q - 4 * R * R * across;
    }
    case ImplicitShape::tanglecube: {
      // The classic form in X/s: x⁴ − 5x² + ... + 59/5.
      mpq_class s = mpq_class(59, 5);
      for (const auto& x : X) {
        const mpq_class u = x / mpq_class(c.scale);
        s += power(u, 4) - 5 * u * u;
      }
      return s;
    }
    case ImplicitShape::superellipsoid: {
      mpq_class s = -1;
      for (int a = 0; a < 3; ++a) s += power(X[a] / mpq_class(c.radii[a]), c.exponent);
      return s;
    }
  }
  return 0;
}

// The coefficients of p (degree ≤ 6) by Newton's divided differences on
// t = 0..6, as integers (a positive multiple).
std::vector<CGAL::Gmpz> interpolated(const ImplicitCase& c) {
  std::vector<mpq_class> dd(7);
  for (int i = 0; i < 7; ++i) dd[i] = f_at(c, i);
  for (int j = 1; j < 7; ++j)
    for (int i = 6; i >= j; --i) dd[i] = (dd[i] - dd[i - 1]) / j;
  // p = Σ dd[i] Π_{k<i} (t − k), expanded.
  std::vector<mpq_class> coef(7, 0), basis{1};
  for (int i = 0; i < 7; ++i) {
    for (std::size_t k = 0; k < basis.size(); ++k) coef[k] += dd[i] * basis[k];
    std::vector<mpq_class> next(basis.size() + 1, 0);
    for (std::size_t k = 0; k < basis.size(); ++k) {
      next[k + 1] += basis[k];
      next[k] -= basis[k] * i;
    }
    basis = next;
  }
  mpz_class l = 1;
  for (const auto& q : coef) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), q.get_den_mpz_t());
  std::vector<CGAL::Gmpz> out;
  for (const auto& q : coef) {
    const mpz_class z = q.get_num() * (l / q.get_den());
    out.emplace_back(z.get_mpz_t());
  }
  while (!out.empty() && out.back() == 0) out.pop_back();
  return out;
}

CGAL::Gmpq gmpq(double x) { return CGAL::Gmpq(x); }

}  // namespace

TEST(ImplicitCgal, RootsMultiplicitiesAndRoundingAgreeOnEveryGenerator) {
  AK ak;
  int compared = 0;
  for (const auto& g : graze::gen::generators()) {
    if (g.family != &ImplicitCase::family()) continue;
    for (int i = 0; i < 400; ++i) {
      const graze::Case c = graze::gen::generate(g, 7, i);
      const auto& ic = c.as<ImplicitCase>();
      const graze::ExactAnswer e = graze::oracle(c, graze::exact::kF64);
      const auto& r = e.as<graze::exact::ImplicitResult>();
      const std::vector<CGAL::Gmpz> k = interpolated(ic);
      ASSERT_FALSE(k.empty()) << c.id;  // no generator lays a ray on the surface
      AK::Polynomial_1 p(k.begin(), k.end());
      std::vector<std::pair<AK::Algebraic_real_1, AK::Multiplicity_type>> roots;
      ak.solve_1_object()(p, std::back_inserter(roots));
      std::vector<std::pair<AK::Algebraic_real_1, AK::Multiplicity_type>> ahead;
      for (const auto& rt : roots)
        if (ak.compare_1_object()(rt.first, AK::Bound(0)) != CGAL::SMALLER)
          ahead.push_back(rt);
      ASSERT_EQ(ahead.size(), r.roots.size()) << c.id;
      for (std::size_t n = 0; n < ahead.size(); ++n) {
        EXPECT_EQ(ahead[n].second, r.multiplicities[n]) << c.id;
        const double x = r.roots[n].f64;
        const CGAL::Gmpq lo = (gmpq(x) + gmpq(std::nextafter(x, -INFINITY))) / 2;
        const CGAL::Gmpq hi = (gmpq(x) + gmpq(std::nextafter(x, INFINITY))) / 2;
        // Strictly inside: a tie at a midpoint would need a root that is a
        // dyadic rational with 54 bits, which these generators do not make.
        EXPECT_EQ(ak.compare_1_object()(ahead[n].first, AK::Bound(lo)), CGAL::LARGER) << c.id << " root " << n;
        EXPECT_EQ(ak.compare_1_object()(ahead[n].first, AK::Bound(hi)), CGAL::SMALLER) << c.id << " root " << n;
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 8 * 400);
}
