// Spawned rays: the case format, the judgement of a spawned ray on the
// origin it was given (hand-made answers: values stated by hand), the
// reflection off a plane 2^30 from the origin that re-hits it, and every
// generator's cases judged.
#include <gtest/gtest.h>

#include <cmath>

#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/families/spawn.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"
#include "campaign/runner.hpp"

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
  return judge_answer(*r, c, a, oracle(c, exact::kAllFormats), exact::Method::integer);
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
  EXPECT_TRUE(has(judge_answer(*naive, c, a, e, exact::Method::integer), "leak"));
  const Routine* pbrt = find_routine("spawn/pbrt-offset/f64");
  EXPECT_FALSE(judge_answer(*pbrt, c, pbrt->run(c), e, exact::Method::integer).misclassified());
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
    EXPECT_FALSE(judge_answer(*r, c, a, e, exact::Method::integer).misclassified()) << name;
  }
  EXPECT_TRUE(has(judge_answer(*find_routine("spawn/none/f64"), c, find_routine("spawn/none/f64")->run(c), e,
                               exact::Method::integer),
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

namespace {

// The refraction into a unit sphere centred 2^e along x, the primary ray
// from 4 before it along +x (slightly off the axis), in f32.
Case far_refraction(int e) {
  const double x = std::ldexp(1.0, e);
  nlohmann::json j = {{"kind", "spawn"}, {"spawn", "refract"}, {"ior", 1.5},
                      {"ray", {{"o", {x - 4, 0.25, 0.125}}, {"d", {1, 0, 0}}}},
                      {"objects", {{{"kind", "sphere"}, {"center", {x, 0, 0}}, {"radius", 1}}}}};
  return parse(j.dump());
}

}  // namespace

// Regression: a leak was "crosses the surface it left within 2^(16−p)(1 +
// max|o|) of its start while heading back", and a refraction always heads
// back by that rule, so a correctly placed refraction ray (its origin inside
// the sphere) was a leak once the sphere was smaller than the window: from
// 2^10 in f32, where its exit at t ≈ 1.96 falls inside it. Now the origin's
// exact side decides. Stated here independently: where the origin the
// routine made is inside the sphere (|o' − c|² < 1, long double: the
// differences are exact), a refraction is never a leak.
TEST(Spawn, ARefractionWhoseOriginIsInsideTheSphereIsNeverALeak) {
  const Routine* r = find_routine("spawn/pbrt-offset/f32");
  ASSERT_NE(r, nullptr);
  int inside = 0;
  for (int e = 0; e <= 12; ++e) {
    const Case c = far_refraction(e);
    const Answer a = r->run(c);
    ASSERT_TRUE(a.spawned) << e;
    const double cx = std::ldexp(1.0, e);
    const long double dx = a.spawn_o[0] - cx, dy = a.spawn_o[1], dz = a.spawn_o[2];
    if (dx * dx + dy * dy + dz * dz >= 1) continue;
    ++inside;
    const Outcome o = judge_answer(*r, c, a, oracle(c, exact::kAllFormats), exact::Method::integer);
    EXPECT_FALSE(has(o, "leak")) << "2^" << e;
  }
  EXPECT_EQ(inside, 13);  // pbrt's offset puts every one of them inside
}

// Each strategy's primary hit comes from the intersector of its source:
// normal-scaled (Mitsuba 3) from Moller-Trumbore, pbrt-offset from the
// watertight test. mesh/seams:1:33's ray passes exactly through the shared
// edge of two triangles (the exact oracle: a hit); Moller-Trumbore in f32
// misses both triangles there (a crack), so Mitsuba's primary ray finds
// nothing to spawn from, and pbrt's finds the edge.
TEST(Spawn, EachStrategysPrimaryHitComesFromItsSourcesIntersector) {
  const std::string mesh =
      R"("objects":[{"kind":"mesh","vertices":[["-0x1.9279p+0","-0x1.9c9a8p+0","0x1.4254p-3"],)"
      R"(["0x1.fbc4p+0","-0x1.662f8p+0","-0x1.2a22p-1"],["0x1.ce918p+0","0x1.d9f28p+0","-0x1.414fp-1"],)"
      R"(["-0x1.671p+0","0x1.b91cp+0","-0x1.d629p-1"]],"triangles":[[0,1,2],[0,2,3]]}],)"
      R"("ray":{"d":["-0x1.8p+1","0x1p+0","-0x1.8p+1"],"o":["0x1.189c0cp+2","0x1.ac8380000001p-2","0x1.3c3b6p+1"]})";
  const Case c = parse(R"({"kind":"spawn","spawn":"reflect",)" + mesh + "}");
  const Case alone = parse(
      R"({"kind":"mesh","vertices":[["-0x1.9279p+0","-0x1.9c9a8p+0","0x1.4254p-3"],["0x1.fbc4p+0","-0x1.662f8p+0","-0x1.2a22p-1"],)"
      R"(["0x1.ce918p+0","0x1.d9f28p+0","-0x1.414fp-1"],["-0x1.671p+0","0x1.b91cp+0","-0x1.d629p-1"]],)"
      R"("triangles":[[0,1,2],[0,2,3]],"ray":{"d":["-0x1.8p+1","0x1p+0","-0x1.8p+1"],)"
      R"("o":["0x1.189c0cp+2","0x1.ac8380000001p-2","0x1.3c3b6p+1"]}})");
  const Routine* mt = find_routine("mesh/moller-trumbore/f32");
  ASSERT_NE(mt, nullptr);
  EXPECT_FALSE(mt->run(rounded_to_float(alone)).hit);  // the crack Mitsuba's primary meets
  const Routine* mitsuba = find_routine("spawn/normal-scaled/f32");
  const Routine* pbrt = find_routine("spawn/pbrt-offset/f32");
  ASSERT_NE(mitsuba, nullptr);
  ASSERT_NE(pbrt, nullptr);
  const Case seen = rounded_to_float(c);
  EXPECT_FALSE(mitsuba->run(seen).spawned);
  EXPECT_TRUE(pbrt->run(seen).spawned);
  const ExactAnswer e = oracle(seen, exact::kAllFormats);
  EXPECT_TRUE(has(judge_answer(*mitsuba, seen, mitsuba->run(seen), e, exact::Method::integer), "primary"));
}

// Regression: an offset that carried the origin through a thin wall
// (a slab 2^-20 thick, f32) with the light behind it was judged on the ray
// as made and passed (only t-min was charged for skipping an occluder).
// Stated independently: a ray as made that cannot meet the wall's back face
// (x = 2^-20) — its origin beyond it, or its t_min past it — and answers
// "lit" is charged a leak; one that starts before the back face and looks
// from there is not charged one.
TEST(Spawn, AnOffsetThatTunnelsThroughAThinWallIsALeakForEveryStrategy) {
  const Case c = parse(
      R"({"kind":"spawn","spawn":"shadow","light":[8,0.25,0.125],"ray":{"o":[-4,0.25,0.125],"d":[1,0,0]},)"
      R"("objects":[{"kind":"polyhedron","halfspaces":[[-1,0,0,0],[1,0,0,"-0x1p-20"],[0,1,0,-1],[0,-1,0,-1],)"
      R"([0,0,1,-1],[0,0,-1,-1]]}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  int escaped = 0;
  for (const char* s : {"none", "t-min", "normal-scaled", "pbrt-offset", "rtg-int-offset"}) {
    const Routine* r = find_routine(std::string("spawn/") + s + "/f32");
    ASSERT_NE(r, nullptr) << s;
    const Answer a = r->run(c);
    ASSERT_TRUE(a.spawned) << s;
    const long double back = 0x1p-20L, x0 = a.spawn_o[0], dx = a.spawn_d[0];
    const bool past = x0 > back || x0 + a.spawn_tmin * dx >= back;
    escaped += past;
    const Outcome o = judge_answer(*r, c, a, e, exact::Method::integer);
    if (past && !a.hit) {
      EXPECT_TRUE(has(o, "leak")) << s;
    }
    if (!past) {
      EXPECT_FALSE(has(o, "leak")) << s << " from x = " << a.spawn_o[0];
    }
  }
  EXPECT_GE(escaped, 3);  // the test means something: t-min and offsets of 2^-24 (1 + max|p|) scale pass it
}
