// Reading and writing cases: the contract's format, and bad input.
#include <gtest/gtest.h>

#include <ostream>

#include <cmath>
#include <limits>

#include "src/case.hpp"
#include "gen/generators.hpp"
#include "src/families/mesh.hpp"
#include "src/families/quadratic.hpp"
#include "campaign/runner.hpp"
#include "src/families/sphere.hpp"

namespace {

using graze::parse_case_line;

TEST(CaseIo, ReadsASphereWithNumbersAndHexFloats) {
  auto p = parse_case_line(
      R"({"id":"c1","kind":"sphere","ray":{"o":[0,0,"-0x1.4p+2"],"d":[0,0,1]},"center":[0.1,0,0],"radius":"0x1.8p+1"})", 1);
  ASSERT_TRUE(p.c) << p.error;
  EXPECT_EQ(p.c->id, "c1");
  ASSERT_EQ(p.c->family, &graze::SphereCase::family());
  const auto& s = p.c->as<graze::SphereCase>();
  EXPECT_EQ(s.ray.o[2], -5.0);
  EXPECT_EQ(s.radius, 3.0);
  EXPECT_EQ(s.center[0], 0x1.999999999999ap-4);  // 0.1 to nearest
}

TEST(CaseIo, DecimalIsNearestDouble) {
  // 2^53 + 1 is a tie between 2^53 and 2^53 + 2: to even, 2^53.
  auto p = parse_case_line(R"({"kind":"quadratic","coef":[9007199254740993, 1e-320, 5e-324]})", 1);
  ASSERT_TRUE(p.c) << p.error;
  const auto& q = p.c->as<graze::QuadraticCase>();
  EXPECT_EQ(q.coef[0], 9007199254740992.0);
  EXPECT_EQ(q.coef[2], std::numeric_limits<double>::denorm_min());
}

TEST(CaseIo, ReadsEveryKind) {
  const char* lines[] = {
      R"({"kind":"quadric","ray":{"o":[0,0,0],"d":[1,0,0]},"coef":[1,0,0,1,0,1,0,0,0,-1]})",
      R"({"kind":"polygon","ray":{"o":[0,0,0],"d":[0,0,1]},"vertices":[[0,0,1],[1,0,1],[0,1,1]]})",
      R"({"kind":"polyhedron","ray":{"o":[0,0,0],"d":[0,0,1]},"halfspaces":[[0,0,1,-1]]})",
      R"({"kind":"mesh","ray":{"o":[0,0,0],"d":[0,0,1]},"vertices":[[0,0,1],[1,0,1],[0,1,1]],"triangles":[[0,1,2]]})",
  };
  for (const char* l : lines) EXPECT_TRUE(parse_case_line(l, 1).c) << l << parse_case_line(l, 1).error;
}

TEST(CaseIo, RoundTripsExactly) {
  graze::SphereCase c;
  c.ray = {{-0.0, std::numeric_limits<double>::denorm_min(), 0x1.fffffffffffffp+1023},
           {0x1.123456789abcdp-1000, 1, -3}};
  c.center = {0.1, 0.2, 0.3};
  c.radius = 0x1p-1022;
  graze::Case cs = graze::Case::of(c);
  cs.id = "x";
  auto p = parse_case_line(graze::to_json_line(cs), 1);
  ASSERT_TRUE(p.c) << p.error;
  EXPECT_EQ(p.c->id, "x");
  const auto& r = p.c->as<graze::SphereCase>();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(std::signbit(r.ray.o[i]), std::signbit(c.ray.o[i]));
    EXPECT_EQ(r.ray.o[i], c.ray.o[i]);
    EXPECT_EQ(r.ray.d[i], c.ray.d[i]);
    EXPECT_EQ(r.center[i], c.center[i]);
  }
  EXPECT_EQ(r.radius, c.radius);
}

struct Bad {
  const char* name;  // the test's name
  const char* line;
  const char* expect;  // a fragment of the error
};
// What ctest and GoogleTest print for a parameter: its name, not its bytes.
void PrintTo(const Bad& p, std::ostream* os) { *os << p.name; }


class BadInput : public ::testing::TestWithParam<Bad> {};

TEST_P(BadInput, NamesTheLineAndTheProblem) {
  auto p = parse_case_line(GetParam().line, 42);
  ASSERT_FALSE(p.c);
  EXPECT_NE(p.error.find("line 42: "), std::string::npos) << p.error;
  EXPECT_NE(p.error.find(GetParam().expect), std::string::npos) << p.error;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values(
        Bad{"NotJson", "not json", "invalid JSON"}, Bad{"NotAnObject", "[1,2]", "expected a JSON object"},
        Bad{"NoKind", R"({"ray":{}})", "field \"kind\": missing"}, Bad{"UnknownKind", R"({"kind":"torus"})", "unknown kind \"torus\""},
        Bad{"ZeroDirection", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,0]},"center":[0,0,0],"radius":1})", "direction is zero"},
        Bad{"ZeroRadius", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":0})", "radius\": must be > 0"},
        Bad{"NegativeRadius", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":-2})", "must be > 0"},
        Bad{"ShortCenter", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0],"radius":1})", "center\": expected 3 numbers, got 2"},
        Bad{"NanOrigin", R"({"kind":"sphere","ray":{"o":[0,"nan",0],"d":[0,0,1]},"center":[0,0,0],"radius":1})", "ray.o[1]\": not finite"},
        Bad{"InfiniteCenter", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,"inf"],"radius":1})", "not finite"},
        Bad{"DecimalBeyondRange", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1e999]},"center":[0,0,0],"radius":1})", "beyond the range"},
        Bad{"InexactHexFloat", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,"0x1.00000000000001p+0"],"radius":1})", "not exactly representable"},
        Bad{"BooleanNumber", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,true],"radius":1})", "expected a number"},
        Bad{"MissingDirection", R"({"kind":"sphere","ray":{"o":[0,0,0]},"center":[0,0,0],"radius":1})", "ray.d\": missing"},
        Bad{"AllZeroQuadric", R"({"kind":"quadric","ray":{"o":[0,0,0],"d":[0,0,1]},"coef":[0,0,0,0,0,0,0,0,0,0]})", "every coefficient is zero"},
        Bad{"ShortQuadric", R"({"kind":"quadric","ray":{"o":[0,0,0],"d":[0,0,1]},"coef":[1,2,3]})", "expected 10 numbers"},
        Bad{"ShortQuadratic", R"({"kind":"quadratic","coef":[1,2]})", "expected 3 numbers"},
        Bad{"TwoVertexPolygon", R"({"kind":"polygon","ray":{"o":[0,0,0],"d":[0,0,1]},"vertices":[[0,0,1],[1,0,1]]})", "at least 3 vertices"},
        Bad{"MeshIndexOutOfRange", R"({"kind":"mesh","ray":{"o":[0,0,0],"d":[0,0,1]},"vertices":[[0,0,1]],"triangles":[[0,1,2]]})", "out of range"},
        Bad{"ZeroNormalHalfspace", R"({"kind":"polyhedron","ray":{"o":[0,0,0],"d":[0,0,1]},"halfspaces":[[0,0,0,1]]})", "zero normal"},
        Bad{"NoHalfspace", R"({"kind":"polyhedron","ray":{"o":[0,0,0],"d":[0,0,1]},"halfspaces":[]})", "at least one halfspace"}),
    [](const ::testing::TestParamInfo<Bad>& i) { return std::string(i.param.name); });

TEST(CaseIo, ErrorKeepsTheId) {
  auto p = parse_case_line(R"({"id":"bad7","kind":"sphere"})", 3);
  EXPECT_EQ(p.id, "bad7");
  EXPECT_FALSE(p.c);
}

TEST(CaseIo, BlankLinesAreSkipped) { EXPECT_TRUE(parse_case_line("   ", 1).blank); }

TEST(CaseIo, HexOfLongDoubleRoundTrips) {
  for (long double x : {1.0L, -0.1L, 1.0L + 0x1p-63L, std::numeric_limits<long double>::denorm_min(),
                        std::numeric_limits<long double>::max()}) {
    EXPECT_EQ(std::strtold(graze::hex(x).c_str(), nullptr), x) << graze::hex(x);
  }
  EXPECT_EQ(graze::hex(1.0L + 0x1p-63L), "0x1.0000000000000002p+0");
}

}  // namespace

// Regression: GCC 12.2's SLP vectorizer (-O3) left the x and y of a mesh's
// last two points unrounded when rounding its inputs to f32 (66 points:
// 64 and 65), so mesh/seams:1:1267's f32 reference was computed on inputs no
// f32 routine saw, and its exact edge hit was filed as a face hit (Embree's
// default scenes' misses there were false misses, not cracks). Each
// coordinate is checked against its own rounding through a volatile float.
TEST(CaseIO, AMeshsF32InputsAreEveryCoordinateRounded) {
  const auto* g = graze::gen::find_generator("mesh/seams");
  ASSERT_NE(g, nullptr);
  const graze::Case c = graze::gen::generate(*g, 1, 1267);
  const graze::Case r = graze::rounded_to_float(c);
  const auto& a = c.as<graze::MeshCase>().vertices;
  const auto& b = r.as<graze::MeshCase>().vertices;
  ASSERT_EQ(a.size(), 66u);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      volatile float f = static_cast<float>(a[i][k]);
      EXPECT_EQ(b[i][k], static_cast<double>(f)) << "point " << i << ", coordinate " << k;
    }
  // The f32 inputs' exact first hit is on the shared edge of triangles 117 and 119.
  const graze::ExactAnswer e = graze::oracle(r, graze::exact::kF32);
  const auto& m = e.as<graze::exact::MeshResult>();
  EXPECT_EQ(m.on, graze::exact::Contact::edge);
  EXPECT_TRUE(m.crossing);
}
