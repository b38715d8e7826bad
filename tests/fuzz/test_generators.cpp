// Generators: deterministic, valid, and aimed where they say.
#include <gtest/gtest.h>

#include <cmath>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/quadratic.hpp"

namespace {

using namespace graze;

TEST(Generators, SameSeedAndIndexSameCase) {
  for (const auto& g : gen::generators())
    for (int i = 0; i < 20; ++i)
      EXPECT_EQ(to_json_line(gen::generate(g, 9, i)), to_json_line(gen::generate(g, 9, i))) << g.name;
}

TEST(Generators, DifferentSeedsDiffer) {
  for (const auto& g : gen::generators())
    EXPECT_NE(to_json_line(gen::generate(g, 1, 0)), to_json_line(gen::generate(g, 2, 0))) << g.name;
}

// Pinned outputs, recorded on Debian 12 x86-64: the generators must give
// these bits on every machine (only + − × ÷ √ and integer operations are
// used, all exactly specified by IEEE 754 and C++).
TEST(Generators, PinnedAcrossMachines) {
  gen::Rng r(1, 0);
  EXPECT_EQ(r.next(), 0x7419aca443fc7b04ull);
  EXPECT_EQ(to_json_line(gen::generate(*gen::find_generator("sphere/grazing"), 1, 0)),
            R"({"center":["-0x1.055404561626p-3","0x1.e957742576cc4p+0","0x1.997cb72dbe97ap+1"],"grazing":5.960464477539063e-08,"id":"sphere/grazing:1:0","kind":"sphere","radius":"0x1.037005c2d4053p-1","ray":{"d":["-0x1.de96b821cc645p-1","-0x1.d6a280f18968ap-3","-0x1.1583198d0853ep-2"],"o":["0x1.30f32d42d4c8p+1","0x1.0186b560ec4cdp+1","0x1.fba456b1a0f48p+1"]},"sweep":{"name":"log2_delta","value":-24.0}})");
  EXPECT_EQ(to_json_line(gen::generate(*gen::find_generator("quadric/grazing"), 1, 0)),
            R"({"coef":["0x1.86436b63cad4dp+1","-0x1.ba8038619e90bp-2","-0x1.8f0bc3bb44cefp+1","-0x1.558620ecbe9b4p-3","0x1.9a51721888bbp-3","0x1.43023aeb510dcp-1","-0x1.5dc216027217dp+4","-0x1.c90467fc6318p-4","0x1.8648cfa17b61cp+3","0x1.042765932965cp+5"],"grazing":5.960464477539063e-08,"id":"quadric/grazing:1:0","kind":"quadric","ray":{"d":["0x1.8e65a61aefdeep-2","-0x1.1e2b158503f66p-3","0x1.d23416a7ef3c5p-1"],"o":["0x1.f392c2a1ac90cp+1","-0x1.22fdcf52baab4p+2","0x1.120e62d8293b2p+1"]},"sweep":{"name":"log2_delta","value":-24.0}})");
  EXPECT_EQ(to_json_line(gen::generate(*gen::find_generator("quadratic/bitpattern"), 1, 0)),
            R"({"coef":["0x1.9aca443fc7b04p+834","-0x1.089b51eaf684fp+58","0x1.aafeea7a76dcep+959"],"id":"quadratic/bitpattern:1:0","kind":"quadratic"})");
}

TEST(Generators, EveryCaseIsValid) {
  for (const auto& g : gen::generators())
    for (int i = 0; i < 300; ++i) {
      Case c = gen::generate(g, 4, i);
      EXPECT_EQ(validate(c), "") << g.name << " " << to_json_line(c);
    }
}

TEST(Generators, SphereGrazingIsAsClose) {
  // The exact grazing parameter is within a factor 2 of the nominal one
  // while the nominal δ is well above the rounding of the coordinates.
  const auto* g = gen::find_generator("sphere/grazing");
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    Case c = gen::generate(*g, 4, i);
    if (std::fabs(c.grazing) < 0x1p-40) continue;
    ExactAnswer e = oracle(c, exact::kF64);
    EXPECT_GT(e.grazing / c.grazing, 0.5) << to_json_line(c);
    EXPECT_LT(e.grazing / c.grazing, 2.0) << to_json_line(c);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Generators, QuadricGrazingIsNearTangent) {
  const auto* g = gen::find_generator("quadric/grazing");
  int near = 0;
  for (int i = 0; i < 200; ++i) {
    Case c = gen::generate(*g, 4, i);
    ExactAnswer e = oracle(c, exact::kF64);
    if (!std::isnan(e.grazing) && std::fabs(e.grazing) < 0.01) ++near;
  }
  EXPECT_GT(near, 150);
}

TEST(Generators, UniformQuadricsCoverTheVerdicts) {
  const auto* g = gen::find_generator("quadric/uniform");
  std::map<std::string, int> seen;
  for (int i = 0; i < 400; ++i) seen[oracle(gen::generate(*g, 4, i), exact::kF64).verdict]++;
  EXPECT_GT(seen["hit"], 50);
  EXPECT_GT(seen["miss"], 50);
  EXPECT_GT(seen["on-surface"], 0);
}

TEST(Generators, BitpatternSpansTheExponents) {
  const auto* g = gen::find_generator("quadratic/bitpattern");
  int tiny = 0, huge = 0;
  for (int i = 0; i < 400; ++i) {
    Case c = gen::generate(*g, 4, i);
    for (double v : c.as<QuadraticCase>().coef) {
      tiny += std::fabs(v) < 1e-200;
      huge += std::fabs(v) > 1e200;
    }
  }
  EXPECT_GT(tiny, 100);
  EXPECT_GT(huge, 100);
}

}  // namespace
