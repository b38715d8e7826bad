// The plane oracle against CGAL's exact kernel: Ray_3 × Plane_3 in Epeck,
// its intersection point's t, and our correctly rounded t within half an
// ulp of it (the exact t between the midpoints to its neighbours).
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <cmath>

#include "exact/plane.hpp"
#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/families/plane.hpp"

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

void agree_on(const std::string& generator, int n) {
  const auto* g = graze::gen::find_generator(generator);
  ASSERT_NE(g, nullptr);
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 6, i);
    const auto& c = cs.as<graze::PlaneCase>();
    const auto ex = graze::exact::plane(graze::plane_input(c), graze::exact::kF64);
    const K::Point_3 o(c.ray.o[0], c.ray.o[1], c.ray.o[2]);
    const K::Vector_3 u(c.ray.d[0], c.ray.d[1], c.ray.d[2]);
    const K::Plane_3 pl(c.plane[0], c.plane[1], c.plane[2], c.plane[3]);
    const auto x = CGAL::intersection(K::Ray_3(o, u), pl);
    const std::string what = graze::to_json_line(cs);
    if (!x) {
      ASSERT_EQ(ex.verdict, graze::exact::PlaneVerdict::miss) << what;
      continue;
    }
    if (boost::get<K::Ray_3>(&*x)) {
      ASSERT_EQ(ex.verdict, graze::exact::PlaneVerdict::in_plane) << what;
      continue;
    }
    const K::Point_3* p = boost::get<K::Point_3>(&*x);
    ASSERT_NE(p, nullptr) << what;
    ASSERT_TRUE(ex.has_t) << what;
    const K::FT t = ((*p - o) * u) / (u * u);
    const double r = ex.t.f64;
    const K::FT lo = (K::FT(std::nextafter(r, -INFINITY)) + K::FT(r)) / 2;
    const K::FT hi = (K::FT(r) + K::FT(std::nextafter(r, INFINITY))) / 2;
    EXPECT_TRUE(lo <= t && t <= hi) << what;
    ++hits;
  }
  EXPECT_GT(hits, n / 4);
}

TEST(PlaneCgal, UniformPlanes) { agree_on("plane/uniform", 300); }
TEST(PlaneCgal, NearParallelRays) { agree_on("plane/near-parallel", 300); }
TEST(PlaneCgal, SpawnedRays) { agree_on("plane/spawn", 300); }
TEST(PlaneCgal, SpawnedRaysOffByFloatUlps) { agree_on("plane/spawn32", 300); }

}  // namespace
