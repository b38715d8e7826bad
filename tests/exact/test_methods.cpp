// The three exact methods (reference, fast, filtered) must agree on every
// case, to the bit: verdicts, every rounding, the cancellation and the
// grazing parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/quadric.hpp"
#include "src/families/sphere.hpp"

namespace {

namespace ex = graze::exact;

template <class T>
bool same_bits(T a, T b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof(T) == 16 ? 10 : sizeof(T)) == 0;
}

void expect_same(const ex::Rounded& a, const ex::Rounded& b, const std::string& what) {
  EXPECT_TRUE(same_bits(a.f32, b.f32)) << what << " f32 " << a.f32 << " vs " << b.f32;
  EXPECT_TRUE(same_bits(a.f64, b.f64)) << what << " f64 " << std::hexfloat << a.f64 << " vs " << b.f64;
  EXPECT_TRUE(same_bits(a.f80, b.f80)) << what << " f80 " << std::hexfloat << a.f80 << " vs " << b.f80;
}

void expect_same(const ex::RayQuadricResult& f, const ex::RayQuadricResult& r, const std::string& what) {
  ASSERT_EQ(f.verdict, r.verdict) << what;
  ASSERT_EQ(f.has_t, r.has_t) << what;
  if (f.has_t) expect_same(f.t, r.t, what + " t");
  ASSERT_EQ(f.root_count, r.root_count) << what;
  for (int i = 0; i < f.root_count; ++i) expect_same(f.roots[i], r.roots[i], what + " root");
  EXPECT_EQ(f.discriminant_sign, r.discriminant_sign) << what;
  EXPECT_TRUE(same_bits(f.cancellation_bits, r.cancellation_bits)) << what;
  EXPECT_TRUE(same_bits(f.grazing, r.grazing)) << what << " " << f.grazing << " vs " << r.grazing;
}

void check_quadratic(const graze::QuadraticCase& qc, ex::Method m, const std::string& what) {
  const auto& q = qc.coef;
  auto f = ex::quadratic(q[0], q[1], q[2], ex::kAllFormats, m);
  auto r = ex::quadratic(q[0], q[1], q[2], ex::kAllFormats, ex::Method::reference);
  ASSERT_EQ(f.verdict, r.verdict) << what;
  ASSERT_EQ(f.root_count, r.root_count) << what;
  for (int i = 0; i < f.root_count; ++i) expect_same(f.roots[i], r.roots[i], what);
  EXPECT_TRUE(same_bits(f.cancellation_bits, r.cancellation_bits)) << what;
  EXPECT_TRUE(same_bits(f.grazing, r.grazing)) << what;
  for (int s : {+1, -1}) {
    auto hf = ex::herbie_quadratic(q[0], q[1], q[2], s, ex::kAllFormats, m);
    auto hr = ex::herbie_quadratic(q[0], q[1], q[2], s, ex::kAllFormats, ex::Method::reference);
    ASSERT_EQ(hf.has_value(), hr.has_value()) << what;
    if (hf) expect_same(*hf, *hr, what + " herbie");
  }
}

// Each of fast and filtered against reference, in the formats given.
void check_case(const graze::Case& c, unsigned formats = ex::kAllFormats) {
  const std::string what = graze::to_json_line(c);
  for (ex::Method m : {ex::Method::integer, ex::Method::filtered}) {
    const std::string w = std::string(ex::to_string(m)) + " " + what;
    if (c.is<graze::SphereCase>()) {
      const ex::SphereInput in = graze::sphere_input(c.as<graze::SphereCase>());
      expect_same(ex::sphere(in, formats, m), ex::sphere(in, formats, ex::Method::reference), w);
    } else if (c.is<graze::QuadricCase>()) {
      const ex::QuadricInput in = graze::quadric_input(c.as<graze::QuadricCase>());
      expect_same(ex::quadric(in, formats, m), ex::quadric(in, formats, ex::Method::reference), w);
    } else if (c.is<graze::QuadraticCase>()) {
      check_quadratic(c.as<graze::QuadraticCase>(), m, w);
    }
  }
}

class MethodsAgree : public ::testing::TestWithParam<std::string> {};

TEST_P(MethodsAgree, OnGeneratedCases) {
  const auto* g = graze::gen::find_generator(GetParam());
  ASSERT_NE(g, nullptr);
  for (int i = 0; i < 1500; ++i) check_case(graze::gen::generate(*g, 21, i));
}

INSTANTIATE_TEST_SUITE_P(Generators, MethodsAgree,
                         ::testing::Values("quadratic/uniform", "quadratic/bitpattern", "quadratic/bitpattern32", "sphere/uniform",
                                           "sphere/grazing", "sphere/far", "sphere/near-surface",
                                           "quadric/uniform", "quadric/grazing"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '/' || ch == '-') ch = '_';
                           return n;
                         });

graze::Case quadratic(double a, double b, double c) { return graze::Case::of(graze::QuadraticCase{{a, b, c}}); }

TEST(MethodsAgree, OnTiesOverflowAndUnderflow) {
  const double mx = std::numeric_limits<double>::max(), dm = std::numeric_limits<double>::denorm_min();
  for (auto c : {quadratic(0, 1, -(1 + 0x1p-24)), quadratic(0, 1, -(1 + 3 * 0x1p-24)), quadratic(0, dm, -1e300),
                 quadratic(0, 1e300, -1e-300), quadratic(1, 0, -2), quadratic(94906265.625, -2 * 94906267.0, 94906268.375),
                 quadratic(dm, mx, dm), quadratic(mx, mx, -mx), quadratic(1, 2, 1), quadratic(-dm, 0, dm),
                 quadratic(1, -2, 1 - 0x1p-52), quadratic(0x1p-1000, 0x1p+1000, 0x1p-1000)})
    check_case(c);
  // The plane x = 1 + 2^-53 as a quadric: a tie in f64.
  check_case(graze::Case::of(graze::QuadricCase{{{-1.0, 0, 0}, {1, 0, 0}}, {0, 0, 0, 0, 0, 0, 1, 0, 0, -0x1p-53}}));
  // A tie in f80.
  check_case(graze::Case::of(graze::QuadricCase{{{-1.0, 0, 0}, {1, 0, 0}}, {0, 0, 0, 0, 0, 0, 1, 0, 0, -0x1p-64}}));
}

TEST(MethodsAgree, FilterDecidesMostRoundings) {
  const auto before = ex::filter_stats();
  const auto* g = graze::gen::find_generator("sphere/uniform");
  for (int i = 0; i < 500; ++i) check_case(graze::gen::generate(*g, 2, i));
  const auto after = ex::filter_stats();
  const auto filtered = after.filtered - before.filtered, exact = after.exact - before.exact;
  EXPECT_GT(filtered, 50 * exact + 100);  // ties and zeros only fall through
}

}  // namespace

namespace {

namespace ex = graze::exact;

// Every entry point treats a violated precondition one way: BadInput,
// naming the field.
template <class F>
void expect_bad_input(F f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no BadInput for " << field;
  } catch (const ex::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(OracleInput, EveryEntryPointRefusesBadInputTheSameWay) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_bad_input([&] { ex::sphere({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 1}); }, "ray.d");
  expect_bad_input([&] { ex::sphere({{0, nan, 0}, {0, 0, 1}, {0, 0, 0}, 1}); }, "ray.o");
  expect_bad_input([&] { ex::sphere({{0, 0, 0}, {0, 0, 1}, {0, 0, 0}, 0}); }, "radius");
  expect_bad_input([&] { ex::quadric({{0, 0, 0}, {0, 0, 1}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}); }, "coef");
  expect_bad_input([&] { ex::quadratic(1, INFINITY, 0); }, "coef");
  const std::array<double, 4> zero_normal{0, 0, 0, 1};
  expect_bad_input([&] { ex::polyhedron({{0, 0, 0}, {0, 0, 1}, &zero_normal, 1}); }, "halfspaces");
  expect_bad_input([&] { ex::polyhedron({{0, 0, 0}, {0, 0, 1}, nullptr, 0}); }, "halfspaces");
  const std::array<double, 3> two[2] = {{0, 0, 1}, {1, 0, 1}};
  expect_bad_input([&] { ex::polygon({{0, 0, 0}, {0, 0, 1}, two, 2}); }, "vertices");
  const std::array<double, 3> tri[3] = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  const std::array<long long, 3> out_of_range{0, 1, 3};
  expect_bad_input([&] { ex::mesh({{0, 0, 0}, {0, 0, 1}, tri, 3, &out_of_range, 1}); }, "triangles");
  expect_bad_input([&] { ex::mesh({{0, 0, 0}, {0, 0, 0}, tri, 3, &out_of_range, 1}); }, "ray.d");
}

// What only exact computation can tell is an answer, not a precondition.
TEST(OracleInput, ANonPlanarPolygonIsAnInvalidAnswer) {
  const std::array<double, 3> quad[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0x1p-40}, {0, 1, 0}};
  const auto r = ex::polygon({{0.5, 0.5, -1}, {0, 0, 1}, quad, 4});
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.error.find("not planar"), std::string::npos) << r.error;
}

}  // namespace
