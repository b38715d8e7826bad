// mesh/file:PATH — the user's own mesh as a generator: read once (OFF here;
// PLY and OBJ by the same CGAL reader), quads fanned, zero-area triangles
// left out, cases that share the file's arrays and are written with its
// name, rays exactly through vertices, and clear errors naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <unistd.h>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/families/mesh.hpp"

namespace {

using graze::Case;
using graze::MeshCase;

std::string write_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("graze-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << text;
  return p.string();
}

// The unit cube as six quads (OFF), and one degenerate triangle on top.
const std::string cube_off = R"(OFF
8 7 0
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 1 2 6 5
4 2 3 7 6
4 3 0 4 7
3 0 1 1
)";

TEST(MeshFile, QuadsAreFannedAndZeroAreaTrianglesLeftOut) {
  const std::string path = write_file("cube.off", cube_off);
  std::string error;
  const auto m = graze::load_mesh_file(path, error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->vertices.size(), 8u);
  EXPECT_EQ(m->triangles.size(), 12u);  // six quads, two triangles each
  EXPECT_EQ(m->fanned, 6);
  EXPECT_EQ(m->degenerate, 1);
  // A closed cube of 12 triangles has 18 edges, each shared by two.
  EXPECT_EQ(m->seams.size(), 18u);
}

TEST(MeshFile, ErrorsNameTheFileAndTheProblem) {
  const std::string missing = "/nonexistent/graze/model.off";
  EXPECT_EQ(graze::gen::find_generator("mesh/file:" + missing), nullptr);
  EXPECT_NE(graze::gen::generator_error().find(missing + ": no such file"), std::string::npos)
      << graze::gen::generator_error();
  const std::string bad = write_file("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_EQ(graze::gen::find_generator("mesh/file:" + bad), nullptr);
  EXPECT_NE(graze::gen::generator_error().find(bad), std::string::npos) << graze::gen::generator_error();
  // Another family's name is still unknown, not a file problem.
  EXPECT_EQ(graze::gen::find_generator("sphere/file:x"), nullptr);
  EXPECT_NE(graze::gen::generator_error().find("unknown generator"), std::string::npos);
}

TEST(MeshFile, CasesShareTheFilesArraysAndAreWrittenWithItsName) {
  const std::string path = write_file("cube2.off", cube_off);
  const auto* g = graze::gen::find_generator("mesh/file:" + path);
  ASSERT_NE(g, nullptr) << graze::gen::generator_error();
  const Case a = graze::gen::generate(*g, 1, 0), b = graze::gen::generate(*g, 1, 1);
  EXPECT_TRUE(a.as<MeshCase>().vertices.shares_with(b.as<MeshCase>().vertices));
  const auto j = graze::to_json(a);
  EXPECT_EQ(j["mesh_file"], path);
  EXPECT_FALSE(j.contains("vertices"));
  // Read back: the same case, the same exact answer.
  const auto back = graze::parse_case_line(j.dump(), 1);
  ASSERT_TRUE(back.c) << back.error;
  EXPECT_EQ(back.c->as<MeshCase>().vertices.get(), a.as<MeshCase>().vertices.get());
  EXPECT_EQ(back.c->as<MeshCase>().triangles.get(), a.as<MeshCase>().triangles.get());
  // Changed (as search and shrink change cases), it is written out in full.
  Case c = a;
  c.as<MeshCase>().vertices[0][0] = 0x1p-3;
  EXPECT_FALSE(c.as<MeshCase>().vertices.shares_with(a.as<MeshCase>().vertices));
  const auto jc = graze::to_json(c);
  EXPECT_FALSE(jc.contains("mesh_file"));
  EXPECT_EQ(jc["vertices"].size(), 8u);
  EXPECT_EQ(a.as<MeshCase>().vertices[0][0], 0.0);  // the file's own arrays are untouched
}

// o + 1·d is a vertex exactly (TwoSum: no rounding error) on the cases
// aimed at vertices with no ulp offset: at least half of them (offsets of
// 1 and 4 ulps are two draws in five).
TEST(MeshFile, VertexRaysPassExactlyThroughTheVertex) {
  const std::string path = write_file("cube3.off", cube_off);
  const auto* g = graze::gen::find_generator("mesh/file:" + path);
  ASSERT_NE(g, nullptr);
  std::string error;
  const auto m = graze::load_mesh_file(path, error);
  ASSERT_TRUE(m) << error;
  const std::set<std::array<double, 3>> vertices(m->vertices.begin(), m->vertices.end());
  int aimed = 0, exact = 0;
  for (std::uint64_t i = 0; i < 400; ++i) {
    const Case c = graze::gen::generate(*g, 7, i);
    if (c.sweep != 0) continue;
    ++aimed;
    const auto& r = c.as<MeshCase>().ray;
    std::array<double, 3> p{};
    bool error_free = true;
    for (int k = 0; k < 3; ++k) {
      const double s = r.o[k] + r.d[k], bb = s - r.o[k], e = (r.o[k] - (s - bb)) + (r.d[k] - bb);
      p[k] = s;
      error_free = error_free && e == 0;
    }
    exact += error_free && vertices.count(p);
  }
  ASSERT_GT(aimed, 50);
  EXPECT_GE(2 * exact, aimed) << exact << " of " << aimed;
}

}  // namespace
