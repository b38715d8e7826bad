// The box family's oracle against an independent computation: the slab
// intervals in GMP rationals (mpq_class, written here from the definition,
// sharing no code with exact/), rounded to double by MPFR. On every box
// generator's cases — the verdict, t0 and t1 must agree to the bit, and the
// polyhedron family's oracle on the same box as six halfspaces too.
#include <gtest/gtest.h>
#include <gmpxx.h>
#include <mpfr.h>

#include <optional>
#include <string>

#include "campaign/runner.hpp"
#include "gen/generators.hpp"
#include "src/families/box.hpp"
#include "src/families/polyhedron.hpp"

namespace {

using namespace graze;

double nearest(const mpq_class& q) {
  mpfr_t m;
  mpfr_init2(m, 53);
  mpfr_set_q(m, q.get_mpq_t(), MPFR_RNDN);
  const double d = mpfr_get_d(m, MPFR_RNDN);
  mpfr_clear(m);
  return d;
}

struct Slabs {
  std::string verdict;  // miss, hit, touch, inside
  std::optional<mpq_class> t0, t1;
  bool skip = false;  // a ray in a face's plane or an origin on the boundary: conventions, not compared
};

// From the definition: per axis, d = 0 keeps the slab (lo <= o <= hi) or
// misses; otherwise [(lo − o)/d, (hi − o)/d] ordered; the intersection of the
// three with [0, ∞).
Slabs slabs(const BoxCase& b) {
  Slabs s;
  std::optional<mpq_class> t0, t1;  // unbounded where absent
  for (int k = 0; k < 3; ++k) {
    const mpq_class o(b.ray.o[k]), d(b.ray.d[k]), lo(b.lo[k]), hi(b.hi[k]);
    if (o == lo || o == hi) s.skip = s.skip || d == 0;  // in a face's plane
    if (d == 0) {
      if (o < lo || o > hi) {
        s.verdict = "miss";
        return s;
      }
      continue;
    }
    mpq_class a = (lo - o) / d, c = (hi - o) / d;
    if (a > c) std::swap(a, c);
    if (!t0 || a > *t0) t0 = a;
    if (!t1 || c < *t1) t1 = c;
  }
  // With some d nonzero, t0 and t1 exist.
  if (*t1 < 0 || *t0 > *t1) {
    s.verdict = "miss";
    return s;
  }
  if (*t0 == 0 || (*t0 < 0 && *t1 == 0)) s.skip = true;  // the origin on the boundary
  if (*t0 < 0) {
    s.verdict = "inside";
    s.t1 = *t1;
  } else {
    s.verdict = *t0 == *t1 ? "touch" : "hit";
    s.t0 = *t0, s.t1 = *t1;
  }
  return s;
}

TEST(BoxOracle, AgreesWithSlabIntervalsInRationalsOnEveryGenerator) {
  int compared = 0;
  for (const auto& g : gen::generators()) {
    if (g.family != &BoxCase::family()) continue;
    for (std::uint64_t i = 0; i < 400; ++i) {
      const Case c = gen::generate(g, 7, i);
      const BoxCase& b = c.as<BoxCase>();
      const Slabs want = slabs(b);
      if (want.skip) continue;
      const ExactAnswer got = oracle(c, exact::kF64);
      ASSERT_TRUE(got.valid) << c.id;
      const auto& p = got.as<exact::PolyhedronResult>();
      EXPECT_EQ(got.verdict, want.verdict) << c.id;
      if (want.t0) {
        EXPECT_EQ(p.t0.f64, nearest(*want.t0)) << c.id;
      }
      if (want.t1) {
        EXPECT_EQ(p.t1.f64, nearest(*want.t1)) << c.id;
      }
      // The polyhedron family's oracle on the same box, as six halfspaces.
      const auto hs = box_halfspaces(b);
      const Case poly = Case::of(PolyhedronCase{b.ray, {hs.begin(), hs.end()}});
      const ExactAnswer pe = oracle(poly, exact::kF64);
      EXPECT_EQ(pe.verdict, want.verdict) << c.id;
      if (want.t1) {
        EXPECT_EQ(pe.as<exact::PolyhedronResult>().t1.f64, nearest(*want.t1)) << c.id;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
}

}  // namespace
