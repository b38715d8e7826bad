// The polygon oracle on triangles against CGAL's exact kernel: Epeck's
// do_intersect(Ray_3, Triangle_3) for the verdict, and the intersection
// point's parameter, rounded by MPFR from the exact rational, for t.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <mpfr.h>

#include "exact/oracle.hpp"
#include "cgal_test_util.hpp"
#include "gen/generators.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/polygon.hpp"

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

using graze::test::round_to_double;

void agree_on(const std::string& generator, int n) {
  const auto* g = graze::gen::find_generator(generator);
  int checked = 0, hits = 0;
  for (int i = 0; i < n; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 5, i);
    const auto& c = cs.as<graze::PolygonCase>();
    if (c.vertices.size() != 3) continue;
    const auto ex = graze::exact::polygon(graze::polygon_input(c), graze::exact::kF64);
    ASSERT_TRUE(ex.valid) << ex.error;
    const K::Point_3 o(c.ray.o[0], c.ray.o[1], c.ray.o[2]);
    const K::Vector_3 u(c.ray.d[0], c.ray.d[1], c.ray.d[2]);
    const K::Ray_3 ray(o, u);
    const K::Triangle_3 tri(K::Point_3(c.vertices[0][0], c.vertices[0][1], c.vertices[0][2]),
                            K::Point_3(c.vertices[1][0], c.vertices[1][1], c.vertices[1][2]),
                            K::Point_3(c.vertices[2][0], c.vertices[2][1], c.vertices[2][2]));
    const bool cgal_hit = CGAL::do_intersect(ray, tri);
    const std::string what = graze::to_json_line(cs);
    if (ex.verdict == graze::exact::PolygonVerdict::in_plane) continue;  // CGAL answers a segment there
    ASSERT_EQ(cgal_hit, ex.has_t) << what;
    ++checked;
    if (!cgal_hit) continue;
    ++hits;
    auto x = CGAL::intersection(ray, tri);
    ASSERT_TRUE(x);
    const K::Point_3* p = boost::get<K::Point_3>(&*x);
    ASSERT_NE(p, nullptr) << what;
    EXPECT_EQ(ex.t.f64, round_to_double(((*p - o) * u) / (u * u))) << what;
  }
  EXPECT_GT(checked, 50);
  EXPECT_GT(hits, 10);
}

TEST(PolygonCgal, UniformTriangles) { agree_on("polygon/uniform", 300); }
TEST(PolygonCgal, EdgeAndVertexRays) { agree_on("polygon/edges", 600); }
TEST(PolygonCgal, SkinnyTriangles) { agree_on("polygon/skinny", 200); }

}  // namespace
