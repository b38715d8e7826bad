// Polyhedron routines, typed over f32, f64, f80, on the unit cube.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "float/polyhedron.hpp"

namespace {

using namespace graze::fp;

template <class T>
class Polyhedra : public ::testing::Test {};
using Types = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(Polyhedra, Types);

template <class T>
std::vector<Halfspace<T>> cube() {
  return {{1, 0, 0, -1}, {-1, 0, 0, 0}, {0, 1, 0, -1}, {0, -1, 0, 0}, {0, 0, 1, -1}, {0, 0, -1, 0}};
}
template <class T>
Ray<T> ray(T ox, T oy, T oz, T dx, T dy, T dz) {
  return {{ox, oy, oz}, {dx, dy, dz}};
}

template <class T>
using Fn = PolyAnswer<T> (*)(const Ray<T>&, const std::vector<Halfspace<T>>&);
template <class T>
std::vector<Fn<T>> good_routines() {
  return {&polyhedron_lecture<T>, &polyhedron_tolerance<T>, &polyhedron_division_free<T>};
}

TYPED_TEST(Polyhedra, HitInsideAndMissOnTheCube) {
  using T = TypeParam;
  for (auto f : good_routines<T>()) {
    auto h = f(ray<T>(-2, T(0.5), T(0.5), 1, 0, 0), cube<T>());
    EXPECT_EQ(h.kind, PolyAnswer<T>::hit);
    EXPECT_EQ(h.t0, T(2));
    EXPECT_EQ(h.t1, T(3));
    auto in = f(ray<T>(T(0.5), T(0.5), T(0.5), 1, 0, 0), cube<T>());
    EXPECT_EQ(in.kind, PolyAnswer<T>::inside);
    EXPECT_EQ(in.t1, T(0.5));
    EXPECT_EQ(f(ray<T>(-2, 2, T(0.5), 1, 0, 0), cube<T>()).kind, PolyAnswer<T>::miss);
    EXPECT_EQ(f(ray<T>(3, T(0.5), T(0.5), 1, 0, 0), cube<T>()).kind, PolyAnswer<T>::miss);
  }
}

TYPED_TEST(Polyhedra, UnboundedLeavesAtInfinity) {
  using T = TypeParam;
  std::vector<Halfspace<T>> wedge = {{-1, 1, 0, 0}, {-1, -1, 0, 0}};
  auto h = polyhedron_lecture(ray<T>(-1, 0, 0, 1, 0, 0), wedge);
  EXPECT_EQ(h.kind, PolyAnswer<T>::hit);
  EXPECT_EQ(h.t1, std::numeric_limits<T>::infinity());
}

// The known-bad routine fails on the simplest hit: the entering plane also
// trims t1 (to 2), t0 is never raised, and the ray from outside is reported
// inside, leaving at 2 — where it really enters.
TYPED_TEST(Polyhedra, AsPrintedTakesAPlainHitForInside) {
  using T = TypeParam;
  auto h = polyhedron_lecture_as_printed(ray<T>(-2, T(0.5), T(0.5), 1, 0, 0), cube<T>());
  EXPECT_EQ(h.kind, PolyAnswer<T>::inside);
  EXPECT_EQ(h.t1, T(2));
}

TYPED_TEST(Polyhedra, ToleranceTreatsSmallAnglesAsParallel) {
  using T = TypeParam;
  // From below the cube, rising at an angle far below ε: a true hit far away
  // that the tolerance routine decides from the origin (outside) alone.
  const T tiny = parallel_epsilon<T>() / 8;
  auto exact_like = polyhedron_lecture(ray<T>(T(0.5), T(0.5), T(-1e-3), 0, 0, tiny), cube<T>());
  auto tol = polyhedron_tolerance(ray<T>(T(0.5), T(0.5), T(-1e-3), 0, 0, tiny), cube<T>());
  EXPECT_EQ(exact_like.kind, PolyAnswer<T>::hit);
  EXPECT_EQ(tol.kind, PolyAnswer<T>::miss);
}

TYPED_TEST(Polyhedra, BoxesAreRecognised) {
  using T = TypeParam;
  auto b = as_box(cube<T>());
  ASSERT_TRUE(b);
  EXPECT_EQ(b->hi.x, T(1));
  EXPECT_EQ(b->lo.z, T(0));
  std::vector<Halfspace<T>> tilted = cube<T>();
  tilted[0] = {1, 1, 0, -1};
  EXPECT_FALSE(as_box(tilted));
  EXPECT_FALSE(polyhedron_slabs(ray<T>(-2, T(0.5), T(0.5), 1, 0, 0), tilted));
}

TYPED_TEST(Polyhedra, SlabsAgreeOnOrdinaryRays) {
  using T = TypeParam;
  auto s = polyhedron_slabs(ray<T>(-2, T(0.5), T(0.5), 1, 0, 0), cube<T>());
  ASSERT_TRUE(s);
  EXPECT_EQ(s->kind, PolyAnswer<T>::hit);
  EXPECT_EQ(s->t0, T(2));
  EXPECT_EQ(s->t1, T(3));
}

// Regression, the NaN case of slabs (found by polyhedron/boxes): a ray in
// the face plane x = 1 (u_x = 0, o_x = hi_x) gives (hi − o)·(1/0) = 0·inf =
// NaN; std::min/std::max then turn t1 into −inf and the box is missed. With
// the ray in the plane x = 0 (o_x = lo_x) the NaN is dropped instead and it
// is a hit: the answer depends on which face. The robust slabs hit both.
TYPED_TEST(Polyhedra, SlabsNaNInAFacePlane) {
  using T = TypeParam;
  const auto on_hi = ray<T>(1, T(-2), T(0.5), 0, 1, 0), on_lo = ray<T>(0, T(-2), T(0.5), 0, 1, 0);
  EXPECT_EQ(polyhedron_slabs(on_hi, cube<T>())->kind, PolyAnswer<T>::miss);
  EXPECT_EQ(polyhedron_slabs(on_lo, cube<T>())->kind, PolyAnswer<T>::hit);
  EXPECT_EQ(polyhedron_slabs_robust(on_hi, cube<T>())->kind, PolyAnswer<T>::hit);
  EXPECT_EQ(polyhedron_slabs_robust(on_lo, cube<T>())->kind, PolyAnswer<T>::hit);
}

}  // namespace
