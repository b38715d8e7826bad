// The point-in-polygon family: the exact oracle on hand-stated rings and
// against the held-out answers (tests/data/pip_heldout.jsonl, computed with
// Python's rationals by tests/data/make_pip_heldout.py), the rings' errors,
// each routine on hand-stated points, and the judgement of two- and
// three-valued routines on the boundary.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <gmpxx.h>

#include <nlohmann/json.hpp>

#include "exact/point_in_polygon.hpp"
#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/evaluate.hpp"
#include "src/families/point_in_polygon.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"

#ifndef GRAZE_TEST_DATA
#define GRAZE_TEST_DATA "tests/data"
#endif

namespace {

using namespace graze;
using exact::PipLocation;

Case parse(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_TRUE(p.c) << p.error;
  return p.c ? *p.c : Case{};
}
std::string parse_error(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_FALSE(p.c) << line;
  return p.error;
}
ExactAnswer exact_of(const Case& c) { return oracle(c, exact::kF64); }
std::string square(const std::string& point) {
  return R"({"kind":"point-in-polygon","point":)" + point + R"(,"polygon":[[0,0],[1,0],[1,1],[0,1]]})";
}
const Routine& named(const std::string& name) {
  for (const Routine& r : routines())
    if (r.name == name) return r;
  ADD_FAILURE() << "no routine " << name;
  return routines().front();
}
std::vector<const Routine*> family_routines() {
  std::vector<const Routine*> v;
  for (const Routine& r : routines())
    if (r.family == &PointInPolygonCase::family() && r.plugin.empty()) v.push_back(&r);
  return v;
}

TEST(PipOracle, TheUnitSquaresInsideOutsideEdgeAndVertex) {
  EXPECT_EQ(exact_of(parse(square("[0.5,0.5]"))).verdict, "inside");
  EXPECT_EQ(exact_of(parse(square("[1.5,0.5]"))).verdict, "outside");
  const ExactAnswer edge = exact_of(parse(square("[1,0.25]")));
  EXPECT_EQ(edge.verdict, "boundary");
  EXPECT_TRUE(edge.boundary);
  nlohmann::json j;
  PointInPolygonCase::family().classify(edge, j);
  EXPECT_EQ(j["on"], "edge");
  EXPECT_EQ(j["index"], 1);  // from (1,0) to (1,1)
  const ExactAnswer corner = exact_of(parse(square("[0,1]")));
  nlohmann::json k;
  PointInPolygonCase::family().classify(corner, k);
  EXPECT_EQ(k["on"], "vertex");
  EXPECT_EQ(k["index"], 3);
}

// One ulp inside and outside the edge x = 1, where only the last bit decides.
TEST(PipOracle, OneUlpBesideAnEdgeIsDecided) {
  EXPECT_EQ(exact_of(parse(square(R"(["0x1.fffffffffffffp-1",0.5])"))).verdict, "inside");
  EXPECT_EQ(exact_of(parse(square(R"(["0x1.0000000000001p+0",0.5])"))).verdict, "outside");
}

// A hole: outside inside it, even-odd; under the nonzero rule a hole wound
// like the outer ring is inside (winding 2), one wound against it outside.
TEST(PipOracle, AHoleIsOutsideAndTheNonzeroRuleCountsItsOrientation) {
  const std::string outer = R"("polygon":[[0,0],[4,0],[4,4],[0,4]])";
  const std::string same = R"("holes":[[[1,1],[3,1],[3,3],[1,3]]])", against = R"("holes":[[[1,1],[1,3],[3,3],[3,1]]])";
  auto at = [&](const std::string& holes, const std::string& rule) {
    return exact_of(parse(R"({"kind":"point-in-polygon","point":[2,2],)" + outer + "," + holes + rule + "}")).verdict;
  };
  EXPECT_EQ(at(same, ""), "outside");
  EXPECT_EQ(at(against, ""), "outside");
  EXPECT_EQ(at(same, R"(,"rule":"nonzero")"), "inside");
  EXPECT_EQ(at(against, R"(,"rule":"nonzero")"), "outside");
  EXPECT_EQ(exact_of(parse(R"({"kind":"point-in-polygon","point":[0.5,0.5],)" + outer + "," + same + "}")).verdict,
            "inside");
}

// A bowtie is refused without a rule (naming the edges that meet) and
// answered with one: its crossing point's neighbourhood by parity.
TEST(PipOracle, ASelfIntersectingRingNeedsARule) {
  const std::string bowtie = R"("polygon":[[0,0],[2,2],[2,0],[0,2]])";
  const std::string e = parse_error(R"({"kind":"point-in-polygon","point":[0.5,1],)" + bowtie + "}");
  EXPECT_NE(e.find("polygon edge 0"), std::string::npos) << e;
  EXPECT_NE(e.find("edge 2"), std::string::npos) << e;
  EXPECT_NE(e.find("meet"), std::string::npos) << e;
  EXPECT_EQ(exact_of(parse(R"({"kind":"point-in-polygon","point":[0.25,1],"rule":"even-odd",)" + bowtie + "}")).verdict,
            "inside");
  EXPECT_EQ(exact_of(parse(R"({"kind":"point-in-polygon","point":[1,1.5],"rule":"even-odd",)" + bowtie + "}")).verdict,
            "outside");
}

TEST(PipOracle, RingErrorsNameTheRingAndVertices) {
  std::string e = parse_error(R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[1,0],[1,1],[0,0]]})");
  EXPECT_NE(e.find("closed implicitly"), std::string::npos) << e;
  e = parse_error(R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[1,0],[2,0]]})");
  EXPECT_NE(e.find("collinear"), std::string::npos) << e;
  e = parse_error(
      R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[4,0],[4,4],[0,4]],"holes":[[[3,1],[5,1],[5,2]]]})");
  EXPECT_NE(e.find("holes[0]"), std::string::npos) << e;
  e = parse_error(
      R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[4,0],[4,4],[0,4]],"holes":[[[5,1],[6,1],[6,2]]]})");
  EXPECT_NE(e.find("holes[0]: not inside the polygon"), std::string::npos) << e;
  e = parse_error(R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[8,0],[8,8],[0,8]],)"
                  R"("holes":[[[1,1],[5,1],[5,5],[1,5]],[[2,2],[3,2],[3,3]]]})");
  EXPECT_NE(e.find("holes[1]: inside holes[0]"), std::string::npos) << e;
  e = parse_error(R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[1,0]]})");
  EXPECT_NE(e.find("at least 3"), std::string::npos) << e;
  e = parse_error(R"({"kind":"point-in-polygon","point":[0,0],"polygon":[[0,0],[1,0],[1,1]],"rule":"winding"})");
  EXPECT_NE(e.find("rule"), std::string::npos) << e;
}

// Level with a vertex: the diamond's right vertex (1, 0) at the point's
// height; every routine answers by the half-open rule correctly.
TEST(PipRoutines, LevelWithAVertexEveryRoutineIsRight) {
  const std::string diamond = R"("polygon":[[0,-1],[1,0],[0,1],[-1,0]])";
  const Case in = parse(R"({"kind":"point-in-polygon","point":[0.5,0],)" + diamond + "}");
  const Case out = parse(R"({"kind":"point-in-polygon","point":[1.5,0],)" + diamond + "}");
  for (const Routine* r : family_routines()) {
    EXPECT_TRUE(r->run(in).hit) << r->name;
    EXPECT_FALSE(r->run(out).hit) << r->name;
    EXPECT_FALSE(r->run(out).on_boundary) << r->name;
  }
}

// Hormann–Agathos says boundary on an edge and at a vertex; its outcome is
// strict and right there, and a two-valued routine's is boundary.
TEST(PipRoutines, HormannAgathosReportsTheBoundary) {
  const Routine& ha = named("point-in-polygon/hormann-agathos/f64");
  const Routine& pn = named("point-in-polygon/crossing/f64");
  for (const char* p : {"[1,0.25]", "[0,1]", "[0.5,0]"}) {
    const Case c = parse(square(p));
    const CaseResult cr = evaluate_case(c, {&ha, &pn});
    EXPECT_TRUE(cr.per_routine[0].answer.on_boundary) << p;
    EXPECT_EQ(cr.per_routine[0].outcome.cls, Outcome::strict) << p;
    EXPECT_FALSE(cr.per_routine[0].outcome.misclassified()) << p;
    EXPECT_EQ(cr.per_routine[1].outcome.cls, Outcome::boundary) << p;
  }
}

// A three-valued routine that answers inside for a point on the boundary
// misclassifies it (missed_boundary), and boundary for a point off it
// (false_boundary).
TEST(PipJudgement, AThreeValuedRoutinesWrongBoundaryAnswersAreMisclassified) {
  Routine r = named("point-in-polygon/hormann-agathos/f64");
  r.run = [](const Case&) {
    Answer a;
    a.hit = true;
    return a;
  };
  CaseResult cr = evaluate_case(parse(square("[1,0.25]")), {&r});
  EXPECT_TRUE(cr.per_routine[0].outcome.misclassified());
  EXPECT_EQ(failure_reason(PointInPolygonCase::family(), cr.per_routine[0].outcome), "missed_boundary");
  r.run = [](const Case&) {
    Answer a;
    a.on_boundary = true;
    return a;
  };
  cr = evaluate_case(parse(square("[0.5,0.5]")), {&r});
  EXPECT_EQ(failure_reason(PointInPolygonCase::family(), cr.per_routine[0].outcome), "false_boundary");
}

// The edge functions are judged on convex rings only.
TEST(PipJudgement, TheEdgeFunctionsAreJudgedOnConvexRingsOnly) {
  const Routine& ef = named("point-in-polygon/edge-function/f64");
  const Case concave = parse(R"({"kind":"point-in-polygon","point":[1,1.5],"polygon":[[0,0],[2,0],[2,2],[1,1],[0,2]]})");
  EXPECT_EQ(evaluate_case(concave, {&ef}).per_routine[0].outcome.cls, Outcome::invalid);
  EXPECT_EQ(evaluate_case(parse(square("[0.5,0.5]")), {&ef}).per_routine[0].outcome.cls, Outcome::strict);
}

// A triangle at longitude/latitude magnitudes (point-in-polygon/gis:1:556):
// the point lies 7.5e-16 degrees left of edge 2's crossing of its height,
// so the ray to +x crosses two edges and the point is outside (Python's
// rationals say so too: 0x1.f4748b3... against the crossing's exact x).
// pnpoly's x of the crossing, (x_j − x_i)(y − y_i)/(y_j − y_i) + x_i in
// doubles, rounds to the point's side and it answers inside; Sunday's
// division-free winding number answers outside.
TEST(PipRoutines, PnpolysDivisionAtLatitudeMagnitudeTakesAnOutsidePointForInside) {
  const Case c = parse(
      R"({"kind":"point-in-polygon","point":["-0x1.f4748b382f084p+5","-0x1.aab79524f1585p+4"],)"
      R"("polygon":[["-0x1.f4748b3841e89p+5","-0x1.aab79524df35ep+4"],["-0x1.f4748b384b293p+5","-0x1.aab79524dc624p+4"],)"
      R"(["-0x1.f4748b38288a8p+5","-0x1.aab79524f62eap+4"]]})");
  EXPECT_EQ(exact_of(c).verdict, "outside");
  EXPECT_TRUE(named("point-in-polygon/crossing/f64").run(c).hit);
  EXPECT_FALSE(named("point-in-polygon/winding/f64").run(c).hit);
}

// The held-out check: 400 cases whose answers Python's rationals computed
// (tests/data/make_pip_heldout.py): on edges, at vertices, level with
// vertices, beside edges, at UTM magnitudes, in and around holes. graze's
// exact location, and for the boundary its ring, contact and index, agree
// on every one.
TEST(PipHeldOut, TheOracleAgreesWithIndependentRationalsOnEveryCase) {
  std::ifstream in(std::string(GRAZE_TEST_DATA) + "/pip_heldout.jsonl");
  ASSERT_TRUE(in) << "tests/data/pip_heldout.jsonl";
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    const Case c = parse(j["case"].dump());
    const ExactAnswer e = exact_of(c);
    const auto& want = j["expected"];
    ASSERT_EQ(e.verdict, want["location"].get<std::string>()) << "line " << n + 1 << " (" << j["category"] << ")";
    if (want["location"] == "boundary") {
      nlohmann::json k;
      PointInPolygonCase::family().classify(e, k);
      EXPECT_EQ(k["on"], want["on"]) << "line " << n + 1;
      EXPECT_EQ(k["index"], want["index"]) << "line " << n + 1;
      EXPECT_EQ(k["ring"], want["ring"] == 0 ? nlohmann::json("polygon") : nlohmann::json("holes[0]")) << "line " << n + 1;
    }
    ++n;
  }
  EXPECT_EQ(n, 400);
}

// ---------------------------------------------------------------- named rings, a coastline

// The Koch snowflake of level L has 3·4^L vertices and is a valid ring (made
// and checked once), and its float rounding is checked too.
TEST(PipNamedRing, KochRingsHaveTheirVertexCountsAndAreValid) {
  for (int l : {1, 3, 8}) {
    const NamedRing* n = find_named_ring("koch:" + std::to_string(l));
    ASSERT_NE(n, nullptr) << l;
    EXPECT_EQ(n->ring.size(), 3u << (2 * l)) << l;
    EXPECT_EQ(n->ring32.size(), n->ring.size()) << l;
    EXPECT_FALSE(n->convex) << l;
  }
  EXPECT_EQ(find_named_ring("koch:9"), nullptr);
  EXPECT_EQ(find_named_ring("koch"), nullptr);
}

// A case naming a ring reads as that ring, shared (not copied), and is
// written by its name; one whose ring was changed is written as vertices.
TEST(PipNamedRing, ACaseNamingARingSharesItAndIsWrittenByName) {
  Case c = parse(R"({"kind":"point-in-polygon","point":[0,0],"polygon":"koch:2"})");
  const auto& p = c.as<PointInPolygonCase>();
  ASSERT_EQ(p.polygon.size(), 48u);
  EXPECT_TRUE(p.polygon.shares_with(find_named_ring("koch:2")->ring));
  EXPECT_EQ(to_json(c)["polygon"], "koch:2");
  EXPECT_EQ(exact_of(c).verdict, "inside");
  c.as<PointInPolygonCase>().polygon[0][0] = 0.125;  // the copy's own now
  EXPECT_TRUE(to_json(c)["polygon"].is_array());
  EXPECT_TRUE(find_named_ring("koch:2")->ring[0][0] == 0.0);  // the named ring is unchanged
}

TEST(PipNamedRing, AnUnknownNameIsAnErrorNamingTheField) {
  const std::string e = parse_error(R"({"kind":"point-in-polygon","point":[0,0],"polygon":"koch:12"})");
  EXPECT_NE(e.find("field \"polygon\""), std::string::npos) << e;
  EXPECT_NE(e.find("koch:1 to koch:8"), std::string::npos) << e;
}

// The oracle on a large ring against an independent exact answer: the
// crossing parity of the ray to +x with GMP rationals (an edge crossing
// where exactly one end is above the point, the crossing's x computed
// exactly), on koch:4 (768 vertices) and coastline points off the boundary.
TEST(PipNamedRing, TheOracleAgreesWithRationalParityOnACoastline) {
  const NamedRing* n = find_named_ring("koch:4");
  const auto& ring = n->ring.get();
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    // Points on a 2^-6 grid over the box, and 2^-40 beside vertices.
    const double x = -1 + (k % 20) / 10.0 + 0x1p-6, y = -1.2 + (k / 20) / 8.0 + 0x1p-7;
    const std::string line = R"({"kind":"point-in-polygon","point":[)" + std::to_string(x) + "," + std::to_string(y) +
                             R"(],"polygon":"koch:4"})";
    const Case c = parse(line);
    const auto& q = c.as<PointInPolygonCase>().point;
    bool inside = false, on = false;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto& a = ring[i];
      const auto& b = ring[(i + 1) % ring.size()];
      const mpq_class ax(a[0]), ay(a[1]), bx(b[0]), by(b[1]), qx(q[0]), qy(q[1]);
      const mpq_class cross = (bx - ax) * (qy - ay) - (qx - ax) * (by - ay);
      if (cross == 0 && std::min(a[0], b[0]) <= q[0] && q[0] <= std::max(a[0], b[0]) &&
          std::min(a[1], b[1]) <= q[1] && q[1] <= std::max(a[1], b[1]))
        on = true;
      if ((ay > qy) != (by > qy)) {
        const mpq_class xi = ax + (qy - ay) * (bx - ax) / (by - ay);
        if (qx < xi) inside = !inside;
      }
    }
    const ExactAnswer e = exact_of(c);
    if (on) {
      EXPECT_EQ(e.verdict, "boundary") << line;
      continue;
    }
    EXPECT_EQ(e.verdict, inside ? "inside" : "outside") << line;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// The coastline's cases share one ring: 10^3 of them hold one copy of its
// 196 608 vertices, and each is written in a line.
TEST(PipNamedRing, CoastlineCasesShareTheirRing) {
  const auto* g = gen::find_generator("point-in-polygon/coastline");
  ASSERT_NE(g, nullptr);
  const Case a = gen::generate(*g, 1, 0), b = gen::generate(*g, 1, 1);
  EXPECT_TRUE(a.as<PointInPolygonCase>().polygon.shares_with(b.as<PointInPolygonCase>().polygon));
  EXPECT_LT(to_json_line(a).size(), 200u);
}

}  // namespace
