// The plane family: hand-stated verdicts and t, the boundary cases, and the
// routines' failure regions (near-parallel rays, spawned rays).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "exact/plane.hpp"
#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/families/plane.hpp"
#include "campaign/runner.hpp"

namespace {

using namespace graze;
namespace ex = graze::exact;

ex::PlaneResult shoot(Vec3d o, Vec3d u, std::array<double, 4> p) {
  return ex::plane(plane_input(PlaneCase{{o, u}, p}));
}

TEST(PlaneOracle, HeadOnHitIsExact) {
  const auto r = shoot({0, 0, -5}, {0, 0, 1}, {0, 0, 1, 0});  // z = 0 from z = −5: t = 5
  EXPECT_EQ(r.verdict, ex::PlaneVerdict::hit);
  EXPECT_EQ(r.t.f64, 5.0);
  EXPECT_EQ(r.t.f32, 5.0f);
  EXPECT_EQ(r.t.f80, 5.0L);
}

TEST(PlaneOracle, AThirdIsCorrectlyRounded) {
  const auto r = shoot({0, 0, 0}, {0, 0, 3}, {0, 0, 1, -1});  // z = 1 at t = 1/3
  EXPECT_EQ(r.t.f64, 1.0 / 3.0);  // IEEE division is correctly rounded
  EXPECT_EQ(r.t.f32, 1.0f / 3.0f);
  EXPECT_EQ(r.t.f80, 1.0L / 3.0L);
}

TEST(PlaneOracle, ATieRoundsToEven) {
  // t = 1 + 2^-24, the midpoint of 1 and 1 + 2^-23 in float: to even, 1.
  const auto r = shoot({0, 0, 0}, {0, 0, 1}, {0, 0, 1, -(1 + 0x1p-24)});
  EXPECT_EQ(r.t.f32, 1.0f);
  EXPECT_EQ(r.t.f64, 1 + 0x1p-24);
}

TEST(PlaneOracle, ParallelOffThePlaneIsAMiss) {
  const auto r = shoot({0, 0, 0}, {1, 0, 0}, {0, 0, 1, -1});
  EXPECT_EQ(r.verdict, ex::PlaneVerdict::miss);
  EXPECT_EQ(r.grazing, 0.0);
}

TEST(PlaneOracle, BehindTheOriginIsAMiss) {
  EXPECT_EQ(shoot({0, 0, 5}, {0, 0, 1}, {0, 0, 1, 0}).verdict, ex::PlaneVerdict::miss);
}

TEST(PlaneOracle, InThePlaneAndOnItAreTheirOwnVerdicts) {
  EXPECT_EQ(shoot({0, 0, 1}, {1, 0, 0}, {0, 0, 1, -1}).verdict, ex::PlaneVerdict::in_plane);
  const auto on = shoot({0, 0, 1}, {0, 1, 1}, {0, 0, 1, -1});
  EXPECT_EQ(on.verdict, ex::PlaneVerdict::origin_on);
  EXPECT_EQ(on.t.f64, 0.0);
}

TEST(PlaneOracle, CancellationOfAFarPlane) {
  // N = 2^40·1 + (−2^40 − 1) = −1: 40 bits cancel.
  const auto r = shoot({0, 0, 0x1p40}, {0, 0, -1}, {0, 0, 1, -(0x1p40 + 1)});
  EXPECT_EQ(r.verdict, ex::PlaneVerdict::miss);  // the plane is at z = 2^40 + 1, behind
  EXPECT_NEAR(r.cancellation_bits, 40.0, 1e-9);
}

TEST(PlaneOracle, BadInputIsRefused) {
  EXPECT_THROW(shoot({0, 0, 0}, {0, 0, 1}, {0, 0, 0, 1}), ex::BadInput);
  EXPECT_THROW(shoot({0, 0, 0}, {0, 0, 0}, {0, 0, 1, 1}), ex::BadInput);
}

TEST(PlaneCases, ReadWriteAndValidate) {
  auto p = parse_case_line(R"({"kind":"plane","ray":{"o":[0,0,-5],"d":[0,0,1]},"plane":[0,0,1,"0x0p+0"]})", 1);
  ASSERT_TRUE(p.c) << p.error;
  EXPECT_EQ(p.c->as<PlaneCase>().plane[2], 1.0);
  const auto back = parse_case_line(to_json_line(*p.c), 1);
  ASSERT_TRUE(back.c);
  EXPECT_EQ(to_json_line(*back.c), to_json_line(*p.c));
  auto bad = parse_case_line(R"({"kind":"plane","ray":{"o":[0,0,-5],"d":[0,0,1]},"plane":[0,0,0,1]})", 3);
  EXPECT_FALSE(bad.c);
  EXPECT_NE(bad.error.find("line 3: field \"plane\": the normal"), std::string::npos) << bad.error;
}

nlohmann::json run_on(const std::string& gen, const std::string& routines, int count) {
  RunOptions o;
  o.routines = select_routines(routines);
  o.generator = gen::find_generator(gen);
  o.count = count;
  o.seed = 2;
  o.threads = 2;
  std::ostringstream log;
  return run(o, log);
}
const nlohmann::json& routine(const nlohmann::json& s, const std::string& name) {
  for (const auto& r : s["routines"])
    if (r["routine"] == name) return r;
  throw std::runtime_error(name);
}

// The shadow-acne habit: rejecting hits below t = 1e-4 misses every
// re-entering spawned ray; the exact answer is a hit at t ~ 1e-16.
TEST(PlaneRoutines, TEpsilonMissesSpawnedRays) {
  const auto s = run_on("plane/spawn", "plane/t-epsilon/f64,plane/compensated/f64", 4000);
  EXPECT_GT(routine(s, "plane/t-epsilon/f64")["false_miss"].get<int>(), 100);
  // Twice the precision settles the side of the plane.
  EXPECT_EQ(routine(s, "plane/compensated/f64")["misclassified"].get<int>(), 0);
}

// In f32, an origin one float ulp off the plane: textbook's N = n·o + d
// rounds, and spawned rays re-hit the plane they leave (self-intersection).
TEST(PlaneRoutines, TextbookF32SelfIntersectsOnSpawn32) {
  const auto s = run_on("plane/spawn32", "plane/textbook/f32,plane/compensated/f32", 4000);
  EXPECT_GT(routine(s, "plane/textbook/f32")["strict"].get<int>(), 1000);
  EXPECT_GT(routine(s, "plane/textbook/f32")["false_hit"].get<int>(), 0);
  EXPECT_EQ(routine(s, "plane/compensated/f32")["misclassified"].get<int>(), 0);
}

// Near-parallel rays against a unit normal: the absolute tolerance
// |n·u| < 1e-9 turns every ray steeper than 2^-30 into a false miss.
TEST(PlaneRoutines, EpsilonMissesNearParallelRays) {
  const auto s = run_on("plane/near-parallel", "plane/epsilon/f64,plane/textbook/f64", 4000);
  EXPECT_GT(routine(s, "plane/epsilon/f64")["false_miss"].get<int>(), 500);
  EXPECT_LT(routine(s, "plane/textbook/f64")["false_miss"].get<int>(),
            routine(s, "plane/epsilon/f64")["false_miss"].get<int>() / 10);
}

TEST(PlaneRoutines, EveryGeneratorRuns) {
  for (const char* g : {"plane/uniform", "plane/near-parallel", "plane/far", "plane/spawn", "plane/spawn32"}) {
    const auto s = run_on(g, "plane/*", 500);
    EXPECT_EQ(s["routines"].size(), 12u) << g;
    for (const auto& r : s["routines"]) EXPECT_EQ(r["cases"], 500) << g;
  }
}

}  // namespace
