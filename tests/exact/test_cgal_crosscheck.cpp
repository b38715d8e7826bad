// The sphere oracle against an independent exact computation: CGAL's
// do_intersect(Ray_3, Sphere_3) in the exact-constructions kernel, and the
// correctly rounded hit t checked in CGAL's exact numbers: the surface
// |o + t d − c|² = r² is crossed within half an ulp of it.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/sphere.hpp"

#include <cmath>

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

bool cgal_hits(const graze::SphereCase& c) {
  K::Point_3 o(c.ray.o[0], c.ray.o[1], c.ray.o[2]);
  K::Vector_3 d(c.ray.d[0], c.ray.d[1], c.ray.d[2]);
  K::Point_3 center(c.center[0], c.center[1], c.center[2]);
  K::FT r(c.radius);
  return CGAL::do_intersect(K::Ray_3(o, d), K::Sphere_3(center, r * r));
}

// f(t) = |o + t d − centre|² − r², exactly: < 0 inside the sphere.
CGAL::Sign on_sphere_sign(const graze::SphereCase& c, const K::FT& t) {
  K::FT f = -K::FT(c.radius) * K::FT(c.radius);
  for (int k = 0; k < 3; ++k) {
    const K::FT x = K::FT(c.ray.o[k]) + t * K::FT(c.ray.d[k]) - K::FT(c.center[k]);
    f += x * x;
  }
  return CGAL::sign(f);
}

// The first hit's t, correctly rounded to double, has the exact root within
// half an ulp: f changes sign between the midpoints to its neighbours (for
// a simple root, the other root more than two ulps away). Returns whether
// the case was checked.
bool root_within_half_ulp(const graze::SphereCase& c, const graze::exact::RayQuadricResult& ex) {
  if (ex.verdict != graze::exact::RayVerdict::hit || ex.root_count != 2) return false;
  const double r0 = ex.roots[0].f64, r1 = ex.roots[1].f64;
  if (!(std::nextafter(std::nextafter(r0, INFINITY), INFINITY) < r1)) return false;
  const double t = ex.t.f64;
  const K::FT lo = (K::FT(std::nextafter(t, -INFINITY)) + K::FT(t)) / 2;
  const K::FT hi = (K::FT(t) + K::FT(std::nextafter(t, INFINITY))) / 2;
  const CGAL::Sign a = on_sphere_sign(c, lo), b = on_sphere_sign(c, hi);
  EXPECT_TRUE(a * b <= 0) << "no root of |o + t d - c|^2 - r^2 within half an ulp of t = " << graze::hex(t);
  return true;
}

void agree_on(const std::string& generator, int n) {
  const auto* g = graze::gen::find_generator(generator);
  ASSERT_NE(g, nullptr);
  int hits = 0, misses = 0, on_sphere = 0;
  for (int i = 0; i < n; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 3, i);
    const auto& c = cs.as<graze::SphereCase>();
    const graze::exact::SphereInput in = graze::sphere_input(c);
    const auto ex = graze::exact::sphere(in, graze::exact::kF64);
    const bool oracle_hits = ex.verdict != graze::exact::RayVerdict::miss;
    ASSERT_EQ(oracle_hits, cgal_hits(c)) << graze::to_json_line(cs);
    (oracle_hits ? hits : misses)++;
    on_sphere += root_within_half_ulp(c, ex);
  }
  EXPECT_GT(hits, 0);
  EXPECT_GT(misses, 0);
  EXPECT_GT(on_sphere, n / 10);  // the hit point's check ran on a tenth of the cases at least
}

TEST(CgalCrossCheck, UniformSpheres) { agree_on("sphere/uniform", 400); }
TEST(CgalCrossCheck, GrazingSpheres) { agree_on("sphere/grazing", 400); }
TEST(CgalCrossCheck, NearSurfaceOrigins) { agree_on("sphere/near-surface", 400); }

}  // namespace
