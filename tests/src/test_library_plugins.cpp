// The library plugins (plugins/): each adapter on hand-stated cases — a
// head-on hit, a miss, a hit through a shared edge, a direction that is not
// unit — so that a mapping error (t not rescaled for a normalised
// direction, a ray cut short) cannot pass for the library's inaccuracy.
// A plugin whose Debian package is not installed is skipped (bootstrap.sh
// installs them all).
#include <gtest/gtest.h>

#include <tuple>
#include <nlohmann/json.hpp>

#include "src/routines.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {

const std::string dir = GRAZE_LIBRARY_PLUGIN_DIR;

// graze replay of case c with the plugin at `path` (a shared library or a worker file).
nlohmann::json replay_with(const std::string& path, const std::string& routines, const std::string& c) {
  const std::string cmd = std::string(GRAZE_BINARY) + " replay --json --plugin " + path + " --routines '" + routines +
                          "' '" + c + "' 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return nlohmann::json::parse(out);
}

nlohmann::json replay(const std::string& plugin, const std::string& routines, const std::string& c) {
  return replay_with(dir + "/" + plugin + ".so", routines, c);
}

// Each routine's answer: "hit"/"miss" and t as a number.
struct Seen {
  std::string answer;
  double t = NAN;
  std::string outcome;
};
std::vector<Seen> answers(const nlohmann::json& r) {
  std::vector<Seen> v;
  for (const auto& a : r["routines"]) {
    Seen s{a["answer"].get<std::string>(), NAN, a["outcome"].get<std::string>()};
    if (a.contains("t")) s.t = std::strtod(a["t"].get<std::string>().c_str(), nullptr);
    if (a.contains("t0")) s.t = std::strtod(a["t0"].get<std::string>().c_str(), nullptr);  // polyhedra
    v.push_back(s);
  }
  EXPECT_GE(v.size(), 1u) << "no routine answered: " << r.dump();  // the plugin loaded, its routines ran
  return v;
}

bool have(const std::string& plugin) { return std::filesystem::exists(dir + "/" + plugin + ".so"); }

// Two triangles sharing the edge (1,0,0)–(0,1,0) in the plane z = 0.
const std::string quad = R"("vertices":[[0,0,0],[1,0,0],[0,1,0],[1,1,0]],"triangles":[[0,1,2],[1,3,2]])";

TEST(EmbreePlugin, MeshHeadOnHitMissAndSharedEdge) {
  if (!have("embree")) GTEST_SKIP() << "libembree-dev not installed";
  // Head on at t = 1, within a few float ulps (Embree's own rounding).
  for (const auto& s : answers(replay("embree", "mesh/embree.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + quad + "}"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_NEAR(s.t, 1.0, 4 * 0x1p-24);
  }
  // Beside the quad: a miss.
  for (const auto& s : answers(replay("embree", "mesh/embree.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(s.answer, "miss");
  // Through the shared edge at (0.5, 0.5): a hit (no crack) at t = 1.
  for (const auto& s : answers(replay("embree", "mesh/embree.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_NE(s.outcome, "CRACK");
    EXPECT_NEAR(s.t, 1.0, 4 * 0x1p-24);
  }
}

// Debian's Embree asserts ray.valid() (|o_k|, |d_k| <= 1.844e18) and aborts
// the process on a ray beyond it (polygon/scale:1:1273, an origin near 2^61:
// a SIGABRT finding per routine before the adapter checked the range). The
// adapter answers GRAZE_OUTSIDE_RANGE there: outside Embree's contract, for
// every routine kind, and just inside the bound Embree is asked.
TEST(EmbreePlugin, ARayBeyondRayValidsBoundIsOutsideItsRangeNotACrash) {
  if (!have("embree")) GTEST_SKIP() << "libembree-dev not installed";
  const std::string far_ray =
      R"("ray":{"o":["0x1.46159662f5319p+61","-0x1.bdbc064ec9e41p+60","-0x1.5cb65070e8676p+61"],)"
      R"("d":["-0x1.b69bee28219aep+61","-0x1.33bb02eb8fff4p+58","0x1.fc1416eae47ep+58"]})";
  const auto polygon = answers(replay("embree", "polygon/embree.*",
                                      R"({"kind":"polygon",)" + far_ray +
                                          R"(,"vertices":[["0x1.58p+58","0x1.23p+59","0x1.4p+56"],)"
                                          R"(["-0x1.8p+57","0x1.6p+57","-0x1.8p+57"],["-0x1.26p+60","0x1.188p+60","0x1.f4p+59"]]})"));
  const auto mesh = answers(replay("embree", "mesh/embree.*", R"({"kind":"mesh",)" + far_ray + "," + quad + "}"));
  const auto sphere = answers(replay("embree", "sphere/embree.*",
                                     R"({"kind":"sphere",)" + far_ray + R"(,"center":[0,0,0],"radius":1})"));
  for (const auto* v : {&polygon, &mesh, &sphere})
    for (const auto& s : *v) {
      EXPECT_EQ(s.outcome, "outside contract");
      EXPECT_EQ(s.answer, "outside its range");
    }
  // 2^60 (< 1.844e18 ≈ 2^60.68) is inside the range: asked, and a plain miss.
  for (const auto& s : answers(replay("embree", "sphere/embree.*",
                                      R"({"kind":"sphere","ray":{"o":["0x1p+60",0,0],"d":[0,1,0]},"center":[0,0,0],"radius":1})")))
    EXPECT_EQ(s.answer, "miss");
}

TEST(EmbreePlugin, TIsAlongTheGivenDirectionNotAUnitOne) {
  if (!have("embree")) GTEST_SKIP() << "libembree-dev not installed";
  // d = (0, 0, 4): the plane z = 0 is at t = 1/4 from z = −1.
  for (const auto& s : answers(replay("embree", "mesh/embree.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}")))
    EXPECT_NEAR(s.t, 0.25, 4 * 0x1p-26);
  for (const auto& s : answers(replay("embree", "sphere/embree.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,8]},"center":[0,0,0],"radius":1})")))
    EXPECT_NEAR(s.t, 0.5, 4 * 0x1p-25);  // the unit sphere at z = −1: t = 4/8
}

TEST(EmbreePlugin, SphereHitMissAndInside) {
  if (!have("embree")) GTEST_SKIP() << "libembree-dev not installed";
  for (const auto& s : answers(replay("embree", "sphere/embree.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_NEAR(s.t, 4.0, 4 * 0x1p-21);
  }
  for (const auto& s : answers(replay("embree", "sphere/embree.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})")))
    EXPECT_EQ(s.answer, "miss");
  // From the centre: the far side, t = 1.
  for (const auto& s : answers(replay("embree", "sphere/embree.*", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":1})"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_NEAR(s.t, 1.0, 4 * 0x1p-24);
  }
}

TEST(EmbreePlugin, TriangleAsAPolygon) {
  if (!have("embree")) GTEST_SKIP() << "libembree-dev not installed";
  for (const auto& s : answers(replay("embree", "polygon/embree.*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,-1],"d":[0,0,2]},"vertices":[[0,0,0],[1,0,0],[0,1,0]]})"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_NEAR(s.t, 0.5, 4 * 0x1p-25);
  }
  // A quadrilateral is not a triangle: not applicable, not a miss.
  for (const auto& s : answers(replay("embree", "polygon/embree.*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},"vertices":[[0,0,0],[1,0,0],[1,1,0],[0,1,0]]})")))
    EXPECT_EQ(s.answer, "not applicable");
}

// Points in polygons: CGAL's bounded_side_2 (both kernels) on the unit
// square: inside, outside, on an edge (boundary: three-valued), and inside
// a hole is outside.
TEST(CgalPlugin, PointInPolygonInsideOutsideBoundaryAndAHole) {
  if (!have("cgal")) GTEST_SKIP() << "the cgal plugin was not built";
  auto at = [](const std::string& p, const std::string& holes = "") {
    return replay("cgal", "point-in-polygon/cgal.*/f64",
                  R"({"kind":"point-in-polygon","point":)" + p + R"(,"polygon":[[0,0],[4,0],[4,4],[0,4]])" + holes + "}");
  };
  for (const auto& s : answers(at("[1,1]"))) EXPECT_EQ(s.answer, "inside");
  for (const auto& s : answers(at("[5,1]"))) EXPECT_EQ(s.answer, "outside");
  for (const auto& s : answers(at("[4,1]"))) {
    EXPECT_EQ(s.answer, "boundary");
    EXPECT_EQ(s.outcome, "ok");  // judged (three-valued) and right
  }
  for (const auto& s : answers(at("[2,2]", R"(,"holes":[[[1,1],[3,1],[3,3],[1,3]]])"))) EXPECT_EQ(s.answer, "outside");
}

// Boost.Geometry: within is the interior (a point on an edge is outside,
// and judged so), covered_by the closure (inside); a point inside either way.
TEST(BoostPlugin, WithinIsOpenAndCoveredByIsClosed) {
  if (!have("boost")) GTEST_SKIP() << "the boost plugin was not built";
  const std::string edge = R"({"kind":"point-in-polygon","point":[4,1],"polygon":[[0,0],[4,0],[4,4],[0,4]]})";
  const auto w = answers(replay("boost", "point-in-polygon/boost.within/f64", edge));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].answer, "outside");
  EXPECT_EQ(w[0].outcome, "ok");
  const auto c = answers(replay("boost", "point-in-polygon/boost.covered-by/f64", edge));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].answer, "inside");
  EXPECT_EQ(c[0].outcome, "ok");
  // Clockwise input is corrected (bg::correct): still inside.
  for (const auto& s : answers(replay("boost", "point-in-polygon/boost.*",
                                      R"({"kind":"point-in-polygon","point":[1,1],"polygon":[[0,0],[0,4],[4,4],[4,0]]})")))
    EXPECT_EQ(s.answer, "inside");
}

}  // namespace

namespace {

TEST(CgalAabbPlugin, MeshHeadOnHitMissSharedEdgeAndDirection) {
  if (!have("cgal")) GTEST_SKIP() << "the cgal plugin was not built";
  for (const auto& s : answers(replay("cgal", "mesh/cgal.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + quad + "}"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_EQ(s.t, 1.0);  // exact in double: o, d and the plane are small integers
  }
  for (const auto& s : answers(replay("cgal", "mesh/cgal.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(s.answer, "miss");
  // Through the shared edge: a hit, with both triangles reported (Epick's
  // exact predicates).
  const auto edge = replay("cgal", "mesh/cgal.aabb-epick/f64", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}");
  ASSERT_EQ(edge["routines"].size(), 1u);
  EXPECT_EQ(edge["routines"][0]["answer"], "hit");
  EXPECT_EQ(edge["routines"][0]["triangles_hit"].size(), 2u);
  // d = (0, 0, 4): t = 1/4, not 1.
  for (const auto& s : answers(replay("cgal", "mesh/cgal.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}")))
    EXPECT_EQ(s.t, 0.25);
}

}  // namespace

namespace {

TEST(BulletPlugin, SphereAndMeshHandStatedCases) {
  if (!have("bullet")) GTEST_SKIP() << "libbullet-dev not installed";
  // Head on, d not unit: the unit sphere at z = −1 from z = −5 is t = 4/8.
  auto s = answers(replay("bullet", "sphere/bullet.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,8]},"center":[0,0,0],"radius":1})"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_NEAR(s[0].t, 0.5, 8 * 0x1p-25);
  // Far beside it: a miss.
  EXPECT_EQ(answers(replay("bullet", "sphere/bullet.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"))[0].answer, "miss");
  // From the centre: Bullet's ray casts report nothing from inside a convex
  // shape (its documented behaviour; graze's contract counts it a false miss).
  EXPECT_EQ(answers(replay("bullet", "sphere/bullet.*", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":1})"))[0].answer, "miss");
  // The mesh: head on (d = 4: t = 1/4), beside, and through the shared edge.
  s = answers(replay("bullet", "mesh/bullet.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_NEAR(s[0].t, 0.25, 8 * 0x1p-26);
  EXPECT_EQ(answers(replay("bullet", "mesh/bullet.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}"))[0].answer, "miss");
  const auto edge = replay("bullet", "mesh/bullet.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}");
  EXPECT_EQ(edge["routines"][0]["answer"], "hit");
  EXPECT_GE(edge["routines"][0]["triangles_hit"].size(), 1u);
}

}  // namespace

namespace {

TEST(OdePlugin, SphereAndMeshHandStatedCases) {
  if (!have("ode")) GTEST_SKIP() << "libode-dev not installed";
  // d = 8: the unit sphere at z = −1 from z = −5 is t = 1/2 (not 4: t is along d, not a unit d).
  auto s = answers(replay("ode", "sphere/ode.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,8]},"center":[0,0,0],"radius":1})"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_NEAR(s[0].t, 0.5, 1e-12);
  EXPECT_EQ(answers(replay("ode", "sphere/ode.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"))[0].answer, "miss");
  // From the centre ODE reports the way out, t = 1.
  s = answers(replay("ode", "sphere/ode.*", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":1})"));
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_NEAR(s[0].t, 1.0, 1e-12);
  // The mesh: head on with d = 4 (t = 1/4), beside it, through the shared edge.
  s = answers(replay("ode", "mesh/ode.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_NEAR(s[0].t, 0.25, 1e-6);  // ODE's trimesh collider (OPCODE) works in float
  EXPECT_EQ(answers(replay("ode", "mesh/ode.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}"))[0].answer, "miss");
  EXPECT_EQ(answers(replay("ode", "mesh/ode.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}"))[0].answer, "hit");
}

}  // namespace

namespace {

// Polyhedra: the box [0,3]×[0,1]×[0,2] with its halfspaces scaled (3x ≤ 9,
// ...: the adapters must not assume unit normals), and the octahedron
// |x| + |y| + |z| ≤ 1 (not a box: a hull).
const std::string box = R"("halfspaces":[[3,0,0,-9],[-3,0,0,0],[0,2,0,-2],[0,-2,0,0],[0,0,4,-8],[0,0,-4,0]])";
const std::string octahedron =
    R"("halfspaces":[[1,1,1,-1],[1,1,-1,-1],[1,-1,1,-1],[1,-1,-1,-1],[-1,1,1,-1],[-1,1,-1,-1],[-1,-1,1,-1],[-1,-1,-1,-1]])";
std::string poly(const std::string& ray, const std::string& shape) {
  return R"({"kind":"polyhedron","ray":)" + ray + "," + shape + "}";
}
Seen only(const nlohmann::json& r) {
  const auto v = answers(r);
  EXPECT_EQ(v.size(), 1u) << r.dump();
  return v.empty() ? Seen{} : v[0];
}

TEST(OdePlugin, BoxHeadOnThroughAnEdgeFromInsideAndBeside) {
  if (!have("ode")) GTEST_SKIP() << "libode-dev not installed";
  // Head on from z = −1 with d = (0, 0, 2): the face z = 0 at t = 1/2.
  auto s = only(replay("ode", "polyhedron/ode.ray-box/*", poly(R"({"o":[1,0.5,-1],"d":[0,0,2]})", box)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 0.5, 1e-15);
  // Through the edge x = 0, z = 0 at 45°: t = 1/2 with d = (2, 0, 2).
  s = only(replay("ode", "polyhedron/ode.ray-box/*", poly(R"({"o":[-1,0.5,-1],"d":[2,0,2]})", box)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 0.5, 1e-15);
  // From inside, ODE reports the way out: z = 2 from z = 1/2 along d = (0, 0, 2) is t = 3/4.
  s = only(replay("ode", "polyhedron/ode.ray-box/*", poly(R"({"o":[1,0.5,0.5],"d":[0,0,2]})", box)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 0.75, 1e-15);
  EXPECT_EQ(only(replay("ode", "polyhedron/ode.ray-box/*", poly(R"({"o":[5,5,-1],"d":[0,0,1]})", box))).answer, "miss");
  // Not a box: not applicable.
  EXPECT_EQ(only(replay("ode", "polyhedron/ode.ray-box/*", poly(R"({"o":[0,0,-2],"d":[0,0,1]})", octahedron))).outcome,
            "invalid");
}

// ODE's ray–convex collider is right on rays along a face's normal and
// wrong off it: the mapping is checked where ODE is right (head on, scaled
// halfspaces, the geom off the origin), and what it does off the normal is
// stated as measured on Debian's 0.16.2, so that a fixed ODE shows here.
TEST(OdePlugin, ConvexHeadOnAndTheOffNormalFindingsOf0_16) {
  if (!have("ode")) GTEST_SKIP() << "libode-dev not installed";
  auto s = only(replay("ode", "polyhedron/ode.ray-convex/*", poly(R"({"o":[1,0.5,-1],"d":[0,0,2]})", box)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 0.5, 1e-15);
  EXPECT_EQ(only(replay("ode", "polyhedron/ode.ray-convex/*", poly(R"({"o":[5,5,-1],"d":[0,0,1]})", box))).answer, "miss");
  // Along a face's normal from outside the octahedron: (2,2,2) − t(1,1,1) meets
  // x + y + z = 1 at t = 5/3. The contact's depth says so (5/3·√3, over |d| = √3);
  // its position is left from a plane ODE rejected (t = 1/3), so t is read from depth.
  s = only(replay("ode", "polyhedron/ode.ray-convex/*", poly(R"({"o":[2,2,2],"d":[-1,-1,-1]})", octahedron)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 5.0 / 3, 1e-12);
  // Off the normal: the octahedron's face x + y − z ≤ 1 is met at z = −3/4, t = 5/16 from
  // (1/8, 1/8, −2) along (0, 0, 4); ODE 0.16.2 misses it.
  s = only(replay("ode", "polyhedron/ode.ray-convex/*", poly(R"({"o":[0.125,0.125,-2],"d":[0,0,4]})", octahedron)));
  EXPECT_EQ(s.outcome, "FALSE MISS");
  // From the centre along z the way out is t = 1/2 (d = 2); ODE answers the
  // distance to the faces' planes, 1/√3, over |d|: 1/(2√3).
  s = only(replay("ode", "polyhedron/ode.ray-convex/*", poly(R"({"o":[0,0,0],"d":[0,0,2]})", octahedron)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 1 / (2 * std::sqrt(3.0)), 1e-12);
}

// The box family through the C plugins' own box primitives (the box
// [0, 2] × [0, 1] × [0, 2] as min and max): head on, through an edge at 45°,
// from inside (ODE: the way out; Bullet: nothing, outside its stated
// contract), beside.
TEST(OdePlugin, BoxFamilyHeadOnThroughAnEdgeFromInsideAndBeside) {
  if (!have("ode") || !have("bullet")) GTEST_SKIP() << "libode-dev or libbullet-dev not installed";
  const std::string b = R"("min":[0,0,0],"max":[2,1,2]})";
  auto bx = [&](const char* plugin, const char* r, const std::string& ray) {
    return only(replay(plugin, r, R"({"kind":"box","ray":)" + ray + "," + b));
  };
  for (const auto& [plugin, r, eps] : {std::tuple{"ode", "box/ode.*", 1e-15}, std::tuple{"bullet", "box/bullet.*", 1e-6}}) {
    auto s = bx(plugin, r, R"({"o":[1,0.5,-1],"d":[0,0,2]})");
    EXPECT_EQ(s.answer, "hit") << r;
    EXPECT_NEAR(s.t, 0.5, eps) << r;
    s = bx(plugin, r, R"({"o":[-1,0.5,-1],"d":[2,0,2]})");
    EXPECT_EQ(s.answer, "hit") << r;
    EXPECT_NEAR(s.t, 0.5, eps) << r;
    EXPECT_EQ(bx(plugin, r, R"({"o":[5,5,-1],"d":[0,0,1]})").answer, "miss") << r;
  }
  const auto in = bx("ode", "box/ode.*", R"({"o":[1,0.5,0.5],"d":[0,0,2]})");
  EXPECT_NEAR(in.t, 0.75, 1e-15);
  EXPECT_EQ(bx("bullet", "box/bullet.*", R"({"o":[1,0.5,0.5],"d":[0,0,2]})").outcome, "outside contract");
}

TEST(BulletPlugin, BoxAndHullHandStatedCases) {
  if (!have("bullet")) GTEST_SKIP() << "libbullet-dev not installed";
  for (const char* r : {"polyhedron/bullet.raytest-box/*", "polyhedron/bullet.raytest-hull-margin0/*"}) {
    auto s = only(replay("bullet", r, poly(R"({"o":[1,0.5,-1],"d":[0,0,2]})", box)));
    EXPECT_EQ(s.answer, "hit") << r;
    EXPECT_NEAR(s.t, 0.5, 1e-6) << r;
    s = only(replay("bullet", r, poly(R"({"o":[-1,0.5,-1],"d":[2,0,2]})", box)));
    EXPECT_EQ(s.answer, "hit") << r;
    EXPECT_NEAR(s.t, 0.5, 1e-6) << r;
    EXPECT_EQ(only(replay("bullet", r, poly(R"({"o":[5,5,-1],"d":[0,0,1]})", box))).answer, "miss") << r;
    // From inside, Bullet's ray casts report nothing (graze counts a false miss).
    EXPECT_EQ(only(replay("bullet", r, poly(R"({"o":[1,0.5,0.5],"d":[0,0,2]})", box))).answer, "miss") << r;
  }
  // The octahedron without margin: t = 5/16 (see above), to Bullet's GJK tolerance.
  auto s = only(replay("bullet", "polyhedron/bullet.raytest-hull-margin0/*",
                       poly(R"({"o":[0.125,0.125,-2],"d":[0,0,4]})", octahedron)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 0.3125, 1e-5);
  // With the default margin the hull is inflated by about 0.04 along the
  // face's normal (1,1,−1)/√3: along z that is 0.04·√3 earlier, over |d| = 4.
  s = only(replay("bullet", "polyhedron/bullet.raytest-hull/*", poly(R"({"o":[0.125,0.125,-2],"d":[0,0,4]})", octahedron)));
  EXPECT_EQ(s.answer, "hit");
  EXPECT_NEAR(s.t, 0.3125 - 0.04 * std::sqrt(3.0) / 4, 2e-3);
}

}  // namespace

namespace {

TEST(OsgPlugin, MeshHeadOnMissSharedEdgeAndDirection) {
  if (!have("osg")) GTEST_SKIP() << "libopenscenegraph-dev not installed";
  // Head on with d = (0, 0, 4): the quad at z = 0 from z = −1 is t = 1/4, for
  // each routine (plain, KdTree, float calculations).
  auto s = answers(replay("osg", "mesh/osg.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  EXPECT_EQ(s.size(), 3u);
  for (const auto& a : s) {
    EXPECT_EQ(a.answer, "hit");
    EXPECT_NEAR(a.t, 0.25, 4 * 0x1p-26);
  }
  for (const auto& a : answers(replay("osg", "mesh/osg.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "miss");
  // Through the middle of the shared edge: a hit, the triangle one of the two.
  const auto edge = replay("osg", "mesh/osg.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}");
  for (const auto& a : edge["routines"]) {
    EXPECT_EQ(a["answer"], "hit") << a.dump();
    EXPECT_GE(a["triangles_hit"].size(), 1u);
  }
  // From behind the quad, looking away: a miss (t < 0 is not a hit).
  for (const auto& a : answers(replay("osg", "mesh/osg.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "miss");
}

// ---------------------------------------------------------------- three.js (a JavaScript worker)

const std::string js_dir = GRAZE_JS_PLUGIN_DIR;
// A JavaScript adapter's package installed (npm ci --prefix plugins/js), and Node.
bool have_js(const std::string& package) {
  return std::filesystem::exists(js_dir + "/node_modules/" + package) && std::system("node --version >/dev/null 2>&1") == 0;
}
nlohmann::json replay_worker(const std::string& file, const std::string& routines, const std::string& c) {
  return replay_with(js_dir + "/" + file, routines, c);
}
nlohmann::json replay_js(const std::string& routines, const std::string& c) { return replay_worker("three.mjs", routines, c); }

// Every module in plugins/js is a worker the audit starts (bootstrap.sh
// passes each *.mjs there as a plugin): it loads and lists routines, so a
// helper module kept beside them would end the audit (they live in lib/).
TEST(JsAdapters, EveryModuleInPluginsJsIsAWorkerThatLoads) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(js_dir)) {
    if (e.path().extension() != ".mjs") continue;
    ++n;
    const std::string cmd = std::string(GRAZE_BINARY) + " list --plugin " + e.path().string() + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    std::size_t k;
    while ((k = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, k);
    EXPECT_EQ(pclose(p), 0) << e.path() << ": " << out;
    EXPECT_NE(out.find(e.path().stem().string() + "."), std::string::npos) << e.path() << " lists no routine of its own";
    // and the report sets it among the libraries graze ships, not the user's routines
    EXPECT_TRUE(graze::is_shipped_library(e.path().stem().string())) << e.path();
  }
  EXPECT_GE(n, 7);
}

// three.js r185 and r188: head on, beside, through the shared edge, a
// direction that is not unit. JavaScript numbers are doubles and these
// cases are exact in double: t is exact.
TEST(ThreePlugin, MeshHeadOnMissSharedEdgeAndDirection) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  const auto both = answers(replay_js("mesh/three.intersect-triangle-r*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + quad + "}"));
  ASSERT_EQ(both.size(), 2u);
  for (const auto& s : both) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_EQ(s.t, 1.0);
  }
  for (const auto& s : answers(replay_js("mesh/three.intersect-triangle-r*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(s.answer, "miss");
  for (const auto& s : answers(replay_js("mesh/three.intersect-triangle-r*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}"))) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_EQ(s.t, 1.0);
  }
  for (const auto& s : answers(replay_js("mesh/three.intersect-triangle-r*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}")))
    EXPECT_EQ(s.t, 0.25);
}

// Back-face culling, both versions, the triangle loop and Raycaster on a
// FrontSide material: the quad's normal is +z, so a ray going down meets
// its front (a hit at t = 1, judged) and a ray going up its back (three
// misses it; a first hit on a back face is outside the cullBack contract,
// not judged). Through the shared edge from the front: a hit.
TEST(ThreePlugin, BackfaceCullingHitsTheFrontAndIsNotJudgedOnTheBack) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  const std::string culling = "mesh/three.intersect-triangle-cull-*,mesh/three.raycaster-front-*";
  const auto front = answers(replay_js(culling, R"({"kind":"mesh","ray":{"o":[0.25,0.25,1],"d":[0,0,-1]},)" + quad + "}"));
  ASSERT_EQ(front.size(), 4u);
  for (const auto& s : front) {
    EXPECT_EQ(s.answer, "hit");
    EXPECT_EQ(s.t, 1.0);
    EXPECT_EQ(s.outcome, "ok");
  }
  for (const auto& s : answers(replay_js(culling, R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + quad + "}"))) {
    EXPECT_EQ(s.answer, "miss");
    EXPECT_EQ(s.outcome, "outside contract");
  }
  for (const auto& s : answers(replay_js(culling, R"({"kind":"mesh","ray":{"o":[0.5,0.5,1],"d":[0,0,-1]},)" + quad + "}")))
    EXPECT_EQ(s.answer, "hit");
  const std::string tri = R"("vertices":[[0,0,0],[1,0,0],[0,1,0]])";
  for (const auto& s : answers(replay_js("polygon/three.intersect-triangle-cull-*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,1],"d":[0,0,-2]},)" + tri + "}")))
    EXPECT_EQ(s.t, 0.5);
  for (const auto& s : answers(replay_js("polygon/three.intersect-triangle-cull-*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + tri + "}")))
    EXPECT_EQ(s.outcome, "outside contract");
}

// The sphere test asks for a unit direction: the adapter normalises d and
// gives t along d; from inside, three answers the exit.
TEST(ThreePlugin, SphereDirectionFromInsideAndMiss) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  for (const auto& s : answers(replay_js("sphere/three.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,2]},"center":[0,0,0],"radius":1})")))
    EXPECT_EQ(s.t, 2.0);
  for (const auto& s : answers(replay_js("sphere/three.*", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":1})")))
    EXPECT_EQ(s.t, 1.0);
  for (const auto& s : answers(replay_js("sphere/three.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})")))
    EXPECT_EQ(s.answer, "miss");
}

// Raycaster.intersectObject on a Mesh (Float32 positions, both versions):
// head on with a direction that is not unit (t = distance / |d|), beside
// the quad (its bounding-sphere and bounding-box pre-tests say no), and
// through the shared edge (a hit, the nearest triangle first).
TEST(ThreePlugin, RaycasterOnAMeshHeadOnBesideAndSharedEdge) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto s = answers(replay_js("mesh/three.raycaster-r*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  ASSERT_EQ(s.size(), 2u);  // r185 and r188
  for (const auto& a : s) EXPECT_EQ(a.t, 0.25);
  for (const auto& a : answers(replay_js("mesh/three.raycaster-r*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "miss");
  for (const auto& a : answers(replay_js("mesh/three.raycaster-r*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}"))) {
    EXPECT_EQ(a.answer, "hit");
    EXPECT_EQ(a.t, 1.0);
  }
}

// The box test, both versions: head on with a direction that is not unit (t
// along d), exactly through an edge (a touch, which it must report), from
// inside (the exit: a first-surface ray cast), a zero direction component
// with the origin beside the box (a miss), and beside it.
TEST(ThreePlugin, BoxHeadOnThroughAnEdgeFromInsideAndMiss) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  const std::string b = R"("min":[0,0,0],"max":[1,1,1]})";
  auto each = [&](const std::string& ray) { return answers(replay_js("box/three.*", R"({"kind":"box","ray":)" + ray + "," + b)); };
  auto s = each(R"({"o":[-1,0.5,0.5],"d":[4,0,0]})");
  ASSERT_EQ(s.size(), 2u);  // r185 and r188
  for (const auto& a : s) EXPECT_EQ(a.t, 0.25);
  for (const auto& a : each(R"({"o":[-1,0,0.5],"d":[1,0,0]})")) {  // along the edge y = 0, z = 1/2: the face's plane
    EXPECT_EQ(a.answer, "hit");
    EXPECT_EQ(a.t, 1.0);
  }
  for (const auto& a : each(R"({"o":[-1,-1,0.5],"d":[1,1,0]})")) {  // through the edge x = y = 0 exactly: a touch
    EXPECT_EQ(a.answer, "hit");
    EXPECT_EQ(a.t, 1.0);
  }
  for (const auto& a : each(R"({"o":[0.5,0.5,0.5],"d":[0,0,2]})")) EXPECT_EQ(a.t, 0.25);  // from inside: the exit
  for (const auto& a : each(R"({"o":[2,0.5,0.5],"d":[0,1,0]})")) EXPECT_EQ(a.answer, "miss");
  for (const auto& a : each(R"({"o":[-1,2,0.5],"d":[1,0,0]})")) EXPECT_EQ(a.answer, "miss");
}

// The plane test: t along d for a plane not of unit normal, a miss behind
// the origin, and a ray parallel to the plane beside it (a miss).
TEST(ThreePlugin, PlaneDirectionBehindAndParallel) {
  if (!have_js("three")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto s = answers(replay_js("plane/three.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[0,0,4]},"plane":[0,0,2,0]})"));
  ASSERT_EQ(s.size(), 2u);
  for (const auto& a : s) EXPECT_EQ(a.t, 0.25);
  for (const auto& a : answers(replay_js("plane/three.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[0,0,-1]},"plane":[0,0,1,0]})")))
    EXPECT_EQ(a.answer, "miss");
  for (const auto& a : answers(replay_js("plane/three.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[1,0,0]},"plane":[0,0,1,0]})")))
    EXPECT_EQ(a.answer, "miss");
}

// ---------------------------------------------------------------- PlayCanvas and cannon-es (JavaScript workers)

const std::string unit_box = R"("min":[0,0,0],"max":[1,1,1]})";
std::string box_case(const std::string& ray) { return R"({"kind":"box","ray":)" + ray + "," + unit_box; }

// PlayCanvas's shapes: t along d (the sphere's direction normalised by the
// adapter), from inside the exit, a miss beside; the box through an edge
// (a touch) and from inside; the plane parallel (a miss, even in it); the
// triangle's epsilon stated: t <= 1e-6 is a miss.
TEST(PlayCanvasPlugin, SphereBoxPlaneAndTriangleHandStated) {
  if (!have_js("playcanvas")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto pc = [](const std::string& routines, const std::string& c) { return answers(replay_worker("playcanvas.mjs", routines, c)); };
  auto s = pc("sphere/playcanvas.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,2]},"center":[0,0,0],"radius":1})");
  EXPECT_EQ(s[0].t, 2.0);
  EXPECT_EQ(pc("sphere/playcanvas.*", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,4]},"center":[0,0,0],"radius":1})")[0].t, 0.25);
  EXPECT_EQ(pc("sphere/playcanvas.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})")[0].answer, "miss");
  EXPECT_EQ(pc("box/playcanvas.*", box_case(R"({"o":[-1,0.5,0.5],"d":[4,0,0]})"))[0].t, 0.25);
  s = pc("box/playcanvas.*", box_case(R"({"o":[-1,-1,0.5],"d":[1,1,0]})"));  // through the edge x = y = 0: a touch
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_EQ(s[0].t, 1.0);
  EXPECT_EQ(pc("box/playcanvas.*", box_case(R"({"o":[0.5,0.5,0.5],"d":[0,0,2]})"))[0].t, 0.25);  // the exit
  EXPECT_EQ(pc("box/playcanvas.*", box_case(R"({"o":[2,0.5,0.5],"d":[0,1,0]})"))[0].answer, "miss");
  EXPECT_EQ(pc("plane/playcanvas.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[0,0,4]},"plane":[0,0,2,0]})")[0].t, 0.25);
  EXPECT_EQ(pc("plane/playcanvas.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[1,0,0]},"plane":[0,0,1,0]})")[0].answer, "miss");
  const std::string tri = R"("vertices":[[0,0,0],[1,0,0],[0,1,0]])";
  EXPECT_EQ(pc("polygon/playcanvas.*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + tri + "}")[0].t, 0.25);
  EXPECT_EQ(pc("polygon/playcanvas.*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,"-0x1p-21"],"d":[0,0,1]},)" + tri + "}")[0].outcome,
            "FALSE MISS");  // t = 2^-21 < 1e-6
  s = pc("mesh/playcanvas.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}");
  EXPECT_EQ(s[0].answer, "hit");  // through the shared edge
  EXPECT_EQ(s[0].t, 1.0);
}

// cannon-es: a segment cast, t = distance / |d| — head on with a direction
// that is not unit, a miss beside, from inside (the exit), the box head on
// and from inside, the mesh head on, beside and through the shared edge.
// PlayCanvas's OrientedBox (a Float32 world matrix: a translation here)
// away from the origin, these cases exact in float: head on with a
// direction that is not unit, from inside (the exit), beside.
TEST(PlayCanvasPlugin, OrientedBoxHeadOnFromInsideAndBeside) {
  if (!have_js("playcanvas")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto pc = [](const std::string& ray) {
    return answers(replay_worker("playcanvas.mjs", "box/playcanvas.oriented-box/*",
                                 R"({"kind":"box","ray":)" + ray + R"(,"min":[10,0,0],"max":[12,2,2]})"))[0];
  };
  EXPECT_EQ(pc(R"({"o":[9,1,1],"d":[2,0,0]})").t, 0.5);
  EXPECT_EQ(pc(R"({"o":[11,1,1],"d":[0,4,0]})").t, 0.25);
  EXPECT_EQ(pc(R"({"o":[9,5,1],"d":[1,0,0]})").answer, "miss");
}

TEST(CannonPlugin, SphereBoxAndTrimeshHandStated) {
  if (!have_js("cannon-es")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto cn = [](const std::string& routines, const std::string& c) { return answers(replay_worker("cannon.mjs", routines, c)); };
  EXPECT_EQ(cn("sphere/cannon.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,2]},"center":[0,0,0],"radius":1})")[0].t, 2.0);
  EXPECT_EQ(cn("sphere/cannon.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})")[0].answer, "miss");
  EXPECT_EQ(cn("box/cannon.*", box_case(R"({"o":[-1,0.5,0.5],"d":[4,0,0]})"))[0].t, 0.25);
  EXPECT_EQ(cn("box/cannon.*", box_case(R"({"o":[2,0.5,0.5],"d":[0,1,0]})"))[0].answer, "miss");
  auto s = cn("mesh/cannon.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}");
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_EQ(s[0].t, 0.25);
  EXPECT_EQ(cn("mesh/cannon.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")[0].answer, "miss");
  EXPECT_EQ(cn("mesh/cannon.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}")[0].answer, "hit");
}

// ---------------------------------------------------------------- Babylon.js, three-mesh-bvh, Rapier (JavaScript workers)

// Babylon's triangle test: head on, a direction that is not unit (t along
// d), beside the quad; through the shared edge a hit; and its epsilon
// stated: a ray 0.0005 beyond an edge (within 0.001 of the barycentric
// range) is a hit, 0.01 beyond is a miss.
TEST(BabylonPlugin, TriangleHeadOnDirectionEdgeAndItsEpsilon) {
  if (!have_js("@babylonjs/core")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto s = answers(replay_worker("babylon.mjs", "mesh/babylon.intersects*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_EQ(s[0].t, 0.25);
  EXPECT_EQ(answers(replay_worker("babylon.mjs", "mesh/babylon.intersects*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}"))[0].answer, "miss");
  EXPECT_EQ(answers(replay_worker("babylon.mjs", "mesh/babylon.intersects*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}"))[0].answer, "hit");
  const std::string tri = R"("vertices":[[0,0,0],[1,0,0],[0,1,0]])";
  EXPECT_EQ(answers(replay_worker("babylon.mjs", "polygon/babylon.*", R"({"kind":"polygon","ray":{"o":[-0.0005,0.5,-1],"d":[0,0,1]},)" + tri + "}"))[0].outcome,
            "FALSE HIT");
  EXPECT_EQ(answers(replay_worker("babylon.mjs", "polygon/babylon.*", R"({"kind":"polygon","ray":{"o":[-0.01,0.5,-1],"d":[0,0,1]},)" + tri + "}"))[0].answer,
            "miss");
}

// Babylon's plane: t along d for a plane not of unit normal; and its
// parallel threshold stated: |n.d| = 1e-7 (a plane crossed at t = 1e7) is
// a miss.
// Scene.pickWithRay on a Mesh (Float32 positions; these cases exact in
// float): head on with a direction that is not unit (t = distance / |d|),
// through the shared edge (a hit, one triangle), beside (its bounding
// pre-tests say no), from behind (Babylon's picking culls no face).
TEST(BabylonPlugin, PickHeadOnSharedEdgeBesideAndFromBehind) {
  if (!have_js("@babylonjs/core")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto bb = [](const std::string& c) { return answers(replay_worker("babylon.mjs", "mesh/babylon.pick*", c))[0]; };
  EXPECT_EQ(bb(R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}").t, 0.25);
  EXPECT_EQ(bb(R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}").t, 1.0);
  EXPECT_EQ(bb(R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}").answer, "miss");
  EXPECT_EQ(bb(R"({"kind":"mesh","ray":{"o":[0.75,0.25,2],"d":[0,0,-1]},)" + quad + "}").t, 2.0);
}

TEST(BabylonPlugin, PlaneDirectionAndItsParallelThreshold) {
  if (!have_js("@babylonjs/core")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto s = answers(replay_worker("babylon.mjs", "plane/babylon.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[0,0,4]},"plane":[0,0,2,0]})"));
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_EQ(s[0].t, 0.25);
  s = answers(replay_worker("babylon.mjs", "plane/babylon.*", R"({"kind":"plane","ray":{"o":[0,0,-1],"d":[1,0,"0x1.ad7f29abcaf48p-24"]},"plane":[0,0,1,0]})"));
  EXPECT_EQ(s[0].outcome, "FALSE MISS");
}

// three-mesh-bvh: head on with a direction that is not unit (its distance
// over |d|), beside, through the shared edge; both calls.
TEST(ThreeMeshBvhPlugin, HeadOnDirectionMissAndSharedEdge) {
  if (!have_js("three-mesh-bvh")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto s = answers(replay_worker("three-mesh-bvh.mjs", "mesh/three-mesh-bvh.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  ASSERT_EQ(s.size(), 2u);
  for (const auto& a : s) {
    EXPECT_EQ(a.answer, "hit");
    EXPECT_EQ(a.t, 0.25);
  }
  for (const auto& a : answers(replay_worker("three-mesh-bvh.mjs", "mesh/three-mesh-bvh.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "miss");
  for (const auto& a : answers(replay_worker("three-mesh-bvh.mjs", "mesh/three-mesh-bvh.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "hit");
}

// Rapier (f32): the ball head on with d = 8 (t = 1/2), from inside the exit
// (hollow), a miss; the trimesh head on; and a seam it cracks on, stated as
// measured on 0.21.0 (mesh/seams:1:8331, both triangles missed; the
// watertight test in f32 hits at t = 1/2), so that a fixed Rapier shows here.
// The cube 10 <= x <= 12, 0 <= y, z <= 2 as halfspaces: away from the origin.
const std::string far_cube =
    R"("halfspaces":[[1,0,0,-12],[-1,0,0,10],[0,1,0,-2],[0,-1,0,0],[0,0,1,-2],[0,0,-1,0]]})";

// Away from the origin, as every generator's objects are: a regression test
// for the adapter's first cannon bodies, positioned after construction,
// whose AABB (computed by the constructor) stayed at the origin, so that
// the broadphase dropped rays that hit them. Head on, and from inside the
// convex body (its exit: a first-surface ray cast).
TEST(CannonPlugin, BodiesAwayFromTheOriginAreHit) {
  if (!have_js("cannon-es")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto cn = [](const std::string& routines, const std::string& c) { return answers(replay_worker("cannon.mjs", routines, c)); };
  // (cannon's sphere t carries its own rounding here: within an ulp or two of 4)
  EXPECT_NEAR(cn("sphere/cannon.*", R"({"kind":"sphere","ray":{"o":[10,0,-5],"d":[0,0,1]},"center":[10,0,0],"radius":1})")[0].t, 4.0, 1e-14);
  EXPECT_EQ(cn("box/cannon.*", R"({"kind":"box","ray":{"o":[9,1,1],"d":[1,0,0]},"min":[10,0,0],"max":[12,2,2]})")[0].t, 1.0);
  EXPECT_EQ(cn("polyhedron/cannon.*", R"({"kind":"polyhedron","ray":{"o":[11,1,-3],"d":[0,0,2]},)" + far_cube)[0].t, 1.5);
  EXPECT_EQ(cn("polyhedron/cannon.*", R"({"kind":"polyhedron","ray":{"o":[11,1,1],"d":[0,0,4]},)" + far_cube)[0].t, 0.25);
  EXPECT_EQ(cn("polyhedron/cannon.*", R"({"kind":"polyhedron","ray":{"o":[11,5,-3],"d":[0,0,1]},)" + far_cube)[0].answer, "miss");
}

// Rapier's Cuboid and ConvexPolyhedron (f32; these cases exact in float):
// head on with a direction that is not unit, from inside (hollow: the
// exit), beside; an unbounded polyhedron has no hull: not applicable.
TEST(RapierPlugin, CuboidAndConvexHeadOnFromInsideAndBeside) {
  if (!have_js("@dimforge/rapier3d-compat")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto rp = [](const std::string& routines, const std::string& c) { return answers(replay_worker("rapier.mjs", routines, c)); };
  EXPECT_EQ(rp("box/rapier.*", R"({"kind":"box","ray":{"o":[9,1,1],"d":[2,0,0]},"min":[10,0,0],"max":[12,2,2]})")[0].t, 0.5);
  EXPECT_EQ(rp("box/rapier.*", R"({"kind":"box","ray":{"o":[11,1,1],"d":[0,1,0]},"min":[10,0,0],"max":[12,2,2]})")[0].t, 1.0);
  EXPECT_EQ(rp("box/rapier.*", R"({"kind":"box","ray":{"o":[9,5,1],"d":[1,0,0]},"min":[10,0,0],"max":[12,2,2]})")[0].answer, "miss");
  EXPECT_EQ(rp("polyhedron/rapier.*", R"({"kind":"polyhedron","ray":{"o":[11,1,-3],"d":[0,0,2]},)" + far_cube)[0].t, 1.5);
  EXPECT_EQ(rp("polyhedron/rapier.*", R"({"kind":"polyhedron","ray":{"o":[11,1,1],"d":[0,0,1]},)" + far_cube)[0].t, 1.0);
  EXPECT_EQ(rp("polyhedron/rapier.*", R"({"kind":"polyhedron","ray":{"o":[11,5,-3],"d":[0,0,1]},)" + far_cube)[0].answer, "miss");
  EXPECT_EQ(rp("polyhedron/rapier.*", R"({"kind":"polyhedron","ray":{"o":[0,0,-3],"d":[0,0,1]},"halfspaces":[[0,0,1,0]]})")[0].answer,
            "not applicable");
}

// A finding of parry (rapier 0.21): from inside a hollow ConvexPolyhedron
// (its GJK path, which shifts the origin outside and casts back), the time
// of impact is about the distance to the exit, not a time along a direction
// that is not unit: |d| = 4, exit 1 away, t = 0.25 exactly; parry answers
// 1.00075 (0x1.003128p+0). The Cuboid's own path answers the same case right.
TEST(RapierPlugin, AHollowConvexFromInsideAnswersADistanceNotAT) {
  if (!have_js("@dimforge/rapier3d-compat")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto rp = [](const std::string& routines, const std::string& c) { return answers(replay_worker("rapier.mjs", routines, c)); };
  const double t = rp("polyhedron/rapier.*", R"({"kind":"polyhedron","ray":{"o":[11,1,1],"d":[0,0,4]},)" + far_cube)[0].t;
  EXPECT_NEAR(t, 1.0, 0.01);
  EXPECT_EQ(rp("box/rapier.*", R"({"kind":"box","ray":{"o":[11,1,1],"d":[0,0,4]},"min":[10,0,0],"max":[12,2,2]})")[0].t, 0.25);
}

// manifold-3d's rayCast on a closed tetrahedron (f32; these cases exact in
// float): head on with a direction that is not unit, from inside (the
// slanted face at z = 0.5: t = 0.25), beside,
// through the shared edge of the two faces below and in front (one reported);
// an open quad is not a manifold: not applicable.
TEST(ManifoldPlugin, TetrahedronHeadOnFromInsideBesideSharedEdgeAndAnOpenQuad) {
  if (!have_js("manifold-3d")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  const std::string tet = R"("vertices":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]],"triangles":[[0,1,3],[0,2,1],[0,3,2],[1,2,3]]})";
  auto mf = [](const std::string& c) { return replay_worker("manifold.mjs", "mesh/manifold.*", c)["routines"][0]; };
  auto a = mf(R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + tet);
  EXPECT_EQ(a["t"], "0x1p-2");
  EXPECT_EQ(a["triangle"], 1);
  EXPECT_EQ(mf(R"({"kind":"mesh","ray":{"o":[0.25,0.25,0.25],"d":[0,0,1]},)" + tet)["t"], "0x1p-2");
  EXPECT_EQ(mf(R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + tet)["answer"], "miss");
  a = mf(R"({"kind":"mesh","ray":{"o":[0.5,-1,-1],"d":[0,1,1]},)" + tet);
  EXPECT_EQ(a["t"], "0x1p+0");
  EXPECT_EQ(a["triangles_hit"].size(), 2u);  // the edge once (one of faces 0, 1), and the slanted face on the way out
  EXPECT_EQ(mf(R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + quad + "}")["answer"], "not applicable");
}

TEST(RapierPlugin, BallTrimeshAndACrackOf0_21) {
  if (!have_js("@dimforge/rapier3d-compat")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto s = answers(replay_worker("rapier.mjs", "sphere/rapier.*", R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,8]},"center":[0,0,0],"radius":1})"));
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_EQ(s[0].t, 0.5);
  s = answers(replay_worker("rapier.mjs", "sphere/rapier.*", R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[0,0,1]},"center":[0,0,0],"radius":1})"));
  EXPECT_EQ(s[0].t, 1.0);
  EXPECT_EQ(answers(replay_worker("rapier.mjs", "sphere/rapier.*", R"({"kind":"sphere","ray":{"o":[0,3,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"))[0].answer,
            "miss");
  s = answers(replay_worker("rapier.mjs", "mesh/rapier.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  EXPECT_EQ(s[0].answer, "hit");
  EXPECT_EQ(s[0].t, 0.25);
  const auto crack = replay_with(js_dir + "/rapier.mjs", "mesh/rapier.*", "mesh/seams:1:8331");
  EXPECT_EQ(crack["routines"][0]["outcome"], "CRACK");
}

}  // namespace

namespace {

// GEOS: prepared contains is the interior (a point on an edge is outside,
// and judged so), prepared covers the closure (inside), relate reports the
// boundary — at an edge and at a vertex; a point in a hole is outside.
TEST(GeosPlugin, ContainsIsOpenCoversIsClosedAndRelateReportsTheBoundary) {
  if (!have("geos")) GTEST_SKIP() << "libgeos-dev not installed";
  const std::string square = R"("polygon":[[0,0],[4,0],[4,4],[0,4]])";
  auto at = [&](const std::string& routine, const std::string& p, const std::string& holes = "") {
    const auto a = answers(replay("geos", "point-in-polygon/geos." + routine + "/f64",
                                  R"({"kind":"point-in-polygon","point":)" + p + "," + square + holes + "}"));
    EXPECT_EQ(a.size(), 1u);
    return a.empty() ? Seen{} : a[0];
  };
  for (const char* p : {"[4,1]", "[4,4]"}) {
    EXPECT_EQ(at("prepared-contains", p).answer, "outside") << p;
    EXPECT_EQ(at("prepared-covers", p).answer, "inside") << p;
    EXPECT_EQ(at("relate", p).answer, "boundary") << p;
    for (const char* r : {"prepared-contains", "prepared-covers", "relate"}) EXPECT_EQ(at(r, p).outcome, "ok") << r << " " << p;
  }
  for (const char* r : {"prepared-contains", "prepared-covers", "relate"}) {
    EXPECT_EQ(at(r, "[1,1]").answer, "inside") << r;
    EXPECT_EQ(at(r, "[5,1]").answer, "outside") << r;
    EXPECT_EQ(at(r, "[2,2]", R"(,"holes":[[[1,1],[3,1],[3,3],[1,3]]])").answer, "outside") << r;
  }
}

// The npm point-in-polygon tests through the JavaScript worker: inside,
// outside, a hole (the adapters' parity over rings), and each library's
// boundary as it declares it (turf closed by default, open with
// ignoreBoundary; robust-point-in-polygon reports it).
nlohmann::json replay_pip(const std::string& file, const std::string& routines, const std::string& point, const std::string& more = "") {
  return replay_worker(file, routines,
                       R"({"kind":"point-in-polygon","point":)" + point + R"(,"polygon":[[0,0],[4,0],[4,4],[0,4]])" + more + "}");
}
const std::string hole = R"(,"holes":[[[1,1],[3,1],[3,3],[1,3]]])";

TEST(JsPointInPolygon, InsideOutsideAndAHoleForEveryPackage) {
  if (!have_js("point-in-polygon")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  for (const char* f : {"pip.mjs", "d3-polygon.mjs", "turf.mjs", "robust-pip.mjs"}) {
    for (const auto& s : answers(replay_pip(f, "point-in-polygon/*.*", "[0.5,0.5]"))) EXPECT_EQ(s.answer, "inside") << f;
    for (const auto& s : answers(replay_pip(f, "point-in-polygon/*.*", "[5,1]"))) EXPECT_EQ(s.answer, "outside") << f;
    for (const auto& s : answers(replay_pip(f, "point-in-polygon/*.*", "[2,2]", hole))) EXPECT_EQ(s.answer, "outside") << f;
    for (const auto& s : answers(replay_pip(f, "point-in-polygon/*.*", "[0.5,2]", hole))) EXPECT_EQ(s.answer, "inside") << f;
  }
}

TEST(JsPointInPolygon, TurfIsClosedByDefaultAndOpenIgnoringTheBoundary) {
  if (!have_js("@turf/boolean-point-in-polygon")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  const auto closed = answers(replay_pip("turf.mjs", "point-in-polygon/turf.boolean-point-in-polygon/f64", "[4,1]"));
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].answer, "inside");
  EXPECT_EQ(closed[0].outcome, "ok");
  const auto open = answers(replay_pip("turf.mjs", "point-in-polygon/turf.boolean-point-in-polygon-ignore-boundary/f64", "[4,1]"));
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0].answer, "outside");
  EXPECT_EQ(open[0].outcome, "ok");
}

// pnpoly's packages promise nothing on the boundary: an edge point is not judged.
TEST(JsPointInPolygon, PnpolyPackagesAreNotJudgedOnTheBoundary) {
  if (!have_js("point-in-polygon")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  for (const char* f : {"pip.mjs", "d3-polygon.mjs"})
    for (const auto& s : answers(replay_pip(f, "point-in-polygon/*.*", "[4,1]"))) EXPECT_EQ(s.outcome, "boundary") << f;
}

// robust-point-in-polygon reports an edge point as boundary, but answers
// some vertices outside: its issue #2 (open since 2016), here on the
// triangle (0,0), (4,1), (1,3), whose first and last vertices it puts
// outside. graze judges that a missed boundary; the middle vertex is right.
TEST(JsPointInPolygon, RobustPipMissesTheBoundaryAtSomeVertices) {
  if (!have_js("robust-point-in-polygon")) GTEST_SKIP() << "plugins/js not installed (npm ci --prefix plugins/js)";
  auto at = [](const std::string& p) {
    const auto a = answers(replay_worker("robust-pip.mjs", "point-in-polygon/robust-pip.classify/f64",
                                         R"({"kind":"point-in-polygon","point":)" + p + R"(,"polygon":[[0,0],[4,1],[1,3]]})"));
    EXPECT_EQ(a.size(), 1u);
    return a.empty() ? Seen{} : a[0];
  };
  EXPECT_EQ(at("[2,0.5]").answer, "boundary");
  EXPECT_EQ(at("[4,1]").answer, "boundary");
  for (const char* v : {"[0,0]", "[1,3]"}) {
    EXPECT_EQ(at(v).answer, "outside") << v;
    EXPECT_EQ(at(v).outcome, "MISSED BOUNDARY") << v;
  }
}

}  // namespace

namespace {

// VTK's locators, every tolerance: head on with a direction that is not
// unit (t along d as given), beside, from behind, and from inside a closed
// tetrahedron (the exit face, t > 0); through the shared edge with a
// tolerance above 0 (a hit on one of the two triangles; at 0 VTK's triangle
// test may miss both, the finding the flagship measures).
TEST(VtkPlugin, MeshHeadOnMissBehindInsideAndSharedEdge) {
  if (!have("vtk")) GTEST_SKIP() << "libvtk9-dev not installed";
  auto s = answers(replay("vtk", "mesh/vtk.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  EXPECT_EQ(s.size(), 26u);  // the 20 first-hit routines, obbtree-all and its 5 tree tolerances
  for (const auto& a : s) {
    EXPECT_EQ(a.answer, "hit");
    EXPECT_NEAR(a.t, 0.25, 0x1p-48);
  }
  for (const auto& a : answers(replay("vtk", "mesh/vtk.*", R"({"kind":"mesh","ray":{"o":[2,2,-1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "miss");
  for (const auto& a : answers(replay("vtk", "mesh/vtk.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,1],"d":[0,0,1]},)" + quad + "}")))
    EXPECT_EQ(a.answer, "miss");
  const std::string tetra = R"("vertices":[[0,0,0],[4,0,0],[0,4,0],[0,0,4]],"triangles":[[0,2,1],[0,1,3],[0,3,2],[1,2,3]])";
  for (const auto& a : answers(replay("vtk", "mesh/vtk.*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,0.5],"d":[0,0,-1]},)" + tetra + "}"))) {
    EXPECT_EQ(a.answer, "hit");
    EXPECT_NEAR(a.t, 0.5, 0x1p-48);
  }
  const auto edge = replay("vtk", "mesh/vtk.*-tol-1e-*", R"({"kind":"mesh","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},)" + quad + "}");
  ASSERT_EQ(edge["routines"].size(), 20u);
  for (const auto& a : edge["routines"]) EXPECT_EQ(a["answer"], "hit") << a.dump();
}

// vtkOBBTree's every-hit query at its own Tolerance (SetTolerance, a
// fraction of the model's size, the unit quad's diagonal √2 here): a ray
// 1e-6 beside the quad's edge x = 1 is a hit from the tree tolerance 1e-6
// up (1.4e-6 of distance), and a miss below.
TEST(VtkPlugin, TheOBBTreesOwnToleranceReachesPastTheEdge) {
  if (!have("vtk")) GTEST_SKIP() << "libvtk9-dev not installed";
  const auto s = replay("vtk", "mesh/vtk.obbtree-all-tol-*",
                        R"({"kind":"mesh","ray":{"o":[1.000001,0.5,-1],"d":[0,0,1]},)" + quad + "}");
  ASSERT_EQ(s["routines"].size(), 5u);
  for (const auto& a : s["routines"]) {
    const std::string r = a["routine"];
    const bool reaches = r.find("tol-1e-6") != std::string::npos || r.find("tol-1e-3") != std::string::npos;
    EXPECT_EQ(a["answer"], reaches ? "hit" : "miss") << r;
  }
}

}  // namespace

namespace {

// Open3D 0.16 as Debian 12 builds it: RaycastingScene::CastRays finds no
// hit, even head on at a quad (likely: its rays' mask is 0 and Debian's Embree
// honours ray masks). The adapter's mapping cannot be checked while the
// library answers nothing; this states what it answers, so that a fixed
// package is noticed (and the mapping's tests then written).
TEST(Open3dPlugin, DebiansRaycastingSceneFindsNoHitEvenHeadOn) {
  if (!have("open3d")) GTEST_SKIP() << "libopen3d-dev not installed";
  const auto s = answers(replay("open3d", "mesh/open3d.*", R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + quad + "}"));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].answer, "miss");
  EXPECT_EQ(s[0].outcome, "FALSE MISS");
}

}  // namespace

namespace {

// VTK's single primitives, head on with d = (0, 0, 4) (t along d as given)
// and beside; a point in the square and in its hole.
TEST(VtkPlugin, SinglePrimitivesHeadOnBesideAndAHole) {
  if (!have("vtk")) GTEST_SKIP() << "libvtk9-dev not installed";
  auto one = [](const std::string& routines, const std::string& c) {
    const auto a = answers(replay("vtk", routines, c));
    EXPECT_EQ(a.size(), routines.find('*') == std::string::npos ? 1u : 2u) << c;
    return a;
  };
  const std::string tri = R"("vertices":[[0,0,0],[1,0,0],[0,1,0]])";
  for (const auto& a : one("polygon/vtk.*", R"({"kind":"polygon","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},)" + tri + "}")) {
    EXPECT_EQ(a.answer, "hit");
    EXPECT_NEAR(a.t, 0.25, 0x1p-50);
  }
  for (const auto& a : one("polygon/vtk.*", R"({"kind":"polygon","ray":{"o":[0.75,0.75,-1],"d":[0,0,4]},)" + tri + "}"))
    EXPECT_EQ(a.answer, "miss");
  const auto p = one("plane/vtk.plane/f64", R"({"kind":"plane","ray":{"o":[0.25,0.25,-1],"d":[0,0,4]},"plane":[0,0,2,-1]})");
  EXPECT_EQ(p[0].answer, "hit");
  EXPECT_NEAR(p[0].t, 0.375, 0x1p-50);
  const auto b = one("box/vtk.intersect-box/f64", R"({"kind":"box","ray":{"o":[0.5,0.5,-1],"d":[0,0,4]},"min":[0,0,0],"max":[1,1,1]})");
  EXPECT_EQ(b[0].answer, "hit");
  EXPECT_NEAR(b[0].t, 0.25, 0x1p-50);
  EXPECT_EQ(one("box/vtk.intersect-box/f64", R"({"kind":"box","ray":{"o":[2,2,-1],"d":[0,0,1]},"min":[0,0,0],"max":[1,1,1]})")[0].answer,
            "miss");
  const std::string square = R"("polygon":[[0,0],[4,0],[4,4],[0,4]],"holes":[[[2,2],[3,2],[3,3],[2,3]]])";
  EXPECT_EQ(one("point-in-polygon/vtk.point-in-polygon/f64", R"({"kind":"point-in-polygon","point":[1,1],)" + square + "}")[0].answer,
            "inside");
  EXPECT_EQ(one("point-in-polygon/vtk.point-in-polygon/f64", R"({"kind":"point-in-polygon","point":[2.5,2.5],)" + square + "}")[0].answer,
            "outside");
}

}  // namespace
