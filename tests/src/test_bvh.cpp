// The BVH routines (mesh/bvh-BOX+watertight): graze's builder and traversal
// (float/bvh.hpp) on hand-stated meshes, and the judgement that tells a
// traversal miss (a box on the ray's path rejected it, the triangle test
// alone hits) from the triangle test's own miss.
#include <gtest/gtest.h>

#include <string>

#include <cmath>

#include "exact/oracle.hpp"
#include "float/bvh.hpp"
#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/evaluate.hpp"
#include "src/families/mesh.hpp"
#include "src/families/polygon.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"

namespace {

using namespace graze;

Case parse(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_TRUE(p.c) << p.error;
  return *p.c;
}
const Routine& named(const std::string& name) {
  for (const Routine& r : routines())
    if (r.name == name) return r;
  ADD_FAILURE() << "no routine " << name;
  return routines().front();
}

// Two unit quads side by side in z = 0, x in [0, 1] and [1, 2], two
// triangles each; the builder splits them at the median of the centroids
// along x, so each quad is a leaf and the leaves' boxes share the face
// x = 1, which holds the edge (1,0,0)-(1,1,0) the quads share.
const std::string strip =
    R"("vertices":[[0,0,0],[1,0,0],[2,0,0],[0,1,0],[1,1,0],[2,1,0]],"triangles":[[0,1,4],[0,4,3],[1,2,5],[1,5,4]])";

TEST(BvhBuilder, TheStripsQuadsAreLeavesWithExactBounds) {
  const std::vector<fp::Vec3<double>> v = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  const std::vector<std::array<long long, 3>> t = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
  const auto h = fp::build_bvh(v, t);
  ASSERT_EQ(h.nodes.size(), 3u);
  const auto& l = h.nodes[static_cast<std::size_t>(h.nodes[0].left)];
  const auto& r = h.nodes[static_cast<std::size_t>(h.nodes[0].right)];
  EXPECT_EQ(l.box.lo.x, 0.0);
  EXPECT_EQ(l.box.hi.x, 1.0);
  EXPECT_EQ(r.box.lo.x, 1.0);
  EXPECT_EQ(r.box.hi.x, 2.0);
  EXPECT_EQ(l.box.lo.z, 0.0);
  EXPECT_EQ(l.box.hi.z, 0.0);  // flat: the quad lies in z = 0
}

// Head on into a quad's interior, a direction that is not unit: every BVH
// routine hits at t = 1/4 (exact); beside the strip, every one misses.
TEST(BvhRoutines, HeadOnAndBesideEveryBoxTest) {
  const Case in = parse(R"({"kind":"mesh","ray":{"o":[0.25,0.5,-1],"d":[0,0,4]},)" + strip + "}");
  const Case out = parse(R"({"kind":"mesh","ray":{"o":[3,0.5,-1],"d":[0,0,1]},)" + strip + "}");
  int n = 0;
  for (const Routine& r : routines()) {
    if (r.variant.rfind("bvh-", 0) != 0 || r.variant.find('@') != std::string::npos) continue;  // no strategy
    ++n;
    const Answer a = r.run(in);
    EXPECT_TRUE(a.hit) << r.name;
    EXPECT_EQ(a.t, 0.25L) << r.name;
    EXPECT_FALSE(r.run(out).hit) << r.name;
  }
  EXPECT_EQ(n, 16);  // 8 box tests, f32 and f64
}

// The ray straight down the shared edge's line, its direction's zero
// components negative (d = (−0, −0, 1)) and its origin in the leaves'
// common face plane x = 1: the swap-based slab tests compute 0 · (1/−0) =
// 0 · −∞ = NaN for one slab distance and −∞ for the other, take t1 = −∞
// and reject both leaves, although the watertight test alone hits the
// edge. The judgement counts a traversal miss (and the crack it makes), not
// a miss of the triangle test. Kay–Kajiya's test of a zero component on the
// origin first, and Barnes's NaN-safe form, keep the leaves.
TEST(BvhJudgement, ABoxThatRejectsTheRayIsATraversalMissNotATriangleMiss) {
  const Case c = parse(R"({"kind":"mesh","ray":{"o":[1,0.25,-1],"d":["-0x0p+0","-0x0p+0",1]},)" + strip + "}");
  const Routine& pbrt = named("mesh/bvh-pbrt+watertight/f64");
  const Routine& kk = named("mesh/bvh-kay-kajiya+watertight/f64");
  const Routine& safe = named("mesh/bvh-barnes-nan-safe+watertight/f64");
  const Routine& brute = named("mesh/watertight/f64");
  const CaseResult cr = evaluate_case(c, {&pbrt, &kk, &safe, &brute});
  ASSERT_EQ(cr.per_routine.size(), 4u);
  EXPECT_FALSE(cr.per_routine[0].answer.hit);
  EXPECT_EQ(failure_reason(MeshCase::family(), cr.per_routine[0].outcome), "traversal_miss");
  for (int k = 1; k < 4; ++k) {
    EXPECT_TRUE(cr.per_routine[k].answer.hit) << cr.per_routine[k].routine->name;
    EXPECT_EQ(failure_reason(MeshCase::family(), cr.per_routine[k].outcome), "") << cr.per_routine[k].routine->name;
  }
}

// The same ray with positive zeros: 0 · +∞ = NaN again, but the other slab
// distance is +∞ and the interval stays open: no traversal miss. The sign
// of a zero decides.
TEST(BvhJudgement, WithPositiveZerosThePbrtBoxKeepsTheLeaves) {
  const Case c = parse(R"({"kind":"mesh","ray":{"o":[1,0.25,-1],"d":[0,0,1]},)" + strip + "}");
  const Routine& pbrt = named("mesh/bvh-pbrt+watertight/f64");
  const CaseResult cr = evaluate_case(c, {&pbrt});
  EXPECT_TRUE(cr.per_routine[0].answer.hit);
  EXPECT_EQ(failure_reason(MeshCase::family(), cr.per_routine[0].outcome), "");
}

// A triangle test's own miss is not a traversal miss: the brute-force
// routines never count one, whatever they miss.
TEST(BvhJudgement, AMissOfTheBruteForceLoopIsNeverATraversalMiss) {
  const Case c = parse(R"({"kind":"mesh","ray":{"o":[1,0.25,-1],"d":["-0x0p+0","-0x0p+0",1]},)" + strip + "}");
  for (const Routine& r : routines()) {
    if (r.family != &MeshCase::family() || r.variant.rfind("bvh-", 0) == 0 || !r.plugin.empty()) continue;
    const CaseResult cr = evaluate_case(c, {&r});
    EXPECT_NE(failure_reason(MeshCase::family(), cr.per_routine[0].outcome), "traversal_miss") << r.name;
  }
}

// Regression: mesh/node-faces:1:4823's ray meets the grid's f32 inputs
// 2^-15 of the spacing beside a grid line, in triangle 88; the watertight
// test on those f32 inputs puts the hit in the neighbour 106, whose leaf the
// dividing slab test rejects. The triangle test alone hits (106), so the miss
// is a traversal miss; the judgement first asked only about the exact first
// triangles (88, which the test misses) and filed it as the test's own. (A
// generated case: 80 vertices, 126 triangles, pinned by the generator's
// determinism test.)
TEST(BvhJudgement, AHitTheTriangleTestPutsInTheNeighbourIsATraversalMissToo) {
  const auto* g = gen::find_generator("mesh/node-faces");
  ASSERT_NE(g, nullptr);
  const Case c = gen::generate(*g, 1, 4823);
  const Routine& slab = named("mesh/bvh-slab-naive+watertight/f32");
  const Routine& brute = named("mesh/watertight/f32");
  const CaseResult cr = evaluate_case(c, {&slab, &brute});
  ASSERT_EQ(cr.per_routine.size(), 2u);
  EXPECT_FALSE(cr.per_routine[0].answer.hit);
  EXPECT_TRUE(cr.per_routine[1].answer.hit);
  EXPECT_EQ(cr.per_routine[1].answer.triangle, 106);
  EXPECT_EQ(failure_reason(MeshCase::family(), cr.per_routine[0].outcome), "traversal_miss");
}

// mesh/node-faces: every triangle lies in an axis plane (its three vertices
// share a coordinate), so every leaf box is flat on that axis.
TEST(MeshNodeFaces, EveryTriangleLiesInAnAxisPlane) {
  const auto* g = gen::find_generator("mesh/node-faces");
  ASSERT_NE(g, nullptr);
  for (std::uint64_t i = 0; i < 300; ++i) {
    const Case c = gen::generate(*g, 7, i);
    const auto& m = c.as<MeshCase>();
    for (const auto& t : m.triangles) {
      const auto &a = m.vertices[static_cast<std::size_t>(t[0])], &b = m.vertices[static_cast<std::size_t>(t[1])],
                 &d = m.vertices[static_cast<std::size_t>(t[2])];
      bool flat = false;
      for (int k = 0; k < 3; ++k) flat |= a[k] == b[k] && b[k] == d[k];
      ASSERT_TRUE(flat) << "case " << i;
    }
  }
}

// Its rays with offset_k = 0 meet a grid line exactly: the exact first hit
// is on an edge two triangles share (a seam), never inside one triangle.
TEST(MeshNodeFaces, ARayOnAGridLineMeetsASharedEdge) {
  const auto* g = gen::find_generator("mesh/node-faces");
  ASSERT_NE(g, nullptr);
  int on_line = 0;
  for (std::uint64_t i = 0; i < 400; ++i) {
    const Case c = gen::generate(*g, 7, i);
    if (c.sweep != 0) continue;
    ++on_line;
    const ExactAnswer e = oracle(c, exact::kF64);
    const auto& m = e.as<exact::MeshResult>();
    ASSERT_TRUE(m.hit) << "case " << i;
    EXPECT_GE(m.first_hits.size(), 2u) << "case " << i;
  }
  EXPECT_GT(on_line, 50);
}

// Ize's observation, as measured on mesh/node-faces (docs/concepts.md): the
// reciprocal slab form of Williams et al. loses hits beside the flat nodes'
// shared faces, and 1 ulp of widening on t1 (Ize's test) loses none of them.
TEST(MeshNodeFaces, TheReciprocalFormLosesHitsThatOneUlpOfWideningKeeps) {
  const auto* g = gen::find_generator("mesh/node-faces");
  ASSERT_NE(g, nullptr);
  const Routine& williams = named("mesh/bvh-williams+watertight/f32");
  const Routine& ize = named("mesh/bvh-ize-1ulp+watertight/f32");
  int lost = 0, lost_widened = 0;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    const CaseResult cr = evaluate_case(gen::generate(*g, 1, i), {&williams, &ize});
    lost += failure_reason(MeshCase::family(), cr.per_routine[0].outcome) == "traversal_miss";
    lost_widened += failure_reason(MeshCase::family(), cr.per_routine[1].outcome) == "traversal_miss";
  }
  EXPECT_GT(lost, 10);
  EXPECT_EQ(lost_widened, 0);
}

// A routine's answer holding a NaN where it gives a number (a hit's t) is
// counted and is a finding of its own, ranked after the faults and before
// every misclassification, whatever the exact answer.
TEST(NanAnswers, AHitWithANaNtIsAFindingOfItsOwn) {
  const Case c = parse(R"({"kind":"mesh","ray":{"o":[0.25,0.5,-1],"d":[0,0,4]},)" + strip + "}");
  Routine r = named("mesh/watertight/f64");
  r.run_untransformed = nullptr;
  r.run = [](const Case&) {
    Answer a;
    a.hit = true;
    a.t = std::numeric_limits<long double>::quiet_NaN();
    return a;
  };
  const CaseResult cr = evaluate_case(c, {&r});
  EXPECT_TRUE(cr.per_routine[0].outcome.nan_answer);
  EXPECT_EQ(failure_reason(MeshCase::family(), cr.per_routine[0].outcome), "nan_t");
  EXPECT_LT(reason_rank("nan_t"), reason_rank("false_hit"));
  EXPECT_GT(reason_rank("nan_t"), reason_rank("timeout"));
}

// The watertight test in f32 on a triangle 2^74 from the origin
// (polygon/scale:1:12, which the ray misses): its edge functions' products
// pass float's range, inf − inf makes them NaN, its sign tests (U < 0 ||
// ...) are all false for NaN, and it answers a hit at t = NaN. In f64 it
// misses, as the exact answer does. The NaN answer is counted and is the
// case's finding.
TEST(NanAnswers, TheWatertightTestInF32AnswersAHitAtNaNPastFloatsRange) {
  const Case c = parse(
      R"({"kind":"polygon","ray":{"d":["0x1.32be3c35d7c2ap+76","-0x1.891dde6da5e2ep+75","-0x1.3bdc9a2e7d2fcp+75"],)"
      R"("o":["-0x1.86dc538c72299p+76","0x1.676b57f3ed933p+76","0x1.480a5a6d3ed8ep+75"]},)"
      R"("vertices":[["-0x1.af8p+74","0x1.1p+72","0x1.46p+75"],["-0x1.5p+70","-0x1.68p+74","0x1.3p+73"],)"
      R"(["-0x1.3dp+74","0x1.6cp+75","-0x1.2p+72"]]})");
  const Routine& f32 = named("polygon/watertight/f32");
  const Routine& f64 = named("polygon/watertight/f64");
  const CaseResult cr = evaluate_case(c, {&f32, &f64});
  ASSERT_EQ(cr.per_routine.size(), 2u);
  EXPECT_TRUE(cr.per_routine[0].answer.hit);
  EXPECT_TRUE(std::isnan(cr.per_routine[0].answer.t));
  EXPECT_TRUE(cr.per_routine[0].outcome.nan_answer);
  EXPECT_EQ(failure_reason(PolygonCase::family(), cr.per_routine[0].outcome), "nan_t");
  EXPECT_FALSE(cr.per_routine[1].answer.hit);
  EXPECT_FALSE(cr.per_routine[1].outcome.nan_answer);
}

// A miss is no NaN answer, whatever its unused t holds.
TEST(NanAnswers, AMissWithANaNtIsNone) {
  const Case c = parse(R"({"kind":"mesh","ray":{"o":[3,0.5,-1],"d":[0,0,1]},)" + strip + "}");
  Routine r = named("mesh/watertight/f64");
  r.run_untransformed = nullptr;
  r.run = [](const Case&) { return Answer{}; };  // hit = false, t = NaN
  const CaseResult cr = evaluate_case(c, {&r});
  EXPECT_FALSE(cr.per_routine[0].outcome.nan_answer);
  EXPECT_EQ(failure_reason(MeshCase::family(), cr.per_routine[0].outcome), "");
}

}  // namespace
