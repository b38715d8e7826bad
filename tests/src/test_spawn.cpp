// Spawned rays: the case format, the judgement of a spawned ray on the
// origin it was given (hand-made answers: values stated by hand), the
// reflection off a plane 2^30 from the origin that re-hits it, and every
// generator's cases judged.
#include <gtest/gtest.h>

#include <cmath>

#include "fuzz/generators.hpp"
#include "src/case.hpp"
#include "src/families/spawn.hpp"
#include "src/judgement.hpp"
#include "src/registry.hpp"
#include "src/runner.hpp"

namespace {

using namespace graze;

Case parse(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_TRUE(p.c) << p.error;
  return p.c ? *p.c : Case{};
}
std::string error_of(const std::string& line) { return parse_case_line(line, 3).error; }

// The figure of an outcome by name (spawn's figures()).
bool has(const Outcome& o, const std::string& name) {
  const auto& f = SpawnCase::family().figures();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i].name == name) return o.has(i);
  ADD_FAILURE() << "no figure " << name;
  return false;
}

// A unit sphere at the origin, the primary ray down the z axis (exact hit
// at (0, 0, 1), t = 4), a light at (0, 0, 10) or (0, 0, −10), and optional
// objects after the sphere.
Case sphere_case(const std::string& light, const std::string& more = "") {
  return parse(R"({"kind":"spawn","spawn":"shadow","light":)" + light +
               R"(,"ray":{"o":[0,0,5],"d":[0,0,-1]},"objects":[{"kind":"sphere","center":[0,0,0],"radius":1})" + more +
               "]}");
}
Answer spawned(double oz, double dz, bool hit = false, long double t = 0, int skip = -1, double tmin = 0) {
  Answer a;
  a.spawned = true;
  a.spawn_left = 0;
  a.spawn_skip = skip;
  a.spawn_tmin = tmin;
  a.spawn_o[2] = oz;
  a.spawn_d[2] = dz;
  a.hit = hit;
  if (hit) a.t = t, a.object = 0;
  return a;
}
Outcome judged(const Case& c, const Answer& a, const char* routine = "spawn/none/f64") {
  const Routine* r = find_routine(routine);
  EXPECT_NE(r, nullptr);
  return judge_answer(*r, c, a, oracle(c, exact::kAllFormats), exact::Method::fast);
}

TEST(Spawn, ACaseWritesAndReadsBackTheSame) {
  const Case c = sphere_case("[0,0,10]");
  const std::string line = to_json_line(c);
  EXPECT_EQ(to_json_line(parse(line)), line);
  EXPECT_NE(line.find("\"spawn\":\"shadow\""), std::string::npos) << line;
}

TEST(Spawn, BadFieldsAreNamed) {
  EXPECT_NE(error_of(R"({"kind":"spawn","spawn":"bounce","ray":{"o":[0,0,5],"d":[0,0,-1]},"objects":[{"kind":"sphere","center":[0,0,0],"radius":1}]})")
                .find("field \"spawn\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"kind":"spawn","spawn":"shadow","ray":{"o":[0,0,5],"d":[0,0,-1]},"objects":[{"kind":"sphere","center":[0,0,0],"radius":1}]})")
                .find("field \"light\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"kind":"spawn","spawn":"refract","ior":-1,"ray":{"o":[0,0,5],"d":[0,0,-1]},"objects":[{"kind":"sphere","center":[0,0,0],"radius":1}]})")
                .find("field \"ior\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"kind":"spawn","spawn":"reflect","ray":{"o":[0,0,5],"d":[0,0,-1]},"objects":[{"kind":"sphere","center":[0,0,0],"radius":0}]})")
                .find("objects[0].radius"),
            std::string::npos);
}

// The acceptance case: a shadow ray from a hit point whose float value
// lies inside the sphere, 1 − 2^-53 on the axis: the ray as made leaves the
// sphere at t = 2^-53/9, so its origin is on the wrong side — a leak,
// whatever the routine answered.
TEST(Spawn, AShadowRayFromInsideTheSphereIsALeak) {
  const Case c = sphere_case("[0,0,10]");
  EXPECT_TRUE(has(judged(c, spawned(0x1.fffffffffffffp-1, 9)), "leak"));
  EXPECT_TRUE(has(judged(c, spawned(0x1.fffffffffffffp-1, 9, true, 0x1p-56)), "leak"));
}

// From 1 + 2^-52 (outside) towards the light the segment is clear: lit is
// right, and a hit on the sphere at t = 2^-56 is a self hit (acne).
TEST(Spawn, AHitOnTheSurfaceLeftNearTheStartIsASelfHit) {
  const Case c = sphere_case("[0,0,10]");
  const Outcome lit = judged(c, spawned(0x1.0000000000001p+0, 9));
  EXPECT_FALSE(lit.misclassified());
  EXPECT_TRUE(has(lit, "spawned"));
  EXPECT_TRUE(has(judged(c, spawned(0x1.0000000000001p+0, 9, true, 0x1p-56)), "self_hit"));
}

// The light behind the sphere (0, 0, −10): the segment from 1 + 2^-52
// passes through the sphere it left, far from its start (an attached
// shadow). Skipping the object left (skip-left) answers lit: a missed
// shadow; a hit on the sphere at t = 2/11 is right.
TEST(Spawn, SkippingTheObjectLeftMissesItsOwnShadow) {
  const Case c = sphere_case("[0,0,-10]");
  EXPECT_TRUE(has(judged(c, spawned(0x1.0000000000001p+0, -11, false, 0, 0), "spawn/skip-left/f64"), "missed_shadow"));
  EXPECT_FALSE(judged(c, spawned(0x1.0000000000001p+0, -11, true, 2.0L / 11)).misclassified());
}

// A thin occluder 2^-40 above the sphere (a triangle beside the primary
// ray, x ≥ 2^-50): the segment from 1 + 2^-52 to the light at (5, 0, 10)
// meets it at t ≈ 2^-40/9, nearer than a t_min of 1e-4: a routine that
// answers lit because of its t_min leaks light through it.
TEST(Spawn, AnOccluderNearerThanTMinIsALeak) {
  const Case c = sphere_case(
      "[5,0,10]", R"(,{"kind":"polygon","vertices":[["0x1p-50",-1,"0x1.0000000001p+0"],[1,0,"0x1.0000000001p+0"],["0x1p-50",1,"0x1.0000000001p+0"]]})");
  auto a = spawned(0x1.0000000000001p+0, 0x1.1fffffffffffep+3, false, 0, -1, 1e-4 / 9);
  a.spawn_d[0] = 5;
  EXPECT_TRUE(has(judged(c, a, "spawn/t-min/f64"), "leak"));
  // With no t_min the same miss is a missed shadow (the query's own fault).
  a.spawn_tmin = 0;
  EXPECT_TRUE(has(judged(c, a), "missed_shadow"));
}

// The acceptance case: a reflection off the plane 0.6 x + 0.8 z = 2^30,
// spawned naively from p = o + t d in f64, starts below the plane and
// re-hits it at t ≈ 2^-53 (a leak: the origin on the wrong side); pbrt's
// offset does not.
TEST(Spawn, AReflectionOffAPlaneAt2To30ReHitsItWhenSpawnedNaively) {
  const Case c = parse(
      R"({"kind":"spawn","spawn":"reflect","ray":{"o":["0x1.33333350172d5p+29","-0x1.d5547089da5d0p-3","0x1.9999999d82d9ap+29"],)"
      R"("d":["-0x1.102c100000000p+0","0x1.33b7cc383dd20p-4","-0x1.3333330000000p+1"]},)"
      R"("objects":[{"kind":"plane","plane":["0x1.3333333333333p-1",0,"0x1.999999999999ap-1","-0x1p+30"]}]})");
  const Routine* naive = find_routine("spawn/none/f64");
  const Answer a = naive->run(c);
  ASSERT_TRUE(a.spawned);
  EXPECT_TRUE(a.hit);
  EXPECT_LT(a.t, 0x1p-40L);
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  EXPECT_TRUE(has(judge_answer(*naive, c, a, e, exact::Method::fast), "leak"));
  const Routine* pbrt = find_routine("spawn/pbrt-offset/f64");
  EXPECT_FALSE(judge_answer(*pbrt, c, pbrt->run(c), e, exact::Method::fast).misclassified());
}

// The regression of a transcription bug: RTG's integer offset added the
// ulps with the sign flipped twice for negative coordinates, moving the
// origin against the normal (a leak in half the cases, as if no offset).
// The acceptance case mirrored to negative x and z: no leak.
TEST(Spawn, TheIntegerOffsetFollowsTheNormalAtNegativeCoordinates) {
  const Case c = parse(
      R"({"kind":"spawn","spawn":"reflect","ray":{"o":["-0x1.33333350172d5p+29","-0x1.d5547089da5d0p-3","-0x1.9999999d82d9ap+29"],)"
      R"("d":["0x1.102c100000000p+0","0x1.33b7cc383dd20p-4","0x1.3333330000000p+1"]},)"
      R"("objects":[{"kind":"plane","plane":["-0x1.3333333333333p-1",0,"-0x1.999999999999ap-1","-0x1p+30"]}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  for (const char* name : {"spawn/rtg-int-offset/f64", "spawn/rtg-int-offset/f32"}) {
    const Routine* r = find_routine(name);
    const Answer a = r->run(c);
    ASSERT_TRUE(a.spawned) << name;
    EXPECT_FALSE(judge_answer(*r, c, a, e, exact::Method::fast).misclassified()) << name;
  }
  EXPECT_TRUE(has(judge_answer(*find_routine("spawn/none/f64"), c, find_routine("spawn/none/f64")->run(c), e,
                               exact::Method::fast),
                  "leak"));
}

// Every spawn generator's cases are valid and judged by every strategy
// (the oracle never guesses: a throw would fail here).
TEST(Spawn, EveryGeneratorsCasesAreJudged) {
  std::vector<const Routine*> rs = select_routines("spawn/*");
  for (const auto& g : gen::generators()) {
    if (g.family != &SpawnCase::family()) continue;
    for (int i = 0; i < 60; ++i) {
      const Case c = gen::generate(g, 7, i);
      ASSERT_EQ(validate(c), "") << g.name << " " << i;
      const CaseResult cr = evaluate_case(c, rs);
      EXPECT_EQ(cr.per_routine.size(), rs.size()) << g.name;
    }
  }
}

}  // namespace
