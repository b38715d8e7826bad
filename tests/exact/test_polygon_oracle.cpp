// The polygon and mesh oracle on cases whose answers are stated by hand.
#include <gtest/gtest.h>

#include <ostream>

#include <cmath>
#include <vector>

#include "exact/oracle.hpp"
#include "tests/exact/decision_counts.hpp"

namespace graze::exact {
// What GoogleTest prints for a method parameter: its name.
void PrintTo(Method m, std::ostream* os) { *os << to_string(m); }
}  // namespace graze::exact

namespace {

namespace ex = graze::exact;
using PV = ex::PolygonVerdict;
using V = std::array<double, 3>;

const std::vector<V> kTri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// Every polygon test runs under each oracle method (the filtered one
// answers most of these cases itself: PolygonFilter below checks that it
// does), against the answers stated here.
ex::Method g_method = ex::Method::integer;
ex::PolygonResult shoot(V o, V d, const std::vector<V>& vs = kTri) {
  ex::PolygonInput in{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, vs.data(), static_cast<int>(vs.size())};
  return ex::polygon(in, ex::kAllFormats, g_method);
}
class PolygonOracle : public ::testing::TestWithParam<ex::Method> {
 protected:
  void SetUp() override { g_method = GetParam(); }
};
std::string method_name(const ::testing::TestParamInfo<ex::Method>& i) { return std::string(ex::to_string(i.param)); }
INSTANTIATE_TEST_SUITE_P(Methods, PolygonOracle,
                         ::testing::Values(ex::Method::integer, ex::Method::filtered, ex::Method::reference), method_name);

TEST_P(PolygonOracle, Interior) {
  auto r = shoot({0.25, 0.25, -1}, {0, 0, 2});
  EXPECT_EQ(r.verdict, PV::hit);
  EXPECT_EQ(r.t.f64, 0.5);
  EXPECT_TRUE(r.convex);
}

TEST_P(PolygonOracle, EdgeAndVertex) {
  auto e = shoot({0.5, 0.5, -1}, {0, 0, 1});  // on the hypotenuse, edge 1 (v1 to v2)
  EXPECT_EQ(e.verdict, PV::edge);
  EXPECT_EQ(e.where, 1);
  EXPECT_EQ(e.t.f64, 1.0);
  auto v = shoot({0, 1, 3}, {0, 0, -1});
  EXPECT_EQ(v.verdict, PV::vertex);
  EXPECT_EQ(v.where, 2);
  EXPECT_TRUE(ex::is_boundary(e.verdict));
}

TEST_P(PolygonOracle, JustOffTheEdge) {
  // One ulp beyond the hypotenuse x + y = 1 along x.
  auto r = shoot({std::nextafter(0.5, 1.0), 0.5, -1}, {0, 0, 1});
  EXPECT_EQ(r.verdict, PV::miss);
  auto s = shoot({std::nextafter(0.5, 0.0), 0.5, -1}, {0, 0, 1});
  EXPECT_EQ(s.verdict, PV::hit);
}

TEST_P(PolygonOracle, OutsideBehindParallelInPlane) {
  EXPECT_EQ(shoot({0.75, 0.75, -1}, {0, 0, 1}).verdict, PV::miss);
  EXPECT_FALSE(shoot({0.75, 0.75, -1}, {0, 0, 1}).has_t);
  EXPECT_EQ(shoot({0.25, 0.25, 1}, {0, 0, 1}).verdict, PV::miss);    // the plane is behind
  EXPECT_EQ(shoot({0.25, 0.25, 1}, {1, 0, 0}).verdict, PV::miss);    // parallel above it
  EXPECT_EQ(shoot({-1, 0.25, 0}, {1, 0, 0}).verdict, PV::in_plane);  // in its plane
}

TEST_P(PolygonOracle, OriginOnThePolygonIsAHitAtZero) {
  auto r = shoot({0.25, 0.25, 0}, {0, 0, 1});
  EXPECT_EQ(r.verdict, PV::hit);
  EXPECT_EQ(r.t.f64, 0.0);
}

TEST_P(PolygonOracle, ConcavePolygon) {
  // An arrow notch: the point (1, 1.5) is in the notch, outside.
  const std::vector<V> notch = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};
  EXPECT_EQ(shoot({1, 1.5, 5}, {0, 0, -1}, notch).verdict, PV::miss);
  EXPECT_EQ(shoot({1, 0.5, 5}, {0, 0, -1}, notch).verdict, PV::hit);
  EXPECT_EQ(shoot({1.5, 1.5, 5}, {0, 0, -1}, notch).verdict, PV::edge);  // on the notch edge
  EXPECT_FALSE(shoot({1, 0.5, 5}, {0, 0, -1}, notch).convex);
}

// The boundary of a polygon of more than three vertices, indices as stated:
// the notch's reflex vertex 3, vertex 0, the middle of edge 0, and edge 4
// (v4 → v0, x = 0) met by a tilted ray.
TEST_P(PolygonOracle, ConcavePolygonEdgesAndVertices) {
  const std::vector<V> notch = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};
  const auto v3 = shoot({1, 1, 5}, {0, 0, -1}, notch);
  EXPECT_EQ(v3.verdict, PV::vertex);
  EXPECT_EQ(v3.where, 3);
  const auto v0 = shoot({0, 0, 1}, {0, 0, -1}, notch);
  EXPECT_EQ(v0.verdict, PV::vertex);
  EXPECT_EQ(v0.where, 0);
  const auto e0 = shoot({1, 0, 2}, {0, 0, -1}, notch);
  EXPECT_EQ(e0.verdict, PV::edge);
  EXPECT_EQ(e0.where, 0);
  const auto e4 = shoot({-1, 1.5, 1}, {1, 0, -1}, notch);  // meets z = 0 at (0, 1.5)
  EXPECT_EQ(e4.verdict, PV::edge);
  EXPECT_EQ(e4.where, 4);
  EXPECT_EQ(e4.t.f64, 1.0);
  EXPECT_EQ(shoot({-1, 2.5, 1}, {1, 0, -1}, notch).verdict, PV::miss);  // (0, 2.5): beyond vertex 4
}

TEST_P(PolygonOracle, TiltedPlaneAndEveryDominantAxis) {
  // The triangle of kTri mapped to the plane x = 1 + y/2 + z/4, in three
  // coordinate orders.
  const std::vector<V> tri = {{1, 0, 0}, {1.5, 1, 0}, {1.25, 0, 1}};
  auto r = shoot({-3, 0.25, 0.25}, {1, 0, 0}, tri);  // x = 1 + 1/8 + 1/16 at y = z = 1/4
  EXPECT_EQ(r.verdict, PV::hit);
  EXPECT_EQ(r.t.f64, 4 + 0.1875);
  const std::vector<V> yz = {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(shoot({5, 0.25, 0.25}, {-1, 0, 0}, yz).verdict, PV::hit);
  const std::vector<V> xz = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  EXPECT_EQ(shoot({0.25, 5, 0.25}, {0, -1, 0}, xz).verdict, PV::hit);
}

TEST_P(PolygonOracle, TIsCorrectlyRounded) {
  auto r = shoot({0.25, 0.25, -1}, {0, 0, 3});  // t = 1/3
  EXPECT_EQ(r.t.f64, 1.0 / 3.0);
  EXPECT_EQ(r.t.f32, 1.0f / 3.0f);
}

struct BadPolygon {
  const char* name;  // the test's name
  std::vector<V> v;
  const char* expect;
};
// What ctest and GoogleTest print for a parameter: its name, not its bytes.
void PrintTo(const BadPolygon& p, std::ostream* os) { *os << p.name; }

class InvalidPolygons : public ::testing::TestWithParam<BadPolygon> {};
TEST_P(InvalidPolygons, AreRejectedWithAReasonByEveryMethod) {
  for (ex::Method m : {ex::Method::integer, ex::Method::filtered, ex::Method::reference}) {
    g_method = m;
    auto r = shoot({0, 0, -1}, {0, 0, 1}, GetParam().v);
    EXPECT_FALSE(r.valid) << ex::to_string(m);
    EXPECT_NE(r.error.find(GetParam().expect), std::string::npos) << ex::to_string(m) << ": " << r.error;
  }
}

// The ray-free validity check the generators use gives the same error, by
// the doubles (in range) and by the integers (scaled beyond the range).
TEST_P(InvalidPolygons, AreRejectedWithTheSameReasonWithoutARay) {
  for (int shift : {0, 400}) {
    std::vector<V> v = GetParam().v;
    for (auto& p : v)
      for (double& x : p) x = std::ldexp(x, shift);
    std::string error;
    EXPECT_FALSE(ex::polygon_valid(v.data(), static_cast<int>(v.size()), &error)) << shift;
    EXPECT_NE(error.find(GetParam().expect), std::string::npos) << shift << ": " << error;
  }
}
INSTANTIATE_TEST_SUITE_P(
    Cases, InvalidPolygons,
    ::testing::Values(BadPolygon{"NotPlanar", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0x1p-40}, {0, 1, 0}}, "not planar: vertex 3"},
                      BadPolygon{"Collinear", {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, "collinear"},
                      BadPolygon{"BowTie", {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, "self-intersecting"},
                      BadPolygon{"RepeatedVertex", {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "coincide"},
                      BadPolygon{"FoldBack", {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}}, "fold back"},
                      BadPolygon{"EdgeCrossing", {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {3, 1, 0}}, "self-intersecting"}),
    [](const ::testing::TestParamInfo<BadPolygon>& i) { return std::string(i.param.name); });

// The self-intersection error names the first meeting pair in (i, j) order
// (what the plain pairwise loop found; the sweep must agree): the bow tie's
// diagonals 0 and 2; in EdgeCrossing edge 1 (x = 2) meets edges 3 and 4,
// and 3 is named.
TEST_P(PolygonOracle, SelfIntersectionNamesTheFirstPair) {
  EXPECT_NE(shoot({0, 0, -1}, {0, 0, 1}, {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}).error.find("edges 0 and 2 meet"),
            std::string::npos);
  EXPECT_NE(shoot({0, 0, -1}, {0, 0, 1}, {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {3, 1, 0}})
                .error.find("edges 1 and 3 meet"),
            std::string::npos);
  // The same crossing with 20 vertices on an arc below the bottom edge
  // (beyond 16 edges the pairs are found by the sweep): edge 21 (x = 2)
  // meets edges 23 and 24, and 23 is named; the arc meets nothing.
  std::vector<V> v = {{0, 0, 0}};
  for (int i = 1; i <= 20; ++i) {
    const double x = 2.0 * i / 21;
    v.push_back({x, -x * (2 - x) / 2, 0});
  }
  for (V p : std::vector<V>{{2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {3, 1, 0}}) v.push_back(p);
  const std::string error = shoot({0, 0, -1}, {0, 0, 1}, v).error;
  EXPECT_NE(error.find("edges 21 and 23 meet"), std::string::npos) << error;
}

// A polygon of 4096 vertices (a regular one, rounded to doubles in the
// plane z = 0, convex) is valid, and its centre is hit.
TEST_P(PolygonOracle, ALargePolygonIsValid) {
  std::vector<V> vs;
  for (int i = 0; i < 4096; ++i) vs.push_back({std::cos(i * 2 * M_PI / 4096), std::sin(i * 2 * M_PI / 4096), 0});
  const auto r = shoot({0x1p-4, 0, -1}, {0, 0, 1}, vs);
  EXPECT_TRUE(r.valid) << r.error;
  EXPECT_EQ(r.verdict, PV::hit);
  EXPECT_EQ(r.t.f64, 1.0);
  EXPECT_TRUE(ex::polygon_valid(vs.data(), static_cast<int>(vs.size())));
}

// The filtered method answers a polygon of 4+ vertices itself where every
// sign is clear: its decision counters move, not the exact stage's.
TEST(PolygonFilter, AnswersAConcavePolygonAndANonPlanarOneItself) {
  g_method = ex::Method::filtered;
  const std::vector<V> notch = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};
  const auto valid0 = decisions("polygon.valid"), locate0 = decisions("polygon.locate");
  EXPECT_EQ(shoot({1, 1.5, 5}, {0, 0, -1}, notch).verdict, PV::miss);
  EXPECT_EQ(shoot({1, 0.5, 5}, {0, 0, -1}, notch).verdict, PV::hit);
  const auto valid1 = decisions("polygon.valid"), locate1 = decisions("polygon.locate");
  EXPECT_EQ(valid1.first - valid0.first, 2u);
  EXPECT_EQ(locate1.first - locate0.first, 2u);
  EXPECT_EQ(valid1.second, valid0.second);
  EXPECT_EQ(locate1.second, locate0.second);
  // Invalid: answered by the exact predicates on the doubles.
  const auto r = shoot({0, 0, -1}, {0, 0, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0x1p-40}, {0, 1, 0}});
  EXPECT_NE(r.error.find("not planar: vertex 3"), std::string::npos) << r.error;
  EXPECT_EQ(decisions("polygon.valid").first - valid1.first, 1u);
}

// Inputs far beyond the filter's range (2^±120) are scaled into it by one
// power of two: the same answers (t is scale-free: 5 here), from the filter.
TEST(PolygonFilter, ScalesInputsBeyondItsRangeByAPowerOfTwo) {
  g_method = ex::Method::filtered;
  for (int e : {-300, 300}) {
    std::vector<V> notch = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};
    for (auto& v : notch)
      for (double& x : v) x = std::ldexp(x, e);
    const auto valid0 = decisions("polygon.valid");
    const auto r = shoot({std::ldexp(1.0, e), std::ldexp(0.5, e), std::ldexp(5.0, e)}, {0, 0, -std::ldexp(1.0, e)}, notch);
    EXPECT_EQ(r.verdict, PV::hit) << e;
    EXPECT_EQ(r.t.f64, 5.0) << e;
    EXPECT_EQ(decisions("polygon.valid").first - valid0.first, 1u) << e;
  }
}

// A point on an edge, at a vertex, or at a vertex's level: signs that are
// exactly 0, which the filtered stage takes from the exact plane and side
// (expansions) and locates as the exact stage does, not leaving them to it.
TEST(PolygonFilter, LocatesTheBoundaryItself) {
  g_method = ex::Method::filtered;
  const std::vector<V> notch = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};
  const auto locate0 = decisions("polygon.locate");
  const auto edge = shoot({1.5, 1.5, 5}, {0, 0, -1}, notch);
  EXPECT_EQ(edge.verdict, PV::edge);
  EXPECT_EQ(edge.where, 2);                                           // the edge (2, 2) → (1, 1)
  EXPECT_EQ(shoot({0.5, 1, 5}, {0, 0, -1}, notch).verdict, PV::hit);  // at vertex 3's level y = 1
  const auto vertex = shoot({1, 1, 5}, {0, 0, -1}, notch);
  EXPECT_EQ(vertex.verdict, PV::vertex);
  EXPECT_EQ(vertex.where, 3);
  EXPECT_EQ(vertex.t.f64, 5.0);
  EXPECT_EQ(decisions("polygon.locate").second, locate0.second);
  EXPECT_EQ(decisions("polygon.locate").first - locate0.first, 3u);
  // The same answers, figures included, as every decision exact.
  for (const V& o : {V{1.5, 1.5, 5}, V{0.5, 1, 5}, V{1, 1, 5}}) {
    g_method = ex::Method::filtered;
    const auto f = shoot(o, {0, 0, -1}, notch);
    g_method = ex::Method::reference;
    const auto r = shoot(o, {0, 0, -1}, notch);
    EXPECT_EQ(f.verdict, r.verdict);
    EXPECT_EQ(f.where, r.where);
    EXPECT_EQ(f.grazing, r.grazing);
    EXPECT_EQ(f.cancellation_bits, r.cancellation_bits);
  }
}

// A triangle's edge and vertex, likewise.
TEST(PolygonFilter, LocatesATrianglesBoundaryItself) {
  g_method = ex::Method::filtered;
  const std::vector<V> tri = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  const auto triangle0 = decisions("polygon.triangle");
  const auto edge = shoot({2, 2, 1}, {0, 0, -1}, tri);
  EXPECT_EQ(edge.verdict, PV::edge);
  EXPECT_EQ(edge.where, 1);
  const auto vertex = shoot({0, 4, 1}, {0, 0, -1}, tri);
  EXPECT_EQ(vertex.verdict, PV::vertex);
  EXPECT_EQ(vertex.where, 2);
  EXPECT_EQ(vertex.grazing, 0.0);
  EXPECT_EQ(decisions("polygon.triangle").second, triangle0.second);
}

// ---------------------------------------------------------------- meshes

ex::MeshResult mesh(V o, V d, const std::vector<V>& vs, const std::vector<std::array<long long, 3>>& ts) {
  ex::MeshInput in{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, vs.data(), static_cast<int>(vs.size()),
                   ts.data(), static_cast<int>(ts.size())};
  return ex::mesh(in);
}

const std::vector<V> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<std::array<long long, 3>> kSplit = {{0, 1, 2}, {0, 2, 3}};

// Regression (mesh/seams:1:399, a direction 1 ulp off an axis): with one
// power of two over the points and the direction, a subnormal component
// made every vertex an integer near 2^1076, whose conversion to double
// overflowed and left the grazing label NaN. The plane point (1, 1) of the
// triangle (0,0) (4,0) (0,4): 1 from the legs, the longest edge √32.
TEST(Regression, ASubnormalDirectionKeepsTheGrazingLabel) {
  const std::vector<V> tri = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}};
  const V o = {1, 1, -1}, d = {0x0.0000000000001p-1022, 0, 1};
  const double expected = -1.0 / std::sqrt(32.0);
  const auto m = mesh(o, d, tri, {{0, 1, 2}});
  EXPECT_TRUE(m.hit);
  EXPECT_EQ(m.t.f64, 1.0);
  EXPECT_EQ(m.grazing, expected);
  for (ex::Method method : {ex::Method::integer, ex::Method::filtered}) {
    g_method = method;
    const auto p = shoot(o, d, tri);
    EXPECT_EQ(p.verdict, PV::hit) << ex::to_string(method);
    EXPECT_EQ(p.t.f64, 1.0) << ex::to_string(method);
    EXPECT_EQ(p.grazing, expected) << ex::to_string(method);
  }
}

TEST(MeshOracle, ThroughTheSharedDiagonal) {
  auto r = mesh({0.5, 0.5, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_TRUE(r.hit);
  EXPECT_EQ(r.on, ex::Contact::edge);
  EXPECT_FALSE(r.border);
  EXPECT_TRUE(r.crossing);
  EXPECT_EQ(r.triangle, 0);
  EXPECT_EQ(r.first_hits, (std::vector<int>{0, 1}));
}

TEST(MeshOracle, BorderEdgeAndVertex) {
  auto e = mesh({0.5, 0, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_EQ(e.on, ex::Contact::edge);
  EXPECT_TRUE(e.border);
  auto v = mesh({0, 0, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_EQ(v.on, ex::Contact::vertex);
  EXPECT_TRUE(v.border);
}

TEST(MeshOracle, FaceHitAndMiss) {
  auto f = mesh({0.75, 0.25, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_EQ(f.on, ex::Contact::face);
  EXPECT_EQ(f.triangle, 0);
  EXPECT_FALSE(mesh({2, 2, -1}, {0, 0, 1}, kQuad, kSplit).hit);
}

TEST(MeshOracle, FirstHitOfTwoLayers) {
  std::vector<V> vs = kQuad;
  for (const auto& v : kQuad) vs.push_back({v[0], v[1], 1});
  const std::vector<std::array<long long, 3>> ts = {{4, 5, 6}, {0, 1, 2}};
  auto r = mesh({0.75, 0.25, 3}, {0, 0, -1}, vs, ts);
  EXPECT_EQ(r.t.f64, 2.0);
  EXPECT_EQ(r.triangle, 0);
}

TEST(MeshOracle, InteriorVertexOfAClosedFan) {
  // Four triangles around (0, 0, 0): the centre is not on the border.
  const std::vector<V> vs = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  const std::vector<std::array<long long, 3>> ts = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  auto r = mesh({0.25, 0.5, 1}, {-0.25, -0.5, -1}, vs, ts);
  EXPECT_EQ(r.on, ex::Contact::vertex);
  EXPECT_FALSE(r.border);
  EXPECT_TRUE(r.crossing);
  EXPECT_EQ(r.first_hits.size(), 4u);
}

TEST(MeshOracle, FoldedSeamIsAGrazeNotACrossing) {
  // A quad folded along its diagonal 0-2 like a roof, ridge at z = 0.
  const std::vector<V> roof = {{0, 0, 0}, {1, 0, -1}, {1, 1, 0}, {0, 1, -1}};
  // From above, through the ridge: the ray crosses the roof.
  auto down = mesh({0.5, 0.5, 1}, {0, 0, -1}, roof, kSplit);
  EXPECT_EQ(down.on, ex::Contact::edge);
  EXPECT_TRUE(down.crossing);
  // Level with the ridge and across it: both halves fall away below the
  // ray, which only touches the ridge (missing both triangles is right).
  auto across = mesh({-1.5, 2.5, 0}, {1, -1, 0}, roof, kSplit);
  EXPECT_EQ(across.on, ex::Contact::edge);
  EXPECT_EQ(across.t.f64, 2.0);
  EXPECT_FALSE(across.crossing);
}

TEST(MeshOracle, DegenerateTriangleIsAnError) {
  const std::vector<V> vs = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  auto r = mesh({0, 0, -1}, {0, 0, 1}, vs, {{0, 1, 2}});
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.error.find("triangle 0"), std::string::npos);
}

}  // namespace

namespace {

// The oracle's side of the crack regression (tests/float/test_polygon.cpp):
// the ray hits the shared diagonal exactly, at t = 1, and crosses there.
TEST(MeshOracle, TheMollerTrumboreCrackIsASeamHit) {
  const std::vector<V> vs = {{-0x1.9279p+0, -0x1.9c9a8p+0, 0x1.4254p-3}, {0x1.fbc4p+0, -0x1.662f8p+0, -0x1.2a22p-1},
                             {0x1.ce918p+0, 0x1.d9f28p+0, -0x1.414fp-1}, {-0x1.671p+0, 0x1.b91cp+0, -0x1.d629p-1}};
  auto r = mesh({0x1.189c0cp+2, 0x1.ac838p-2, 0x1.3c3b6p+1}, {-0x1.8p+1, 0x1p+0, -0x1.8p+1}, vs, kSplit);
  EXPECT_TRUE(r.hit);
  EXPECT_EQ(r.t.f64, 1.0);
  EXPECT_EQ(r.on, ex::Contact::edge);
  EXPECT_FALSE(r.border);
  EXPECT_TRUE(r.crossing);
}

}  // namespace

#include "gen/generators.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/mesh.hpp"
#include "tests/exact/mesh_results.hpp"

namespace {

// The mesh oracle's cull changes no answer: with and without it, on every
// mesh generator case, the results agree field by field.
TEST(MeshOracle, CullingChangesNothing) {
  const auto* g = graze::gen::find_generator("mesh/seams");
  int culled_cases = 0;
  for (int i = 0; i < 1500; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 17, i);
    const auto& c = cs.as<graze::MeshCase>();
    auto in = graze::mesh_input(c);
    in.cull = true;
    const auto a = ex::mesh(in);
    in.cull = false;
    const auto b = ex::mesh(in);
    graze::test::expect_same_mesh_result(a, b, graze::to_json_line(cs));
    culled_cases += c.triangles.size() > 2;
  }
  EXPECT_GT(culled_cases, 500);
}

// The mesh oracle against its triangles taken one at a time as polygons
// (the polygon oracle locates the plane point by its projected
// orientations, not by the line's Plücker sides the mesh oracle uses): the
// first hit's t is the least t of a triangle met, the first hits are every
// triangle met at that t, and the contact is theirs.
TEST(MeshOracle, AgreesWithItsTrianglesAsPolygons) {
  const auto* g = graze::gen::find_generator("mesh/seams");
  int contacts = 0;
  for (int i = 0; i < 1500; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 23, i);
    const auto& c = cs.as<graze::MeshCase>();
    const auto in = graze::mesh_input(c);
    const auto m = ex::mesh(in, ex::kF64 | ex::kExactT, ex::Method::filtered);
    const std::string what = graze::to_json_line(cs);
    ASSERT_TRUE(m.valid) << what;
    std::vector<std::pair<int, ex::PolygonResult>> met;
    for (int k = 0; k < in.triangle_count; ++k) {
      const std::array<double, 3> tri[3] = {in.vertices[in.triangles[k][0]], in.vertices[in.triangles[k][1]],
                                            in.vertices[in.triangles[k][2]]};
      ex::PolygonInput pin{{in.o[0], in.o[1], in.o[2]}, {in.d[0], in.d[1], in.d[2]}, tri, 3};
      auto p = ex::polygon(pin, ex::kF64 | ex::kExactT, ex::Method::reference);
      ASSERT_TRUE(p.valid) << what;
      if (p.has_t) met.emplace_back(k, std::move(p));
    }
    ASSERT_EQ(m.hit, !met.empty()) << what;
    if (met.empty()) continue;
    const ex::ExactReal* least = met[0].second.t_exact.get();
    for (const auto& [k, p] : met)
      if (ex::compare(*p.t_exact, *least) < 0) least = p.t_exact.get();
    std::vector<int> first;
    bool all_edge = true, all_vertex = true;
    for (const auto& [k, p] : met)
      if (ex::compare(*p.t_exact, *least) == 0) {
        first.push_back(k);
        all_edge = all_edge && p.verdict == PV::edge;
        all_vertex = all_vertex && p.verdict == PV::vertex;
      }
    EXPECT_EQ(ex::compare(*m.t_exact, *least), 0) << what;
    EXPECT_EQ(m.first_hits, first) << what;
    EXPECT_EQ(m.triangle, first.front()) << what;
    const auto on = all_edge ? ex::Contact::edge : all_vertex ? ex::Contact::vertex : ex::Contact::face;
    EXPECT_EQ(m.on, on) << what;
    contacts += on != ex::Contact::face;
  }
  EXPECT_GT(contacts, 300);  // the generator's seams: edges and vertices met exactly
}

// ---------------------------------------------------------------- the mesh's filtered stage

ex::MeshResult mesh_by(ex::Method m, V o, V d, const std::vector<V>& vs,
                       const std::vector<std::array<long long, 3>>& ts) {
  ex::MeshInput in{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, vs.data(), static_cast<int>(vs.size()),
                   ts.data(), static_cast<int>(ts.size())};
  return ex::mesh(in, ex::kAllFormats, m);
}
// The filtered answer of a case, checked to come from the filtered stage
// (mesh.first decided there, nothing left to the exact stage).
ex::MeshResult filtered_mesh(V o, V d, const std::vector<V>& vs, const std::vector<std::array<long long, 3>>& ts) {
  const auto first0 = decisions("mesh.first"), crossing0 = decisions("mesh.crossing");
  auto r = mesh_by(ex::Method::filtered, o, d, vs, ts);
  const auto first1 = decisions("mesh.first"), crossing1 = decisions("mesh.crossing");
  EXPECT_EQ(first1.first - first0.first, r.hit ? 1u : 0u);
  EXPECT_EQ(first1.second, first0.second);
  EXPECT_EQ(crossing1.second, crossing0.second);
  const auto ref = mesh_by(ex::Method::reference, o, d, vs, ts);  // and the same answer as every decision exact
  EXPECT_EQ(r.on, ref.on);
  EXPECT_EQ(r.border, ref.border);
  EXPECT_EQ(r.crossing, ref.crossing);
  EXPECT_EQ(r.first_hits, ref.first_hits);
  EXPECT_EQ(r.t.f64, ref.t.f64);
  EXPECT_EQ(r.t.f32, ref.t.f32);
  EXPECT_EQ(r.t.f80, ref.t.f80);
  EXPECT_EQ(r.grazing, ref.grazing);
  EXPECT_EQ(r.cancellation_bits, ref.cancellation_bits);
  return r;
}

// A ray exactly through a shared edge: both side products of that edge are
// 0, which only an exact sign (an expansion) shows; the two triangles meet
// the ray at one point, t = 1.
TEST(MeshFilter, DecidesAnEdgeContactItself) {
  // (the reference's answer, MeshOracle.ThroughTheSharedDiagonal, is compared field by field in filtered_mesh)
  const auto r = filtered_mesh({0.5, 0.5, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_EQ(r.on, ex::Contact::edge);
  EXPECT_TRUE(r.crossing);
  EXPECT_EQ(r.first_hits, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.t.f64, 1.0);
  const auto border = filtered_mesh({0.5, 0, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_EQ(border.on, ex::Contact::edge);
  EXPECT_TRUE(border.border);
  EXPECT_EQ(border.first_hits, (std::vector<int>{0}));
}

TEST(MeshFilter, DecidesAVertexContactItself) {
  const std::vector<V> fan = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  const std::vector<std::array<long long, 3>> ts = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  const auto r = filtered_mesh({0.25, 0.5, 1}, {-0.25, -0.5, -1}, fan, ts);
  EXPECT_EQ(r.on, ex::Contact::vertex);
  EXPECT_FALSE(r.border);
  EXPECT_TRUE(r.crossing);
  EXPECT_EQ(r.first_hits, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(r.t.f64, 1.0);
  const auto corner = filtered_mesh({0, 0, -1}, {0, 0, 1}, kQuad, kSplit);
  EXPECT_EQ(corner.on, ex::Contact::vertex);
  EXPECT_TRUE(corner.border);
  EXPECT_FALSE(corner.crossing);
  // A fan whose triangles do not all face one way along the ray: folded
  // back on itself (the fourth triangle's winding reversed), not crossed.
  const std::vector<std::array<long long, 3>> folded = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 1, 4}};
  EXPECT_FALSE(filtered_mesh({0.25, 0.5, 1}, {-0.25, -0.5, -1}, fan, folded).crossing);
}

TEST(MeshFilter, FoldedSeamIsAGrazeNotACrossing) {
  const std::vector<V> roof = {{0, 0, 0}, {1, 0, -1}, {1, 1, 0}, {0, 1, -1}};
  EXPECT_TRUE(filtered_mesh({0.5, 0.5, 1}, {0, 0, -1}, roof, kSplit).crossing);
  const auto across = filtered_mesh({-1.5, 2.5, 0}, {1, -1, 0}, roof, kSplit);
  EXPECT_EQ(across.on, ex::Contact::edge);
  EXPECT_EQ(across.t.f64, 2.0);
  EXPECT_FALSE(across.crossing);
}

// t = 1 + 2^-53 exactly, the midpoint between 1 and its successor in
// double: no enclosure proves its rounding, the exact comparison with the
// midpoint does — to the even neighbour 1 in f32 and f64, and itself in f80.
TEST(MeshFilter, RoundsATieToEvenByExactComparison) {
  const std::vector<V> tri = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  const auto r = filtered_mesh({0.25, 0.25, -0x1p-53}, {0, 0, 1}, tri, {{0, 1, 2}});
  EXPECT_EQ(r.on, ex::Contact::face);
  EXPECT_EQ(r.t.f64, 1.0);
  EXPECT_EQ(r.t.f32, 1.0f);
  EXPECT_EQ(r.t.f80, 1.0L + 0x1p-53L);
  // 1 + 3·2^-53: the midpoint of 1 + 2^-52 and 1 + 2^-51, whose even one is the larger.
  const auto up = filtered_mesh({0.25, 0.25, -0x1.8p-52}, {0, 0, 1}, tri, {{0, 1, 2}});
  EXPECT_EQ(up.t.f64, 0x1.0000000000002p0);
}

// A direction one subnormal ulp off an axis (mesh/seams probes these): the
// cull takes the sides with that component as zero and bounds its share,
// so a triangle far from the ray is still culled, not sent to the
// integers, and the answer is the one without the cull.
TEST(MeshOracle, ASubnormalDirectionComponentStillCulls) {
  const std::vector<V> vs = {{0, 0, 1}, {4, 0, 1}, {0, 4, 1}, {10, 10, 1}, {11, 10, 1}, {10, 11, 1}};
  const std::vector<std::array<long long, 3>> ts = {{0, 1, 2}, {3, 4, 5}};
  const V o = {1, 1, 0}, d = {0x0.0000000000001p-1022, 0, 1};
  const auto cull0 = decisions("mesh.cull");
  const auto r = mesh_by(ex::Method::integer, o, d, vs, ts);
  EXPECT_EQ(decisions("mesh.cull").first - cull0.first, 1u);  // the far triangle
  EXPECT_TRUE(r.hit);
  EXPECT_EQ(r.t.f64, 1.0);
  EXPECT_EQ(r.triangle, 0);
  ex::MeshInput in{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, vs.data(), 6, ts.data(), 2};
  in.cull = false;
  const auto uncut = ex::mesh(in, ex::kAllFormats, ex::Method::reference);
  EXPECT_EQ(r.t.f80, uncut.t.f80);
  EXPECT_EQ(r.grazing, uncut.grazing);
  EXPECT_EQ(r.cancellation_bits, uncut.cancellation_bits);
}

TEST(MeshOracle, CullingKeepsInPlaneAndDegenerateTriangles) {
  // The ray in the plane z = 0 of the first triangle, far from the second.
  const std::vector<V> vs = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}, {7, 7, 7}};
  auto r = mesh({-1, 0.25, 0}, {1, 0, 0}, vs, {{0, 1, 2}, {3, 4, 5}});
  EXPECT_TRUE(r.in_plane);
  // A degenerate triangle the line misses is still an error.
  auto d = mesh({0.25, 0.25, -1}, {0, 0, 1}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {6, 6, 6}, {7, 7, 7}},
                {{0, 1, 2}, {3, 4, 5}});
  EXPECT_FALSE(d.valid);
  EXPECT_NE(d.error.find("triangle 1"), std::string::npos);
}

// ---------------------------------------------------------------- facing

// The side a ray meets a face from, by the exact sign of d·n (n the
// winding's normal by the right hand): stated for kTri, whose n is +z.
TEST(Facing, ARayAgainstTheNormalMeetsTheFront) {
  const double down[3] = {0, 0, -1}, up[3] = {0, 0, 1}, across[3] = {1, 1, 0};
  EXPECT_EQ(ex::facing(down, kTri.data(), nullptr, 3), -1);
  EXPECT_EQ(ex::facing(up, kTri.data(), nullptr, 3), 1);
  EXPECT_EQ(ex::facing(across, kTri.data(), nullptr, 3), 0);
}

// A direction barely off the face's plane is told from edge-on, far from
// the origin (the vertices near 2^30, where Σ v_i × v_{i+1} cancels terms
// of 2^60 to leave n = +z): d·n = -2^-52, then +2^-1074, exactly.
TEST(Facing, AnUlpOffThePlaneIsToldExactly) {
  const std::vector<V> far = {{0x1p30, 0x1p30, 0}, {0x1p30 + 1, 0x1p30, 0}, {0x1p30, 0x1p30 + 1, 0}};
  const double d[3] = {1, 1, -0x1p-52};
  EXPECT_EQ(ex::facing(d, far.data(), nullptr, 3), -1);
  const double e[3] = {1, 1, 0x1p-1074};
  EXPECT_EQ(ex::facing(e, far.data(), nullptr, 3), 1);
}

// Through an index (a mesh's triangle), and reversed winding flips it.
TEST(Facing, AnIndexedTriangleAndItsReversedWinding) {
  const std::vector<V> vs = {{5, 5, 5}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const long long ccw[3] = {1, 2, 3}, cw[3] = {1, 3, 2};
  const double down[3] = {0, 0, -1};
  EXPECT_EQ(ex::facing(down, vs.data(), ccw, 3), -1);
  EXPECT_EQ(ex::facing(down, vs.data(), cw, 3), 1);
}

// A polygon's normal is its winding's even where its first corner is
// reflex: an L-shaped hexagon, counter-clockwise seen from +z, whose
// corner (1,1) would give the opposite sign from its neighbours alone.
TEST(Facing, ANonConvexRingFacesByItsWholeWinding) {
  const std::vector<V> l = {{1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {0, 0, 0}, {2, 0, 0}, {2, 1, 0}};
  const double down[3] = {0, 0, -1};
  EXPECT_EQ(ex::facing(down, l.data(), nullptr, 6), -1);
}

// Under a transform the face is the model face mapped: a mirror (z ↦ −z)
// turns the front away; a rotation keeps it.
TEST(Facing, AMirrorTransformTurnsTheFrontAway) {
  const ex::Affine mirror{{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0}}, turn{{0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 3}};
  const double down[3] = {0, 0, -1}, up[3] = {0, 0, 1};
  EXPECT_EQ(ex::facing(up, kTri.data(), nullptr, 3, &mirror), -1);
  EXPECT_EQ(ex::facing(down, kTri.data(), nullptr, 3, &mirror), 1);
  EXPECT_EQ(ex::facing(down, kTri.data(), nullptr, 3, &turn), -1);
}

}  // namespace
