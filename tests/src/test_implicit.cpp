// The implicit family end to end: its case schema, its judgement, the
// iteration counts in the summary, and the claim the interval method is
// there to make (it never misses a root).
#include <gtest/gtest.h>

#include <sstream>

#include "gen/generators.hpp"
#include "src/families/implicit.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"

namespace {

using namespace graze;

const char* const kTorus =
    R"({"kind":"implicit","ray":{"o":[-10,0,0],"d":[1,0,0]},"torus":{"center":[0,0,0],"axis":"z","R":2,"r":1}})";

nlohmann::json run_with(const std::string& gen, const std::string& routines, int count) {
  RunOptions o;
  o.routines = select_routines(routines);
  o.generator = gen::find_generator(gen);
  o.count = count;
  o.seed = 3;
  o.threads = 2;
  std::ostringstream log;
  return run(o, log);
}

}  // namespace

TEST(ImplicitCases, EveryShapeWritesAndReadsBackTheSame) {
  const char* lines[] = {
      kTorus,
      R"({"kind":"implicit","ray":{"o":[-10,0.1,0.2],"d":[1,0,0]},"tanglecube":{"center":[0,0,0],"scale":"0x1.8p+0"}})",
      R"({"kind":"implicit","ray":{"o":[-10,0,0],"d":[1,0,0]},"superellipsoid":{"center":[0,1,0],"radii":[1,2,3],"n":6}})",
      R"({"kind":"implicit","ray":{"o":[-10,0,0],"d":[1,0,0]},"terms":[[1,2,0,0],[1,0,2,0],[1,0,0,2],[-4,0,0,0]],"bound":{"center":[0,0,0],"radius":2}})",
  };
  for (const char* line : lines) {
    auto p = parse_case_line(line, 1);
    ASSERT_TRUE(p.c) << p.error;
    EXPECT_EQ(validate(*p.c), "");
    const std::string once = to_json_line(*p.c);
    auto q = parse_case_line(once, 1);
    ASSERT_TRUE(q.c) << q.error;
    EXPECT_EQ(to_json_line(*q.c), once);
  }
}

TEST(ImplicitCases, BadCasesNameTheirField) {
  const std::pair<const char*, const char*> bad[] = {
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"torus":{"center":[0,0,0],"axis":"w","R":2,"r":1}})",
       "torus.axis"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"torus":{"center":[0,0,0],"axis":"z","R":1,"r":1}})",
       "torus.r"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"terms":[[1,7,0,0]],"bound":{"center":[0,0,0],"radius":1}})",
       "terms[0][1]"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"terms":[[1,4,2,1]],"bound":{"center":[0,0,0],"radius":1}})",
       "terms[0]"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"terms":[[1,2,0,0]]})", "bound"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"terms":[[0,2,0,0]],"bound":{"center":[0,0,0],"radius":1}})",
       "terms"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"tanglecube":{"center":[0,0,0],"scale":1},"torus":{}})",
       "exactly one"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"superellipsoid":{"center":[0,0,0],"radii":[1,1,1],"n":3}})",
       "superellipsoid.n"},
      {R"({"kind":"implicit","ray":{"o":[0,0,0],"d":[1,0,0]},"tanglecube":{"center":[0,0,0],"scale":-1}})",
       "tanglecube.scale"},
  };
  for (const auto& [line, field] : bad) {
    auto p = parse_case_line(line, 7);
    std::string error = p.c ? validate(*p.c) : p.error;
    EXPECT_NE(error.find(field), std::string::npos) << line << " → " << error;
  }
}

TEST(ImplicitJudgement, ALaterRootIsAWrongRoot) {
  auto p = parse_case_line(kTorus, 1);
  ASSERT_TRUE(p.c);
  const Routine* r = find_routine("implicit/newton/f64");
  ASSERT_TRUE(r);
  const ExactAnswer ex = oracle(*p.c, exact::kAllFormats);
  Answer later;
  later.hit = true;
  later.t = 9;  // the second root (x = −1)
  Outcome o = judge_answer(*r, *p.c, later, ex, exact::Method::integer);
  EXPECT_TRUE(o.wrong_root);
  Answer first = later;
  first.t = std::nextafter(7.0, 8.0);  // one ulp off the first root
  o = judge_answer(*r, *p.c, first, ex, exact::Method::integer);
  EXPECT_FALSE(o.wrong_root);
  EXPECT_EQ(o.err.ulps, 1);
}

TEST(ImplicitRun, IterativeRoutinesReportTheirIterationsAndClosedFormsDoNot) {
  const auto j = run_with("implicit/torus-uniform", "implicit/newton/f64,implicit/closed-form/f64", 200);
  for (const auto& r : j["routines"]) {
    if (r["variant"] == "newton") {
      ASSERT_TRUE(r.contains("iterations"));
      EXPECT_EQ(r["iterations"]["cases"], 200);
      EXPECT_GT(r["iterations"]["mean"].get<double>(), 1.0);
      EXPECT_LE(r["iterations"]["max"].get<int>(), 64);
    } else {
      EXPECT_FALSE(r.contains("iterations"));
    }
  }
}

TEST(ImplicitRun, TheIterationMaximumSurvivesTheSavedState) {
  RoutineStats a, b;
  a.iteration_cases = 2, a.iteration_sum = 10, a.iteration_max = 7;
  b.iteration_cases = 1, b.iteration_sum = 40, b.iteration_max = 40;
  RoutineStats back = RoutineStats::from_state(a.state());
  back.merge(RoutineStats::from_state(b.state()));
  EXPECT_EQ(back.iteration_cases, 3u);
  EXPECT_EQ(back.iteration_sum, 50u);
  EXPECT_EQ(back.iteration_max, 40u);
}

TEST(ImplicitRun, TheIntervalMethodNeverMissesARoot) {
  // The claim graze checks: on every implicit generator, in every type,
  // the interval method answers a hit wherever the exact first root lies
  // in its ball (it may answer hits where there are none).
  for (const auto& g : gen::generators()) {
    if (g.family != &ImplicitCase::family()) continue;
    const auto j = run_with(g.name, "implicit/interval/*", 300);
    for (const auto& r : j["routines"]) EXPECT_EQ(r["false_miss"], 0) << g.name << " " << r["routine"];
  }
}

// Regression: the figures were taken in MPFR at 192 bits with p's integer
// coefficients rounded there, so two roots closer than that read 98 bits of
// cancellation (p(t) = (t - 1)^2 - 2^-1074, the constant 1 - 2^-1074 read as
// 1) and a grazing of 0, as at a tangency. By hand: the roots are
// 1 ± 2^-537; at t ≈ 1, Σ|p_i| tⁱ = 1 + 2 + (1 - 2^-1074) ≈ 4 and
// |t p'(t)| = 2 · 2^-537, so 538 bits; the critical point t_c = 1 has
// p(1) = -2^-1074 and p'' = 2, so g = 2 p / (p'' t_c²) = -2^-1074.
TEST(ImplicitFigures, RootsCloserThan192BitsAreMeasuredNotCapped) {
  const char* line =
      R"({"kind":"implicit","ray":{"o":[-1,0,0],"d":[1,0,0]},"terms":[[1,2,0,0],["-0x1p-1074",0,0,0]],"bound":{"center":[0,0,0],"radius":4}})";
  auto p = parse_case_line(line, 1);
  ASSERT_TRUE(p.c) << p.error;
  const ExactAnswer ex = oracle(*p.c, exact::kF64);
  EXPECT_NEAR(ex.cancellation_bits, 538.0, 1e-9);
  EXPECT_FALSE(ex.cancellation_capped);
  EXPECT_EQ(ex.grazing, -0x1p-1074);
}
