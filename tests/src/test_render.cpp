// graze render: the images it writes, the figures it reports, its errors on
// bad scene files, and the report's error images (as untrusted input).
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/src/test_util.hpp"

namespace {

using graze::test::graze_command;
using graze::test::head;
using graze::test::png_size;
using graze::test::TempDir;
using graze::test::read_json;
using nlohmann::json;


// The far sphere: the textbook kit in f32 misclassifies a ring at the
// silhouette (the discriminant's cancellation at L/r = 2^10), the robust
// kit nothing; every pixel is counted once per routine.
TEST(Render, TheFarSphereSeparatesTheTextbookFromTheRobustKit) {
  TempDir d;
  const auto r = graze_command("render builtin:far-sphere --png " + d / "img" +
                               " --routines scene/naive/f32,scene/robust/f32 --threads 2 --json " + d / "img/s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = read_json(d / "img/s.json");
  EXPECT_EQ(s["schema"], "graze.render/1");
  ASSERT_EQ(s["routines"].size(), 2u);
  for (const auto& x : s["routines"]) {
    long total = 0;
    for (const auto& [k, v] : x["pixels"].items()) total += v.get<long>();
    EXPECT_EQ(total, 256 * 192) << x["routine"];
  }
  EXPECT_GT(s["routines"][0]["pixels"]["false_hit"].get<long>() + s["routines"][0]["pixels"]["wrong_root"].get<long>(), 100);
  EXPECT_EQ(s["routines"][1]["pixels"]["false_hit"], 0);
  EXPECT_EQ(s["routines"][1]["pixels"]["false_miss"], 0);
  EXPECT_EQ(s["routines"][1]["pixels"]["wrong_root"], 0);
}

// One PNG per routine (three panels of the camera's size and a legend band)
// and the exact view alone at the camera's size.
TEST(Render, EachRoutineGetsAPngOfThreePanels) {
  TempDir d;
  const auto r = graze_command("render builtin:two-spheres --png " + d / "img" + " --routines scene/robust/f64 --json " +
                               d / "s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = read_json(d / "s.json");
  const std::string png = d / ("img/" + s["routines"][0]["png"].get<std::string>());
  EXPECT_EQ(head(png, 8), "\x89PNG\r\n\x1a\n");
  const auto [w, h] = png_size(png);
  EXPECT_EQ(w, 3u * 256 + 4 * 8);
  EXPECT_GT(h, 192u);
  EXPECT_EQ(png_size(d / ("img/" + s["exact_png"].get<std::string>())), (std::pair<unsigned, unsigned>{256, 192}));
}

TEST(Render, AnUnknownBuiltinSceneIsNamedWithTheKnownOnes) {
  TempDir d;
  const auto r = graze_command("render builtin:nope --png " + d / "img");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no built-in scene 'nope'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("far-sphere"), std::string::npos) << r.err;
}

TEST(Render, ASceneFilesBadCameraAndBadObjectAreNamed) {
  TempDir d;
  {
    std::ofstream f(d / "cam.json");
    f << R"({"objects":[{"kind":"sphere","center":[0,0,4],"radius":1}],)"
         R"("camera":{"eye":[0,0,0],"corner":[-1,-1,1],"right":[0.25,0,0],"up":[0,0.25,0],"width":0,"height":8}})";
  }
  auto r = graze_command("render " + d / "cam.json" + " --png " + d / "img");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("camera.width"), std::string::npos) << r.err;
  {
    std::ofstream f(d / "obj.json");
    f << R"({"objects":[{"kind":"sphere","center":[0,0,4],"radius":-1}],)"
         R"("camera":{"eye":[0,0,0],"corner":[-1,-1,1],"right":[0.25,0,0],"up":[0,0.25,0],"width":8,"height":8}})";
  }
  r = graze_command("render " + d / "obj.json" + " --png " + d / "img");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("objects[0].radius"), std::string::npos) << r.err;
}

// A scene file drawn: 8 × 8 pixels, the sphere in the middle hit, the
// corners missed (the exact view's counts say so through the routine's).
TEST(Render, ASceneFileIsDrawn) {
  TempDir d;
  {
    std::ofstream f(d / "tiny.json");
    f << R"({"objects":[{"kind":"sphere","center":[0,0,4],"radius":1}],)"
         R"("camera":{"eye":[0,0,0],"corner":[-1,-1,1],"right":[0.25,0,0],"up":[0,0.25,0],"width":8,"height":8}})";
  }
  const auto r = graze_command("render " + d / "tiny.json" + " --png " + d / "img" +
                               " --routines scene/robust/f64 --json " + d / "s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = read_json(d / "s.json");
  EXPECT_EQ(s["scene"], "tiny");
  EXPECT_EQ(s["routines"][0]["pixels"]["correct"], 64);
  EXPECT_GT(s["routines"][0]["bits"]["measured"].get<long>(), 0);
  EXPECT_LT(s["routines"][0]["bits"]["measured"].get<long>(), 64);
}

// A scene of one object is drawn by its family's routines too: a mesh
// file's two triangles (a square facing the eye) by the watertight test,
// judged on the mesh case itself, without a scene routine.
TEST(Render, ASceneOfOneMeshIsDrawnByTheMeshRoutines) {
  TempDir d;
  {
    std::ofstream m(d / "square.off");
    m << "OFF\n4 2 0\n-2 -2 4\n2 -2 4\n2 2 4\n-2 2 4\n3 0 1 2\n3 0 2 3\n";
    std::ofstream f(d / "square.json");
    f << R"({"objects":[{"kind":"mesh","mesh_file":")" + d / "square.off" +
             R"("}],"camera":{"eye":[0,0,0],"corner":[-1,-1,1],"right":[0.25,0,0],"up":[0,0.25,0],"width":8,"height":8}})";
  }
  const auto r = graze_command("render " + d / "square.json" + " --png " + d / "img" +
                               " --routines mesh/watertight/f64 --json " + d / "s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = read_json(d / "s.json");
  ASSERT_EQ(s["routines"].size(), 1u);
  EXPECT_EQ(s["routines"][0]["routine"], "mesh/watertight/f64");
  // The pixel centres at ±1/8, ±3/8, ... of the screen at z = 1 are ±1/2,
  // ±3/2, ±5/2, ±7/2 at z = 4: the middle 4 × 4 pixels hit the square
  // [−2, 2]², whose border no centre meets.
  EXPECT_EQ(s["routines"][0]["pixels"]["correct"], 64);
  EXPECT_EQ(s["routines"][0]["bits"]["measured"], 16);
  EXPECT_FALSE(s["routines"][0]["pixels"].contains("traversal_miss"));  // no BVH: no class
}

// Routines of another family than the one object's are refused by name.
TEST(Render, RoutinesOfAnotherFamilyThanTheObjectsAreRefused) {
  TempDir d;
  const auto r = graze_command("render builtin:far-sphere --png " + d / "img" + " --routines mesh/watertight/f64");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no sphere routine"), std::string::npos) << r.err;
}

// The symmetric sphere's eye lies in the planes x = 0 and y = 0 that hold
// the octahedron's great circles, and only its middle column's and row's
// pixel rays have a zero direction component (the pixel centre at the
// eye's x or y): the only rays on which a slab distance can be 0 · ∞. The
// form of Williams et al., whose near and far planes follow the sign of
// 1/d, loses hits there — at most those 257 + 193 − 1 pixels — and the
// forms that test a zero component first, or widen by 2 ulps, lose none;
// the triangle test alone loses none either.
TEST(Render, TheSymmetricSpheresTraversalHolesAreOnItsZeroComponentRaysOnly) {
  TempDir d;
  const auto r = graze_command("render builtin:symmetric-sphere --png " + d / "img" +
                               " --routines 'mesh/bvh-williams+watertight/f64,mesh/bvh-kay-kajiya+watertight/f64,"
                               "mesh/bvh-ize-2ulp+watertight/f64,mesh/watertight/f64' --json " + d / "s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = read_json(d / "s.json");
  ASSERT_EQ(s["routines"].size(), 4u);
  const auto& williams = s["routines"][0]["pixels"];
  EXPECT_GT(williams["traversal_miss"].get<long>(), 0);
  EXPECT_LE(williams["traversal_miss"].get<long>(), 257 + 193 - 1);
  EXPECT_EQ(s["routines"][1]["pixels"]["traversal_miss"], 0);
  EXPECT_EQ(s["routines"][2]["pixels"]["traversal_miss"], 0);
  EXPECT_EQ(s["routines"][3]["pixels"]["false_miss"], 0);
  long total = 0;
  for (const auto& [k, v] : williams.items()) total += v.get<long>();
  EXPECT_EQ(total, 257 * 193);
}

// The report shows a folder's images (inlined) and leaves out a summary
// whose image name leaves the folder, saying so.
TEST(Render, TheReportInlinesImagesAndRefusesPathsOutOfTheFolder) {
  TempDir d;
  ASSERT_EQ(graze_command("run --generator scene/near-tie --count 200 --quiet --routines scene/naive/f64 --db " + d / "c.db").status, 0);
  ASSERT_EQ(graze_command("render builtin:box-edge-on --png " + d / "img" + " --routines scene/naive/f64 --json " +
                          d / "img/box.json").status,
            0);
  {
    std::ofstream f(d / "img/evil.json");
    f << R"({"schema":"graze.render/1","scene":"<b>x</b>","width":1,"height":1,)"
         R"("routines":[{"routine":"r","png":"../c.db","pixels":{},"bits":{}}]})";
  }
  const auto r = graze_command("report " + d / "c.db" + " --render " + d / "img" + " --html " + d / "r.html");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("evil.json"), std::string::npos) << r.err;
  std::ifstream in(d / "r.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_EQ(html.find("<b>x</b>"), std::string::npos);
  EXPECT_NE(html.find("id='images'"), std::string::npos);
}

}  // namespace
