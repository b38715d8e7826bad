// The box family: each routine's answers stated by hand on the cases the
// slab tests are known for (head on, from inside, a touch at an edge, a
// flat box, a segment box the reciprocal forms miss, a zero direction
// component in a face's plane), and the judgement of a touch as a hit.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "campaign/runner.hpp"
#include "src/case.hpp"
#include "src/families/box.hpp"
#include "src/routines.hpp"

namespace {

using namespace graze;

Case parse(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_TRUE(p.c) << p.error;
  return *p.c;
}

std::vector<const Routine*> box_routines(const char* type = nullptr) {
  std::vector<const Routine*> v;
  for (const Routine& r : routines())
    if (r.family == &BoxCase::family() && (!type || to_string(r.type) == type)) v.push_back(&r);
  return v;
}

const char* unit_box = R"("min":[0,0,0],"max":[1,1,1])";

// Head on: the face z = 0 at t = 1/2 for d = (0, 0, 2), the exit at 1.
TEST(BoxRoutines, HeadOnEveryRoutineHitsTheFaceAndLeavesAtTheFarOne) {
  const Case c = parse(std::string(R"({"kind":"box","ray":{"o":[0.5,0.5,-1],"d":[0,0,2]},)") + unit_box + "}");
  for (const Routine* r : box_routines()) {
    const Answer a = r->run(c);
    EXPECT_TRUE(a.hit && !a.inside) << r->name;
    EXPECT_EQ(a.t, 0.5L) << r->name;
    EXPECT_NEAR(static_cast<double>(a.t1), 1.0, 1e-6) << r->name;  // pbrt and Ize widen t1
  }
}

// From inside: the exit z = 1 at t = 1/2.
TEST(BoxRoutines, FromInsideEveryRoutineAnswersTheExit) {
  const Case c = parse(std::string(R"({"kind":"box","ray":{"o":[0.5,0.5,0.5],"d":[0,0,1]},)") + unit_box + "}");
  for (const Routine* r : box_routines()) {
    const Answer a = r->run(c);
    EXPECT_TRUE(a.hit && a.inside) << r->name;
    EXPECT_NEAR(static_cast<double>(a.t1), 0.5, 1e-6) << r->name;
  }
}

// A ray grazing the edge x = y = 0 from outside to outside: it meets the
// closed box at (0, 0, 1/2), t = 1, only — a touch. Every routine hits it
// (the numbers are exact in every type), and the judgement counts it as a
// hit that must be made, not as boundary.
TEST(BoxRoutines, ATouchAtAnEdgeIsAHitEveryRoutineMakes) {
  const Case c = parse(std::string(R"({"kind":"box","ray":{"o":[-1,1,0.5],"d":[1,-1,0]},)") + unit_box + "}");
  for (const Routine* r : box_routines()) {
    const CaseResult cr = evaluate_case(c, {r});
    ASSERT_EQ(cr.per_routine.size(), 1u);
    EXPECT_EQ(cr.exact64.verdict, "touch");
    EXPECT_EQ(cr.per_routine[0].outcome.cls, Outcome::strict) << r->name;
    EXPECT_FALSE(cr.per_routine[0].outcome.false_miss) << r->name;
    EXPECT_EQ(cr.per_routine[0].answer.t, 1.0L) << r->name;
  }
}

// A flat box (the bounds of a quad in z = 1/2) crossed head on: a touch at
// t = 1/2, hit by every routine.
TEST(BoxRoutines, AFlatBoxCrossedIsHitByEveryRoutine) {
  const Case c = parse(R"({"kind":"box","ray":{"o":[0.25,0.25,0],"d":[0,0,1]},"min":[0,0,0.5],"max":[1,1,0.5]})");
  for (const Routine* r : box_routines()) {
    const Answer a = r->run(c);
    EXPECT_TRUE(a.hit) << r->name;
    EXPECT_EQ(a.t, 0.5L) << r->name;
  }
}

// Regression, found by box/flat: the segment box x = 1, y = 11 (z in [0, 1],
// the bounds of an axis-aligned edge) and the ray from (0, 0, 1/2) along
// (3, 33, 0) meet exactly at t = 1/3 on both flat axes. A quotient is
// correctly rounded, so 1/3 and 11/33 round alike and the division forms
// hit; a product with a rounded reciprocal rounds twice, 1·fl(1/3) and
// 11·fl(1/33) differ by an ulp in f64, t0 > t1, and the reciprocal forms
// miss — unless t1 is widened (pbrt, Ize).
TEST(BoxRoutines, ASegmentBoxIsMissedByTheReciprocalFormsInF64) {
  const Case c = parse(R"({"kind":"box","ray":{"o":[0,0,0.5],"d":[3,33,0]},"min":[1,11,0],"max":[1,11,1]})");
  ASSERT_NE(1.0 * (1.0 / 3), 11.0 * (1.0 / 33));  // the two roundings differ (the premise)
  const std::map<std::string, bool> hits = {
      {"slab-naive", true}, {"kay-kajiya", true}, {"lecture", true}, {"pbrt", true}, {"ize-1ulp", true},
      {"ize-2ulp", true},   {"williams", false},  {"barnes", false}, {"barnes-nan-safe", false}, {"majercik", false}};
  for (const Routine* r : box_routines("f64")) {
    const CaseResult cr = evaluate_case(c, {r});
    ASSERT_TRUE(hits.count(r->variant)) << r->variant;
    EXPECT_EQ(cr.per_routine[0].answer.hit, hits.at(r->variant)) << r->name;
    EXPECT_EQ(cr.per_routine[0].outcome.false_miss, !hits.at(r->variant)) << r->name;
  }
}

// d_x = 0 with the origin in the face plane x = 0: (0 − 0)·(1/0) = 0·∞ =
// NaN. Each routine's answer as its comparisons make it, derived by hand:
// the division and min/max forms drop the NaN slab and hit the face z = 0
// at t = 1; Williams et al.'s tmin stays NaN (tymin > NaN is false) and
// Majercik's std::max(NaN, ·) keeps it: both miss. The exact ray lies in the
// face's plane: boundary, not judged.
TEST(BoxRoutines, AZeroComponentInAFacePlaneGivesNaNThatEachFormTreatsItsWay) {
  const Case c = parse(std::string(R"({"kind":"box","ray":{"o":[0,0.5,-1],"d":[0,0,1]},)") + unit_box + "}");
  const std::map<std::string, bool> hits = {
      {"slab-naive", true}, {"kay-kajiya", true}, {"lecture", true}, {"pbrt", true}, {"ize-1ulp", true},
      {"ize-2ulp", true},   {"barnes", true},     {"barnes-nan-safe", true}, {"williams", false}, {"majercik", false}};
  for (const Routine* r : box_routines("f64")) {
    const CaseResult cr = evaluate_case(c, {r});
    EXPECT_EQ(cr.per_routine[0].answer.hit, hits.at(r->variant)) << r->name;
    if (cr.per_routine[0].answer.hit) {
      EXPECT_EQ(cr.per_routine[0].answer.t, 1.0L) << r->name;
    }
    EXPECT_EQ(cr.per_routine[0].outcome.cls, Outcome::boundary) << r->name;
  }
}

TEST(BoxCases, AMaxBelowItsMinIsAnErrorNamingTheAxis) {
  const ParsedLine p = parse_case_line(R"({"kind":"box","ray":{"o":[0,0,-1],"d":[0,0,1]},"min":[0,2,0],"max":[1,1,1]})", 7);
  EXPECT_FALSE(p.c);
  EXPECT_NE(p.error.find("axis y"), std::string::npos) << p.error;
}

}  // namespace
