// graze ulpmap: the grid it steps, the figures it reports against the same
// grid run as a campaign, its images, its errors, and the report's ULP maps.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "tests/src/test_util.hpp"

namespace {

using graze::test::graze_command;
using graze::test::png_size;
using graze::test::TempDir;
using graze::test::read_json;
using nlohmann::json;

std::string hex(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", x);
  return b;
}

// The unit square's right edge x = 4, a point on it: the map's middle column
// is the edge. The winding number's and Hormann–Agathos's tests are exact on
// an axis-aligned edge (0 · (y − a_y) − (x − 4) · 4), so Hormann–Agathos,
// three-valued, is right on every grid point and the crossing test, which
// promises nothing on the boundary, is not judged on exactly the column.
const std::string square_edge = R"({"kind":"point-in-polygon","point":[4,1],"polygon":[[0,0],[4,0],[4,4],[0,4]]})";

TEST(Ulpmap, AnAxisAlignedEdgeIsItsMiddleColumnAndAnExactTestIsRightEverywhere) {
  TempDir d;
  const auto r = graze_command("ulpmap '" + square_edge + "' --size 16 --routines 'point-in-polygon/hormann-agathos/f64,"
                               "point-in-polygon/crossing/f64' --png " + d / "img" + " --json " + d / "m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json m = read_json(d / "m.json")["maps"][0];
  EXPECT_EQ(m["size"], 16);
  EXPECT_EQ(m["axes"][0]["name"], "x");
  ASSERT_EQ(m["routines"].size(), 2u);
  const json& ha = m["routines"][0]["pixels"];
  EXPECT_EQ(ha["correct"], 256);
  const json& cr = m["routines"][1]["pixels"];
  EXPECT_EQ(cr["boundary"], 16);  // the column x = 4
  EXPECT_EQ(cr["correct"], 240);
}

// The map's figures are the figures of the same grid run as a campaign:
// the grid written here by nextafter from the case, independently of the
// command, and judged by graze run.
TEST(Ulpmap, ItsFiguresAreTheCampaignsOnTheSameGrid) {
  TempDir d;
  // A triangle with a slanted edge and a point on it (exact: the edge
  // (0,0)–(3,1) holds (3/2, 1/2)), where the crossing test's division rounds.
  const double px = 1.5, py = 0.5;
  const std::string ring = R"("polygon":[[0,0],[3,1],[0,2]])";
  const int n = 32;
  {
    std::ofstream out(d / "grid.jsonl");
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double x = px, y = py;
        for (int k = 0; k < std::abs(i - n / 2); ++k) x = std::nextafter(x, i < n / 2 ? -INFINITY : INFINITY);
        for (int k = 0; k < std::abs(j - n / 2); ++k) y = std::nextafter(y, j < n / 2 ? -INFINITY : INFINITY);
        out << R"({"kind":"point-in-polygon","point":[")" << hex(x) << R"(",")" << hex(y) << R"("],)" << ring << "}\n";
      }
  }
  const std::string routines = "point-in-polygon/crossing/f64,point-in-polygon/hormann-agathos/f64";
  auto r = graze_command("run --cases " + d / "grid.jsonl" + " --routines '" + routines + "' --json " + d / "run.json" +
                         " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  r = graze_command(R"(ulpmap '{"kind":"point-in-polygon","point":[1.5,0.5],)" + ring + "}' --size 32 --routines '" +
                    routines + "' --png " + d / "img" + " --json " + d / "m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json run = read_json(d / "run.json"), m = read_json(d / "m.json")["maps"][0];
  for (int k = 0; k < 2; ++k) {
    const json& s = run["routines"][k];
    const json& p = m["routines"][k]["pixels"];
    ASSERT_EQ(m["routines"][k]["routine"], s["routine"]);
    EXPECT_EQ(p["false_hit"], s["false_hit"]) << s["routine"];
    EXPECT_EQ(p["false_miss"], s["false_miss"]) << s["routine"];
    EXPECT_EQ(p["boundary"], s["boundary"]) << s["routine"];
    EXPECT_EQ(p["false_hit"].get<long>() + p["false_miss"].get<long>() + p["wrong_boundary"].get<long>(),
              s["misclassified"].get<long>())
        << s["routine"];
  }
  // and the crossing test does fail there: the map shows something
  EXPECT_GT(run["routines"][0]["misclassified"].get<long>(), 0);
}

// An f32 routine steps floats: its grid's points are adjacent floats, so
// the map of the same case differs from the f64 routine's grid, and says so.
TEST(Ulpmap, AnF32RoutinesGridIsFloats) {
  TempDir d;
  const auto r = graze_command("ulpmap '" + square_edge + "' --size 8 --routines 'point-in-polygon/winding/f32,"
                               "point-in-polygon/winding/f64' --png " + d / "img" + " --json " + d / "m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json m = read_json(d / "m.json")["maps"][0];
  EXPECT_EQ(m["routines"][0]["grid"], "f32");
  EXPECT_EQ(m["routines"][1]["grid"], "f64");
}

// A ray family's map steps the origin across the ray: for a ray along z,
// o.x and o.y — the triangle test's 2D projection.
TEST(Ulpmap, ARaysOriginIsSteppedAcrossItsDirection) {
  TempDir d;
  const std::string c =
      R"({"kind":"polygon","ray":{"o":[0.5,0.5,-1],"d":[0,0,1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]]})";
  const auto r = graze_command("ulpmap '" + c + "' --size 8 --routines 'polygon/watertight/f64' --png " + d / "img" +
                               " --json " + d / "m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json m = read_json(d / "m.json")["maps"][0];
  EXPECT_EQ(m["axes"][0]["name"], "o.x");
  EXPECT_EQ(m["axes"][1]["name"], "o.y");
  EXPECT_EQ(m["routines"][0]["pixels"]["correct"].get<long>() + m["routines"][0]["pixels"]["boundary"].get<long>(), 64);
}

// Three panels of 256 pixels (the grid's cells scaled up) and gaps, and a legend band.
TEST(Ulpmap, TheImageHasThreePanels) {
  TempDir d;
  const auto r = graze_command("ulpmap '" + square_edge + "' --size 64 --routines 'point-in-polygon/winding/f64' --png " +
                               d / "img" + " --json " + d / "m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json m = read_json(d / "m.json")["maps"][0];
  const auto [w, h] = png_size(d / ("img/" + m["routines"][0]["png"].get<std::string>()));
  EXPECT_EQ(w, 3u * 256 + 4 * 8);
  EXPECT_EQ(h, 256u + 2 * 8 + 64);
}

TEST(Ulpmap, AFamilyWithNothingToStepIsRefusedWithTheReason) {
  TempDir d;
  const auto r = graze_command(R"(ulpmap '{"kind":"quadratic","coef":[1,2,1]}' --png )" + d / "img");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no point or ray origin to step"), std::string::npos) << r.err;
}

TEST(Ulpmap, ACaseAndADbTogetherAreRefused) {
  TempDir d;
  const auto r = graze_command("ulpmap '" + square_edge + "' --db " + d / "c.db" + " --png " + d / "img");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give a case, or --db and no case"), std::string::npos) << r.err;
}

// --db maps each routine's first misclassification, one map per routine,
// and the report shows them in its ULP maps section.
TEST(Ulpmap, ACampaignsFirstMisclassificationPerRoutineIsMappedAndReported) {
  TempDir d;
  auto r = graze_command("run --generator point-in-polygon/edges --count 400 --seed 1 --routines "
                         "'point-in-polygon/crossing/f64,point-in-polygon/hormann-agathos/f80' --db " + d / "c.db" +
                         " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  r = graze_command("ulpmap --db " + d / "c.db" + " --routines 'point-in-polygon/*' --size 16 --png " + d / "img" +
                    " --json " + d / "img/ulpmaps.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json all = read_json(d / "img/ulpmaps.json");
  ASSERT_EQ(all["maps"].size(), 1u);  // the crossing test fails there; Hormann–Agathos in f80 does not
  EXPECT_EQ(all["maps"][0]["routines"][0]["routine"], "point-in-polygon/crossing/f64");
  r = graze_command("report " + d / "c.db" + " --render " + d / "img" + " --html " + d / "r.html" + " --md " + d / "r.md");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream h(d / "r.html");
  const std::string html((std::istreambuf_iterator<char>(h)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<h2 id='ulpmaps'>ULP maps</h2>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
}

// A summary from elsewhere is untrusted: an image name that is a path is
// refused, the rest of the report made.
TEST(Ulpmap, AReportRefusesAnImageNameThatIsAPath) {
  TempDir d;
  std::filesystem::create_directories(d / "img");
  {
    std::ofstream out(d / "img/bad.json");
    out << R"({"schema":"graze.ulpmaps/1","maps":[{"case":"x","family":"point-in-polygon","size":2,"axes":[],)"
        << R"("routines":[{"routine":"r","grid":"f64","pixels":{},"png":"../../etc/passwd"}]}]})";
  }
  auto r = graze_command("run --generator point-in-polygon/uniform --count 10 --routines 'point-in-polygon/winding/f64' --db " +
                         d / "c.db" + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  r = graze_command("report " + d / "c.db" + " --render " + d / "img" + " --html " + d / "r.html");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("is not a plain file name"), std::string::npos) << r.err;
}

}  // namespace
