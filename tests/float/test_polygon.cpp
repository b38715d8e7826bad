// Polygon and triangle routines, typed over f32, f64, f80.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "float/glm_adapters.hpp"
#include "float/polygon.hpp"

namespace {

using namespace graze::fp;

template <class T>
class Polygons : public ::testing::Test {};
using Types = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(Polygons, Types);

template <class T>
Ray<T> ray(T ox, T oy, T oz, T dx, T dy, T dz) {
  return {{ox, oy, oz}, {dx, dy, dz}};
}
template <class T>
Polygon<T> square() {
  return {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
}

template <class T>
using PolyFn = std::optional<T> (*)(const Ray<T>&, const Polygon<T>&);
template <class T>
std::vector<PolyFn<T>> polygon_routines() {
  return {&polygon_lecture<T>,  &polygon_lecture_best<T>, &polygon_lecture_newell<T>,
          &polygon_crossing<T>, &polygon_winding<T>,      &polygon_edge_function<T>};
}

TYPED_TEST(Polygons, SquareHitAndMiss) {
  using T = TypeParam;
  for (auto f : polygon_routines<T>()) {
    auto h = f(ray<T>(T(0.5), T(1.5), 4, 0, 0, -2), square<T>());
    ASSERT_TRUE(h);
    EXPECT_EQ(*h, T(2));
    EXPECT_FALSE(f(ray<T>(3, 1, 4, 0, 0, -1), square<T>()));
    EXPECT_FALSE(f(ray<T>(1, 1, 4, 0, 0, 1), square<T>()));   // plane behind
    EXPECT_FALSE(f(ray<T>(1, 1, 4, 1, 0, 0), square<T>()));   // parallel
  }
}

TYPED_TEST(Polygons, ConcaveNeedsCrossingOrWinding) {
  using T = TypeParam;
  const Polygon<T> notch = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1, 0}, {0, 2, 0}};
  EXPECT_FALSE(polygon_crossing(ray<T>(1, T(1.5), 5, 0, 0, -1), notch));
  EXPECT_FALSE(polygon_winding(ray<T>(1, T(1.5), 5, 0, 0, -1), notch));
  EXPECT_TRUE(polygon_crossing(ray<T>(1, T(0.5), 5, 0, 0, -1), notch));
  EXPECT_TRUE(polygon_winding(ray<T>(1, T(0.5), 5, 0, 0, -1), notch));
}

template <class T>
using TriFn = std::optional<T> (*)(const Ray<T>&, Vec3<T>, Vec3<T>, Vec3<T>);
template <class T>
std::vector<TriFn<T>> triangle_routines() {
  return {&triangle_moller_trumbore<T>, &triangle_moller_trumbore_eps<T>, &triangle_watertight<T>,
          &triangle_plucker<T>,         &triangle_glm_ray<T>,             &triangle_glm_line<T>};
}

TYPED_TEST(Polygons, TrianglesAgreeOnAnEasyHit) {
  using T = TypeParam;
  const Vec3<T> a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  for (auto f : triangle_routines<T>()) {
    auto h = f(ray<T>(T(0.25), T(0.25), -1, 0, 0, 2), a, b, c);
    ASSERT_TRUE(h);
    EXPECT_EQ(*h, T(0.5));
    EXPECT_FALSE(f(ray<T>(T(0.75), T(0.75), -1, 0, 0, 1), a, b, c));
  }
}

TYPED_TEST(Polygons, WatertightCoversASharedEdge) {
  using T = TypeParam;
  // Both halves of a split square, a ray exactly through the diagonal.
  const Vec3<T> v0{0, 0, 0}, v1{1, 0, 0}, v2{1, 1, 0}, v3{0, 1, 0};
  const auto r = ray<T>(T(0.5), T(0.5), -1, 0, 0, 1);
  const int hits = static_cast<int>(triangle_watertight(r, v0, v1, v2).has_value()) +
                   static_cast<int>(triangle_watertight(r, v0, v2, v3).has_value());
  EXPECT_GE(hits, 1);
}

// Findings in GLM 0.9.9.8, pinned:
TYPED_TEST(Polygons, GlmRayReportsHitsBehindTheOrigin) {
  using T = TypeParam;
  auto h = triangle_glm_ray(ray<T>(T(0.25), T(0.25), 1, 0, 0, 1), {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  ASSERT_TRUE(h);
  EXPECT_EQ(*h, T(-1));
}

TYPED_TEST(Polygons, GlmRejectsSmallTrianglesByAnAbsoluteEpsilon) {
  using T = TypeParam;
  const T s = T(1e-5);  // det = s² for a unit ray: below float's ε, above double's
  auto h = triangle_glm_ray(ray<T>(s / 4, s / 4, -1, 0, 0, 1), {0, 0, 0}, {s, 0, 0}, {0, s, 0});
  if (std::is_same_v<T, float>) EXPECT_FALSE(h);
  else EXPECT_TRUE(h);
  EXPECT_TRUE(triangle_moller_trumbore(ray<T>(s / 4, s / 4, -1, 0, 0, 1), {0, 0, 0}, {s, 0, 0}, {0, s, 0}));
}

TEST(PolygonsF64, GlmLineRoundsItsDeterminantToFloat) {
  // t = 1/3 exactly rounded in double by every other routine; glm-line's
  // float det leaves it with about single-precision accuracy.
  const Ray<double> r{{0.25, 0.025, -1}, {0, 0, 3}};
  const Vec3<double> a{0, 0, 0}, b{1, 0, 0}, c{0, 0.1, 0};
  auto mt = triangle_moller_trumbore(r, a, b, c);
  auto gl = triangle_glm_line(r, a, b, c);
  ASSERT_TRUE(mt && gl);
  EXPECT_NEAR(*mt, 1.0 / 3.0, 1e-16);
  EXPECT_GT(std::fabs(*gl - 1.0 / 3.0), 1e-12);
  EXPECT_LT(std::fabs(*gl - 1.0 / 3.0), 1e-6);
}

}  // namespace

namespace {

// Regression: a crack in Möller–Trumbore f32, found by mesh/seams (case
// mesh/seams:1:33, its inputs rounded to float). The ray passes exactly
// through the shared diagonal v0–v2 of a split quad (the oracle says so, and
// that it crosses the surface there); Möller–Trumbore misses both halves,
// the watertight test hits.
TEST(Regression, MollerTrumboreF32CracksASplitQuad) {
  const Ray<float> r{{0x1.189c0cp+2f, 0x1.ac838p-2f, 0x1.3c3b6p+1f}, {-0x1.8p+1f, 0x1p+0f, -0x1.8p+1f}};
  const Vec3<float> v0{-0x1.9279p+0f, -0x1.9c9a8p+0f, 0x1.4254p-3f}, v1{0x1.fbc4p+0f, -0x1.662f8p+0f, -0x1.2a22p-1f},
      v2{0x1.ce918p+0f, 0x1.d9f28p+0f, -0x1.414fp-1f}, v3{-0x1.671p+0f, 0x1.b91cp+0f, -0x1.d629p-1f};
  EXPECT_FALSE(triangle_moller_trumbore(r, v0, v1, v2));
  EXPECT_FALSE(triangle_moller_trumbore(r, v0, v2, v3));
  const bool wt = triangle_watertight(r, v0, v1, v2).has_value() || triangle_watertight(r, v0, v2, v3).has_value();
  EXPECT_TRUE(wt);
}

}  // namespace
