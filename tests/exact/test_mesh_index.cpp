// The mesh oracle's index (exact/oracle.hpp's MeshIndex): its slab test
// never passes over a box the ray meets (checked against exact rational
// slabs on rays made to touch boxes at corners, edges and faces), a tree
// that does not hold its triangles is refused, and a mesh file's answers
// are the same with the index as without it, for the file and for its f32
// twin.
#include <gtest/gtest.h>

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/case.hpp"
#include "src/families/mesh.hpp"
#include "tests/exact/mesh_results.hpp"
#include "tests/src/test_util.hpp"

namespace {

namespace ex = graze::exact;
using V = std::array<double, 3>;
using Tri = std::array<long long, 3>;

// A one-leaf index whose box is [lo, hi]: a triangle with a vertex at each
// corner and one between (its box is exactly theirs).
std::shared_ptr<const ex::MeshIndex> box_index(const std::vector<V>& v, const std::vector<Tri>& t) {
  ex::MeshIndex::Node n;
  for (int k = 0; k < 3; ++k) {
    n.lo[k] = std::min({v[0][k], v[1][k], v[2][k]});
    n.hi[k] = std::max({v[0][k], v[1][k], v[2][k]});
  }
  n.first = 0, n.count = 1;
  std::string error;
  auto ix = ex::index_mesh(v.data(), 3, t.data(), 1, {n}, {0}, error);
  EXPECT_TRUE(ix) << error;
  return ix;
}

// Does the ray o + t d, t ≥ 0, meet the closed box [lo, hi]? In rationals.
bool meets_exactly(const double o[3], const double d[3], const V& lo, const V& hi, bool* at_a_point = nullptr) {
  mpq_class enter = 0, leave = 0;
  bool bounded = false;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    mpq_class a = (mpq_class(lo[k]) - mpq_class(o[k])) / mpq_class(d[k]);
    mpq_class b = (mpq_class(hi[k]) - mpq_class(o[k])) / mpq_class(d[k]);
    if (a > b) std::swap(a, b);
    if (a > enter) enter = a;
    if (!bounded || b < leave) leave = b;
    bounded = true;
  }
  if (at_a_point) *at_a_point = bounded && enter == leave;
  return !bounded || enter <= leave;
}

// Rays made to touch a box: the box's corner is the rounded point o + t d
// on one, two or three axes, stepped 0-2 ulps either way, so that the ray
// passes exactly through a corner, along an edge or a face, or just beside
// them — where a slab test rounded to nearest can pass over a box the ray
// meets.
TEST(MeshIndex, NoBoxTheRayMeetsIsPassedOver) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<Tri> tri{{0, 1, 2}};
  int met = 0, touching = 0, extra = 0;
  for (int i = 0; i < 20000; ++i) {
    const double o[3] = {u(g) * 8, u(g) * 8, u(g) * 8};
    double d[3] = {u(g), u(g), u(g)};
    if (i % 7 == 0) d[i % 3] = 0;                                  // parallel to a slab
    if (i % 11 == 0) d[(i + 1) % 3] = std::ldexp(d[(i + 1) % 3], -60);  // nearly parallel
    const double t = std::ldexp(u(g) + 1.5, static_cast<int>(g() % 9) - 4);
    V lo, hi;
    for (int k = 0; k < 3; ++k) {
      double p = o[k] + t * d[k];
      for (int s = static_cast<int>(g() % 5) - 2; s != 0; s += s > 0 ? -1 : 1)
        p = std::nextafter(p, s > 0 ? INFINITY : -INFINITY);
      const double w = std::ldexp(u(g) + 1.5, -static_cast<int>(g() % 30));
      // The touched side: the corner at p is the box's low or high one.
      if (g() % 2) lo[k] = p, hi[k] = p + w;
      else hi[k] = p, lo[k] = p - w;
      if (g() % 4 == 0) lo[k] = hi[k] = p;  // a flat box (an axis-aligned triangle's)
    }
    const std::vector<V> v{lo, hi, {lo[0], hi[1], lo[2]}};
    const auto ix = box_index(v, tri);
    ASSERT_TRUE(ix);
    std::vector<int> c;
    ex::mesh_candidates(*ix, o, d, c);
    bool point = false;
    const bool exact = meets_exactly(o, d, lo, hi, &point);
    char what[400];
    std::snprintf(what, sizeof what, "o (%a, %a, %a) d (%a, %a, %a) lo (%a, %a, %a) hi (%a, %a, %a)", o[0], o[1], o[2],
                  d[0], d[1], d[2], lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    if (exact) {
      ASSERT_EQ(c.size(), 1u) << "a box the ray meets was passed over: " << what;
      ++met;
    } else {
      extra += !c.empty();
    }
    touching += exact && point;
  }
  // Not vacuous: many rays meet their boxes, some at a single point;
  // the outward steps let few misses through.
  EXPECT_GT(met, 2000);
  EXPECT_GT(touching, 50);
  EXPECT_LT(extra, met);
}

TEST(MeshIndex, ATreeWhoseBoxDoesNotHoldItsTriangleIsRefused) {
  const std::vector<V> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Tri> t{{0, 1, 2}};
  ex::MeshIndex::Node n;
  n.lo[0] = n.lo[1] = n.lo[2] = 0;
  n.hi[0] = 1, n.hi[1] = std::nextafter(1.0, 0.0), n.hi[2] = 0;  // one ulp short in y
  n.first = 0, n.count = 1;
  std::string error;
  EXPECT_FALSE(ex::index_mesh(v.data(), 3, t.data(), 1, {n}, {0}, error));
  EXPECT_EQ(error, "node 0: its box does not hold triangle 0");
}

TEST(MeshIndex, ATreeThatLeavesATriangleOutIsRefused) {
  const std::vector<V> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<Tri> t{{0, 1, 2}, {1, 3, 2}};
  ex::MeshIndex::Node n;
  n.lo[0] = n.lo[1] = n.lo[2] = 0;
  n.hi[0] = n.hi[1] = 1, n.hi[2] = 0;
  n.first = 0, n.count = 1;  // the leaf holds order[0] only
  std::string error;
  EXPECT_FALSE(ex::index_mesh(v.data(), 4, t.data(), 2, {n}, {0, 1}, error));
  EXPECT_EQ(error, "the tree's leaves do not cover every triangle");
}

TEST(MeshIndex, ATriangleIndexOutOfRangeIsRefused) {
  const std::vector<V> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Tri> t{{0, 1, 3}};
  std::string error;
  EXPECT_FALSE(ex::index_mesh(v.data(), 3, t.data(), 1, {ex::MeshIndex::Node{}}, {0}, error));
  EXPECT_EQ(error, "triangle 0: vertex index 3 out of range");
}

TEST(MeshIndex, ListsTheTrianglesAtEachVertexAscending) {
  // A fan of four triangles around vertex 0, listed out of order.
  const std::vector<V> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  const std::vector<Tri> t{{0, 3, 4}, {0, 1, 2}, {0, 4, 1}, {0, 2, 3}};
  ex::MeshIndex::Node n;
  n.lo[0] = n.lo[1] = -1, n.lo[2] = 0;
  n.hi[0] = n.hi[1] = 1, n.hi[2] = 0;
  n.first = 0, n.count = 4;
  std::string error;
  const auto ix = ex::index_mesh(v.data(), 5, t.data(), 4, {n}, {2, 0, 3, 1}, error);
  ASSERT_TRUE(ix) << error;
  auto at = [&](int vtx) {
    return std::vector<int>(ix->at.begin() + ix->at_start[vtx], ix->at.begin() + ix->at_start[vtx + 1]);
  };
  EXPECT_EQ(at(0), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(at(1), (std::vector<int>{1, 2}));
  EXPECT_EQ(at(4), (std::vector<int>{0, 2}));
}

// A mesh file of seams of every kind: a closed tessellated sphere (shared
// edges and vertices all round) beside a flat axis-aligned grid of split
// quads with a border (flat node boxes; rays in its plane), written in
// decimal with 17 digits (each double read back exactly).
std::string mesh_file() {
  std::vector<V> vs;
  std::vector<Tri> ts;
  graze::gen::geom::sphere_mesh(3, 1.0, {0.25, -0.5, 0.125}, vs, ts);
  const long long base = static_cast<long long>(vs.size());
  const int n = 8;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) vs.push_back({2.0 + x * 0.375, -1.5 + y * 0.375, 0.5});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const long long a = base + y * (n + 1) + x, b = a + 1, c = a + n + 1, e = c + 1;
      ts.push_back({a, b, e});
      ts.push_back({a, e, c});
    }
  const auto p = std::filesystem::temp_directory_path() / ("graze-test-" + std::to_string(::getpid()) + "-index.off");
  std::ofstream(p) << graze::test::off_text(vs, ts);
  return p.string();
}

// The file's own rays (through vertices, along seams, into triangles, and
// 1-4 ulps off), rays in the grid's plane along its lines, and rays that
// start on a vertex: by both the filtered and the integer method, the
// answers with the index are the answers without it.
TEST(MeshIndex, AnIndexedMeshGivesTheUnindexedAnswers) {
  const std::string path = mesh_file();
  const auto* g = graze::gen::find_generator("mesh/file:" + path);
  ASSERT_TRUE(g) << graze::gen::generator_error();
  int hits = 0, contacts = 0, in_plane = 0;
  for (int i = 0; i < 1500; ++i) {
    graze::Case cs = graze::gen::generate(*g, 5, i);
    auto& c = cs.as<graze::MeshCase>();
    if (i % 5 == 3) {  // along a grid line, in the grid's plane, from beside the grid
      c.ray.o = {1.0, -1.5 + (i % 9) * 0.375, 0.5};
      c.ray.d = {1, 0, 0};
    } else if (i % 5 == 4) {  // from a vertex of the mesh
      const auto& vs = c.vertices.get();  // read, not edited: the case keeps the file's arrays
      c.ray.o = vs[static_cast<std::size_t>(i * 7) % vs.size()];
    }
    const auto with = graze::mesh_input(c);
    ASSERT_TRUE(with.index) << "a file's case is given its index";
    auto without = with;
    without.index = nullptr;
    const std::string what = graze::to_json_line(cs);
    for (auto m : {ex::Method::filtered, ex::Method::integer}) {
      const auto a = ex::mesh(with, ex::kF64 | ex::kF32, m), b = ex::mesh(without, ex::kF64 | ex::kF32, m);
      graze::test::expect_same_mesh_result(a, b, what);
      hits += a.hit;
      contacts += a.hit && a.on != ex::Contact::face;
      in_plane += a.in_plane;
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(contacts, 300);
  EXPECT_GT(in_plane, 100);
}

// An f32 routine's case of a file holds the file's rounded twin: the same
// numbers as rounding the case field by field, its oracle indexed, its
// answers the same as the copy's, and it is written out as numbers (its
// vertices are not the file's).
TEST(MeshIndex, TheF32TwinIsTheCaseRoundedFieldByField) {
  const std::string path = mesh_file();
  const auto* g = graze::gen::find_generator("mesh/file:" + path);
  ASSERT_TRUE(g) << graze::gen::generator_error();
  for (int i = 0; i < 300; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 9, i);
    const graze::Case twin = graze::rounded_to_float(cs);
    // The copy a case without a file would get: its numbers rounded one by one.
    graze::Case copy = cs;
    auto& cm = copy.as<graze::MeshCase>();
    cm.file = nullptr;
    auto vs = cm.vertices.get();
    for (auto& v : vs)
      for (double& x : v) x = static_cast<double>(static_cast<float>(x));
    cm.vertices = vs;
    for (double& x : cm.ray.o) x = static_cast<double>(static_cast<float>(x));
    for (double& x : cm.ray.d) x = static_cast<double>(static_cast<float>(x));
    ASSERT_EQ(graze::to_json_line(twin), graze::to_json_line(copy));
    const auto a = graze::mesh_input(twin.as<graze::MeshCase>()), b = graze::mesh_input(cm);
    ASSERT_TRUE(a.index);
    ASSERT_FALSE(b.index);
    graze::test::expect_same_mesh_result(ex::mesh(a, ex::kF32, ex::Method::filtered), ex::mesh(b, ex::kF32, ex::Method::filtered),
                graze::to_json_line(cs));
  }
}

}  // namespace
