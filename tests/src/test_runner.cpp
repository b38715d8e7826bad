// graze run: determinism across threads, the summary's fields, and worst
// cases that read back as cases.
#include <gtest/gtest.h>

#include <sstream>

#include "gen/generators.hpp"
#include "campaign/runner.hpp"

namespace {

using namespace graze;

nlohmann::json run_with(const std::string& gen, const std::string& routines, unsigned threads, int count = 300) {
  RunOptions o;
  o.routines = select_routines(routines);
  o.generator = gen::find_generator(gen);
  o.count = count;
  o.seed = 5;
  o.threads = threads;
  std::ostringstream log;
  auto j = run(o, log);
  j.erase("seconds");
  j.erase("timing");
  j.erase("threads");
  return j;
}

TEST(Runner, SameFiguresWhateverTheThreadCount) {
  EXPECT_EQ(run_with("sphere/grazing", "sphere/*", 1).dump(), run_with("sphere/grazing", "sphere/*", 3).dump());
}

TEST(Runner, SummaryHasTheContractFields) {
  auto j = run_with("quadratic/uniform", "quadratic/*", 2);
  for (const char* k : {"schema", "generator", "seed", "count", "routines"}) EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["routines"].size(), 18u);
  for (const auto& r : j["routines"]) {
    for (const char* k : {"routine", "cases", "strict", "boundary", "invalid", "false_hit", "false_miss",
                          "wrong_root", "misclassified", "ulps", "bits", "cancellation_bits", "worst"})
      EXPECT_TRUE(r.contains(k)) << k;
    for (const char* k : {"max", "median", "p99"}) EXPECT_TRUE(r["ulps"].contains(k));
    for (const char* k : {"mean", "max", "p99"}) EXPECT_TRUE(r["bits"].contains(k));
    EXPECT_EQ(r["cases"].get<int>(), 300);
  }
}

TEST(Runner, WorstCasesReadBackAsCases) {
  auto j = run_with("sphere/far", "sphere/textbook/f64", 1);
  const auto& worst = j["routines"][0]["worst"];
  ASSERT_FALSE(worst.empty());
  for (const auto& w : worst) {
    auto p = parse_case_line(w.dump(), 1);
    ASSERT_TRUE(p.c) << p.error;
  }
}

TEST(Runner, TextbookFailsWhereGeometricDoesNot) {
  // The property the sphere/far generator exists for.
  auto j = run_with("sphere/far", "sphere/textbook/f64,sphere/geometric-stable/f64", 2, 400);
  // Mean bits (the p99 of both holds near-tangent roots, ill-conditioned for
  // every method): textbook ≈ 16, geometric ≈ 2 on L/r = 2^1 … 2^40.
  double tb = j["routines"][0]["bits"]["mean"], geo = j["routines"][1]["bits"]["mean"];
  EXPECT_GT(tb, 10.0);
  EXPECT_LT(geo, 4.0);
}

TEST(Runner, SelectRoutinesByGlob) {
  // Seven sphere variants; the strategies ("textbook@world") only where a
  // pattern names one with '@'.
  EXPECT_EQ(select_routines("sphere/*/f32").size(), 7u);
  EXPECT_EQ(select_routines("sphere/*@world/f32").size(), 2u);  // the as-quadric ones take the world quadric
  EXPECT_EQ(select_routines("sphere/textbook@*/f64").size(), 4u);
  EXPECT_EQ(select_routines("quadratic/herbie-*").size(), 6u);
  EXPECT_EQ(select_routines("sphere/glm").size(), 3u);
  EXPECT_THROW(select_routines("nothing/*"), std::invalid_argument);
}

}  // namespace

namespace {

// The acceptance property of the polyhedron family: the fuzzers catch an
// algorithmic bug, not only rounding.
TEST(Runner, LecturesTypoIsCaughtWithin10000Cases) {
  auto j = run_with("polyhedron/uniform", "polyhedron/lecture/f64,polyhedron/lecture-as-printed/f64", 2, 10000);
  ASSERT_EQ(j["routines"].size(), 2u);
  EXPECT_EQ(j["routines"][0]["misclassified"], 0);
  EXPECT_GT(j["routines"][1]["misclassified"].get<int>(), 1000);
}

TEST(Runner, SlabsApplyToBoxesOnly) {
  auto j = run_with("polyhedron/uniform", "polyhedron/slabs/f64", 1, 200);
  EXPECT_EQ(j["routines"][0]["invalid"], 200);
  auto k = run_with("polyhedron/boxes", "polyhedron/slabs/f64", 1, 200);
  EXPECT_EQ(k["routines"][0]["invalid"], 0);
}

}  // namespace

namespace {

// The acceptance properties of the mesh family on mesh/seams.
TEST(Runner, WatertightHasNoCracksMollerTrumboreF32Has) {
  auto j = run_with("mesh/seams", "mesh/watertight/f32,mesh/watertight/f64,mesh/moller-trumbore/f32", 2, 3000);
  ASSERT_EQ(j["routines"].size(), 3u);
  EXPECT_GT(j["routines"][0]["seams"].get<int>(), 1000);
  EXPECT_EQ(j["routines"][0]["cracks"], 0);
  EXPECT_EQ(j["routines"][1]["cracks"], 0);
  EXPECT_GT(j["routines"][2]["cracks"].get<int>(), 0);
}

TEST(Runner, ConvexOnlyRoutinesSkipConcavePolygons) {
  auto j = run_with("polygon/uniform", "polygon/edge-function/f64,polygon/winding/f64", 1, 500);
  EXPECT_GT(j["routines"][0]["invalid"].get<int>(), 0);
  EXPECT_EQ(j["routines"][1]["invalid"], 0);
}

}  // namespace

namespace {

using namespace graze;

// Figures of a run over four cases whose answers are stated by hand (not by
// the oracle): a head-on hit at t = 4, a clear miss (the line passes 5 from
// the centre of a unit sphere), a tangent ray (boundary) and an origin at
// the centre (t = 1). Textbook f64 answers each exactly.
TEST(Runner, SummaryFiguresMatchHandCountedCases) {
  const char* lines[] = {
      R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})",
      R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,1,0]},"center":[0,0,0],"radius":1})",
      R"({"kind":"sphere","ray":{"o":[1,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})",
      R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":1})",
  };
  RunOptions o;
  o.routines = select_routines("sphere/textbook/f64");
  for (const char* l : lines) o.cases.push_back(*parse_case_line(l, 1).c);
  o.cases_source = "hand";
  std::ostringstream log;
  const auto j = run(o, log);
  ASSERT_EQ(j["routines"].size(), 1u);
  const auto& r = j["routines"][0];
  EXPECT_EQ(r["cases"], 4);
  EXPECT_EQ(r["strict"], 3);
  EXPECT_EQ(r["boundary"], 1);
  EXPECT_EQ(r["boundary_hits"], 1);  // textbook reports the tangent point: Δ = 0 exactly
  EXPECT_EQ(r["invalid"], 0);
  EXPECT_EQ(r["false_hit"], 0);
  EXPECT_EQ(r["false_miss"], 0);
  EXPECT_EQ(r["wrong_root"], 0);
  EXPECT_EQ(r["misclassified"], 0);
  EXPECT_EQ(r["misclassified_rate"]["rate"], 0.0);
  EXPECT_EQ(r["errors_measured"], 2);  // the two hits
  EXPECT_EQ(r["bits"]["max"], 0.0);
  EXPECT_EQ(r["ulps"]["max"], 0.0);
  EXPECT_TRUE(r["worst"].empty());
  EXPECT_EQ(j["generator"], "file:hand");
}

// On grazing rays, where every routine misclassifies some cases, the
// summary's figures are consistent with each other.
TEST(Runner, CountsAddUp) {
  auto j = run_with("sphere/grazing", "sphere/*", 2, 2000);
  for (const auto& r : j["routines"]) {
    EXPECT_EQ(r["cases"], r["strict"].get<int>() + r["boundary"].get<int>() + r["invalid"].get<int>()) << r["routine"];
    EXPECT_EQ(r["misclassified"],
              r["false_hit"].get<int>() + r["false_miss"].get<int>() + r["wrong_root"].get<int>()) << r["routine"];
    EXPECT_DOUBLE_EQ(r["misclassified_rate"]["rate"].get<double>(),
                     r["misclassified"].get<double>() / r["strict"].get<double>());
    EXPECT_LE(r["misclassified_rate"]["lo"].get<double>(), r["misclassified_rate"]["rate"].get<double>());
    EXPECT_GE(r["misclassified_rate"]["hi"].get<double>(), r["misclassified_rate"]["rate"].get<double>());
    EXPECT_LE(r["ulps"]["median"].get<double>(), r["ulps"]["p99"].get<double>());
    EXPECT_LE(r["ulps"]["p99"].get<double>(), r["ulps"]["max"].get<double>());
    std::uint64_t in_buckets = 0;
    for (const auto& b : r["by_grazing"]) in_buckets += b["cases"].get<std::uint64_t>();
    // Every valid case has a grazing parameter.
    EXPECT_EQ(in_buckets, r["cases"].get<std::uint64_t>() - r["invalid"].get<std::uint64_t>()) << r["routine"];
  }
}

}  // namespace
