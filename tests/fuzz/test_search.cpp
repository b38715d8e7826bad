// Search beats sampling on a stated budget; the shrinker keeps the failure
// and simplifies.
#include <gtest/gtest.h>

#include <ostream>

#include <cmath>
#include <set>

#include "gen/search.hpp"
#include "campaign/runner.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/sphere.hpp"

namespace {

using namespace graze;

const Routine& routine(const std::string& name) {
  for (const auto& r : routines())
    if (r.name == name) return r;
  throw std::runtime_error(name);
}

struct Budgeted {
  const char* name;  // the test's name
  const char* routine;
  const char* generator;
  gen::Objective objective;
};
// What ctest and GoogleTest print for a parameter: its name, not its bytes.
void PrintTo(const Budgeted& p, std::ostream* os) { *os << p.name; }

class SearchBeatsSampling : public ::testing::TestWithParam<Budgeted> {};

// 1500 evaluations each, seed 1: the search's worst case scores higher
// than the worst of 1500 samples.
TEST_P(SearchBeatsSampling, OnTheSameBudget) {
  const auto& p = GetParam();
  const auto* g = gen::find_generator(p.generator);
  const auto s = gen::search(routine(p.routine), *g, 1, 1500, p.objective);
  const auto b = gen::sample(routine(p.routine), *g, 1, 1500, p.objective);
  EXPECT_EQ(s.evaluations, 1500u);
  EXPECT_GT(s.best.score, b.best.score) << "search " << s.best.score << " sampling " << b.best.score;
}

INSTANTIATE_TEST_SUITE_P(Routines, SearchBeatsSampling,
                         ::testing::Values(Budgeted{"SphereTextbookBits", "sphere/textbook/f64", "sphere/uniform",
                                                    gen::Objective::bits},
                                           Budgeted{"QuadraticStableBits", "quadratic/stable/f64", "quadratic/uniform",
                                                    gen::Objective::bits},
                                           Budgeted{"SphereTextbookMisclassify", "sphere/textbook/f64",
                                                    "sphere/uniform", gen::Objective::misclassify},
                                           Budgeted{"PolyhedronLectureMisclassify", "polyhedron/lecture/f64",
                                                    "polyhedron/uniform", gen::Objective::misclassify}),
                         [](const ::testing::TestParamInfo<Budgeted>& i) { return std::string(i.param.name); });

TEST(Shrink, KeepsTheFailureAndSimplifies) {
  const Routine& r = routine("sphere/textbook/f64");
  const auto found = gen::search(r, *gen::find_generator("sphere/uniform"), 1, 2000, gen::Objective::misclassify);
  ASSERT_TRUE(found.best.outcome.misclassified());
  const auto s = gen::shrink(found.best.c, r);
  ASSERT_TRUE(s.failed_initially);
  EXPECT_LT(s.after, s.before);
  const auto again = gen::score(s.shrunk, r, gen::Objective::bits);
  EXPECT_TRUE(again.outcome.misclassified());
  EXPECT_EQ(s.failure, found.best.outcome.false_hit ? "false_hit" : found.best.outcome.false_miss ? "false_miss" : "wrong_root");
}

TEST(Shrink, ErrorsKeepTheirBits) {
  // The first sphere/far case (seed 2) where textbook f64 hits with ≥ 12
  // bits of error but is not misclassified.
  const Routine& r = routine("sphere/textbook/f64");
  gen::Scored found;
  auto wanted = [](const gen::Scored& f) {
    return f.outcome.has_error && f.outcome.err.bits >= 12 && !f.outcome.misclassified();
  };
  for (int i = 0; i < 2000 && !wanted(found); ++i)
    found = gen::score(gen::generate(*gen::find_generator("sphere/far"), 2, i), r, gen::Objective::bits);
  ASSERT_TRUE(wanted(found));
  const auto s = gen::shrink(found.c, r, 8.0);
  EXPECT_EQ(s.failure, "bits>=8");
  EXPECT_LE(s.after, s.before);
  EXPECT_GE(gen::score(s.shrunk, r, gen::Objective::bits).outcome.err.bits, 8.0);
}

TEST(Shrink, ACaseThatDoesNotFailIsLeftAlone) {
  const Case c = Case::of(SphereCase{{{0, 0, -5}, {0, 0, 1}}, {0, 0, 0}, 1});
  const auto s = gen::shrink(c, routine("sphere/textbook/f64"));
  EXPECT_FALSE(s.failed_initially);
}

TEST(Complexity, CountsSignificantBitsAndExponents) {
  auto q = [](double a, double b, double c) { return Case::of(QuadraticCase{{a, b, c}}); };
  EXPECT_EQ(gen::complexity(q(1, 0, 0)), 1);  // 1 bit, exponent 0
  // 0x1.5555555555555p-2: 53 bits, exponent -2; 8: 1 bit, exponent 3
  EXPECT_EQ(gen::complexity(q(1.0 / 3, 0, 8)), 53 + 2 + 1 + 3);
  // 0x1.999999999999ap-4: 52 bits (one trailing zero), exponent -4
  EXPECT_EQ(gen::complexity(q(0.1, 0, 0)), 52 + 4);
}

}  // namespace

namespace {

using namespace graze;

// Every family's numbers() and geometry() list each number of the case
// once: a mutation or a 2^k scaling moves each number once.
TEST(SearchMoves, EachNumberIsListedOnce) {
  for (const auto& g : gen::generators()) {
    for (int i = 0; i < 20; ++i) {
      Case c = gen::generate(g, 9, i);
      for (const auto& list : {c.family->geometry(c), c.family->numbers(c)}) {
        std::set<const double*> seen(list.begin(), list.end());
        EXPECT_EQ(seen.size(), list.size()) << g.name << " lists a number twice";
      }
    }
  }
}

// Regression: shrink scaled a mesh's vertices twice (once as numbers, once
// as vertices), so its 2^k move changed the geometry. Scaling every number
// of a mesh case by 2^4 keeps the exact first hit: t and the triangle.
TEST(SearchMoves, ScalingAMeshKeepsItsFirstHit) {
  const auto* g = gen::find_generator("mesh/seams");
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Case c = gen::generate(*g, 9, i);
    Case s = c;
    for (double* x : s.family->geometry(s)) *x = std::ldexp(*x, 4);
    const auto a = oracle(c, exact::kF64), b = oracle(s, exact::kF64);
    ASSERT_EQ(a.verdict, b.verdict) << to_json_line(c);
    if (!a.has_t) continue;
    ++hits;
    EXPECT_EQ(a.t.f64, b.t.f64) << to_json_line(c);
  }
  EXPECT_GT(hits, 100);
}

}  // namespace
