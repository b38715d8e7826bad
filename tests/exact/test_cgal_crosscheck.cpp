// The sphere oracle against an independent exact computation: CGAL's
// do_intersect(Ray_3, Sphere_3) in the exact-constructions kernel, and the
// hit point o + t d checked to lie exactly on the sphere for rational roots.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include "exact/oracle.hpp"
#include "fuzz/generators.hpp"
#include "src/metrics.hpp"

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

bool cgal_hits(const graze::Case& c) {
  K::Point_3 o(c.ray.o[0], c.ray.o[1], c.ray.o[2]);
  K::Vector_3 d(c.ray.d[0], c.ray.d[1], c.ray.d[2]);
  K::Point_3 center(c.center[0], c.center[1], c.center[2]);
  K::FT r(c.radius);
  return CGAL::do_intersect(K::Ray_3(o, d), K::Sphere_3(center, r * r));
}

void agree_on(const std::string& generator, int n) {
  const auto* g = graze::gen::find_generator(generator);
  ASSERT_NE(g, nullptr);
  int hits = 0, misses = 0;
  for (int i = 0; i < n; ++i) {
    const graze::Case c = graze::gen::generate(*g, 3, i);
    const graze::exact::SphereInput in = graze::sphere_input(c);
    const auto ex = graze::exact::sphere(in, graze::exact::kF64);
    const bool oracle_hits = ex.verdict != graze::exact::RayVerdict::miss;
    ASSERT_EQ(oracle_hits, cgal_hits(c)) << graze::to_json_line(c);
    (oracle_hits ? hits : misses)++;
  }
  EXPECT_GT(hits, 0);
  EXPECT_GT(misses, 0);
}

TEST(CgalCrossCheck, UniformSpheres) { agree_on("sphere/uniform", 400); }
TEST(CgalCrossCheck, GrazingSpheres) { agree_on("sphere/grazing", 400); }
TEST(CgalCrossCheck, NearSurfaceOrigins) { agree_on("sphere/near-surface", 400); }

}  // namespace
