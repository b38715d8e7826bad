// Ray against sphere and quadric routines, typed over f32, f64, f80.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "exact/oracle.hpp"
#include "num/format.hpp"
#include "float/glm_adapters.hpp"
#include "float/quadric.hpp"

namespace {

using namespace graze::fp;

template <class T>
class RaySphere : public ::testing::Test {};
using Types = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(RaySphere, Types);

template <class T>
using SphereFn = std::optional<T> (*)(const Ray<T>&, const Sphere<T>&);
template <class T>
std::vector<SphereFn<T>> sphere_routines() {
  return {&sphere_textbook<T>, &sphere_stable<T>, &sphere_geometric<T>, &sphere_geometric_stable<T>};
}

template <class T>
Ray<T> ray(T ox, T oy, T oz, T dx, T dy, T dz) {
  return {{ox, oy, oz}, {dx, dy, dz}};
}

TYPED_TEST(RaySphere, HeadOnIsExact) {
  using T = TypeParam;
  Sphere<T> s{{0, 0, 0}, 1};
  for (auto f : sphere_routines<T>()) {
    auto t = f(ray<T>(0, 0, -5, 0, 0, 1), s);
    ASSERT_TRUE(t);
    EXPECT_EQ(*t, T(4));
  }
}

TYPED_TEST(RaySphere, ClearMiss) {
  using T = TypeParam;
  Sphere<T> s{{0, 0, 0}, 1};
  for (auto f : sphere_routines<T>()) EXPECT_FALSE(f(ray<T>(0, 2, -5, 0, 0, 1), s));
  EXPECT_FALSE(sphere_glm(ray<T>(0, 2, -5, 0, 0, 1), s));
}

TYPED_TEST(RaySphere, BehindIsAMiss) {
  using T = TypeParam;
  Sphere<T> s{{0, 0, 0}, 1};
  for (auto f : sphere_routines<T>()) EXPECT_FALSE(f(ray<T>(0, 0, 5, 0, 0, 1), s));
}

TYPED_TEST(RaySphere, InsideTakesTheFarRoot) {
  using T = TypeParam;
  Sphere<T> s{{0, 0, 0}, 1};
  for (auto f : sphere_routines<T>()) {
    auto t = f(ray<T>(0, 0, T(0.5), 0, 0, 1), s);
    ASSERT_TRUE(t);
    EXPECT_EQ(*t, T(0.5));
  }
  auto g = sphere_glm(ray<T>(0, 0, T(0.5), 0, 0, 1), s);
  ASSERT_TRUE(g);
  EXPECT_EQ(*g, T(0.5));
}

TYPED_TEST(RaySphere, GlmAdapterConvertsDistanceToT) {
  using T = TypeParam;
  Sphere<T> s{{0, 0, 0}, 1};
  auto t = sphere_glm(ray<T>(0, 0, -5, 0, 0, 4), s);  // distance 4 along the unit direction
  ASSERT_TRUE(t);
  EXPECT_EQ(*t, T(1));
}

// A finding, pinned: GLM rejects hits at distance ≤ ε (absolute), so a
// secondary ray leaving a surface point inward — exact hit at t = 2r — is
// fine, but a hit at t = 0 (origin on the surface, going in) is reported at
// the far side.
TYPED_TEST(RaySphere, GlmSkipsTheHitAtTheOrigin) {
  using T = TypeParam;
  Sphere<T> s{{0, 0, 0}, 1};
  auto t = sphere_glm(ray<T>(0, 0, -1, 0, 0, 1), s);
  ASSERT_TRUE(t);
  EXPECT_EQ(*t, T(2));  // the exact first hit is t = 0
}

// Far spheres: the textbook Δ is rounding noise at L/r = 2^k with k ≳ p/2,
// the geometric Δ is not. Regression case, sphere/far at L/r = 2^26 (f64) —
// the oracle supplies the exact t.
TEST(RaySphereF64, FarSphereGeometricBeatsTextbook) {
  const Ray<double> r{{0, 0, 0}, {0x1.3p+26, 0x1p-2, 0}};
  const Sphere<double> s{{0x1.3p+26, 0, 0}, 1};
  graze::exact::SphereInput in{{0, 0, 0}, {0x1.3p+26, 0x1p-2, 0}, {0x1.3p+26, 0, 0}, 1};
  auto ex = graze::exact::sphere(in);
  ASSERT_EQ(ex.verdict, graze::exact::RayVerdict::hit);
  auto geo = sphere_geometric_stable(r, s);
  auto tb = sphere_textbook(r, s);
  ASSERT_TRUE(geo);
  EXPECT_LE(ulp_distance(*geo, ex.t.f64), 8u);
  EXPECT_TRUE(!tb || ulp_distance(*tb, ex.t.f64) > 1000u);
}

template <class T>
class RayQuadric : public ::testing::Test {};
TYPED_TEST_SUITE(RayQuadric, Types);

template <class T>
using QuadricFn = std::optional<T> (*)(const Ray<T>&, const Quadric<T>&);
template <class T>
std::vector<QuadricFn<T>> quadric_routines() {
  return {&quadric_textbook<T>, &quadric_stable<T>, &quadric_fma<T>, &quadric_half_b<T>};
}

TYPED_TEST(RayQuadric, UnitSphereAsQuadric) {
  using T = TypeParam;
  Quadric<T> q{{1, 0, 0, 1, 0, 1, 0, 0, 0, -1}};
  for (auto f : quadric_routines<T>()) {
    auto t = f(ray<T>(0, 0, -5, 0, 0, 1), q);
    ASSERT_TRUE(t);
    EXPECT_EQ(*t, T(4));
  }
}

TYPED_TEST(RayQuadric, ParaboloidAlongItsAxis) {
  using T = TypeParam;
  Quadric<T> q{{1, 0, 0, 1, 0, 0, 0, 0, -1, 0}};  // z = x² + y²
  for (auto f : quadric_routines<T>()) {
    auto t = f(ray<T>(0, 0, -3, 0, 0, 1), q);
    ASSERT_TRUE(t);
    EXPECT_EQ(*t, T(3));
  }
}

TYPED_TEST(RayQuadric, CylinderAlongItsAxisMisses) {
  using T = TypeParam;
  Quadric<T> q{{1, 0, 0, 1, 0, 0, 0, 0, 0, -1}};
  for (auto f : quadric_routines<T>()) EXPECT_FALSE(f(ray<T>(2, 0, 0, 0, 0, 1), q));
}

TYPED_TEST(RayQuadric, CrossTerms) {
  using T = TypeParam;
  Quadric<T> xy{{0, 1, 0, 0, 0, 0, 0, 0, 0, -1}}, xz{{0, 0, 1, 0, 0, 0, 0, 0, 0, -1}};
  for (auto f : quadric_routines<T>()) {
    EXPECT_EQ(f(ray<T>(0, 0, 0, 1, 1, 0), xy).value_or(T(-1)), T(1));
    EXPECT_EQ(f(ray<T>(0, 0, 0, 1, 0, 1), xz).value_or(T(-1)), T(1));
  }
}

}  // namespace
