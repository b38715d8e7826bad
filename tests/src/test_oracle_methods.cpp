// The three exact methods — reference, fast, filtered — give the same
// answer, to the bit, on the cases of every generator (every family, every
// NAME@KIND transform, scenes and spawned rays): verdict, validity, boundary,
// t in every format, roots, the figures (cancellation, grazing), the world
// normal where asked, and each family's own detail (a mesh's contact and
// first triangles, a polyhedron's deciding halfspaces, a scene's nearest).
//
// GRAZE_THREE_WAY_COUNT sets the cases per generator (default 300, so that
// the suite and its sanitized build stay quick); the issue's 10^5 per
// generator is the command in the README ("Benchmarks").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gen/generators.hpp"
#include "gen/transforms.hpp"
#include "src/case.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/scene.hpp"
#include "src/families/spawn.hpp"
#include "campaign/runner.hpp"

namespace {

using namespace graze;

template <class T>
bool same_bits(T a, T b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof(T) == 16 ? 10 : sizeof(T)) == 0;
}
bool same(const exact::Rounded& a, const exact::Rounded& b) {
  return same_bits(a.f32, b.f32) && same_bits(a.f64, b.f64) && same_bits(a.f80, b.f80);
}

std::string differs(const ExactAnswer& a, const ExactAnswer& b);

std::string differs_detail(const ExactAnswer& a, const ExactAnswer& b) {
  if (const auto* x = std::any_cast<exact::MeshResult>(&a.detail)) {
    const auto& y = std::any_cast<const exact::MeshResult&>(b.detail);
    if (x->on != y.on || x->border != y.border || x->crossing != y.crossing || x->triangle != y.triangle ||
        x->first_hits != y.first_hits || x->in_plane != y.in_plane || x->hit != y.hit || x->valid != y.valid)
      return "mesh contact";
  } else if (const auto* x = std::any_cast<exact::PolyhedronResult>(&a.detail)) {
    const auto& y = std::any_cast<const exact::PolyhedronResult&>(b.detail);
    if (x->verdict != y.verdict || x->enter != y.enter || x->leave != y.leave || x->enter_on != y.enter_on ||
        x->leave_on != y.leave_on || x->in_face_plane != y.in_face_plane ||
        x->origin_on_boundary != y.origin_on_boundary || x->has_t1 != y.has_t1 || !same(x->t1, y.t1))
      return "polyhedron halfspaces";
  } else if (const auto* x = std::any_cast<SceneResult>(&a.detail)) {
    const auto& y = std::any_cast<const SceneResult&>(b.detail);
    if (x->nearest != y.nearest || x->tied != y.tied || x->second != y.second || !same_bits(x->gap, y.gap))
      return "scene order";
    if (x->objects.size() != y.objects.size()) return "scene objects";
    for (std::size_t i = 0; i < x->objects.size(); ++i) {
      const std::string d = differs(x->objects[i], y.objects[i]);
      if (!d.empty()) return "object " + std::to_string(i) + ": " + d;
    }
  } else if (const auto* x = std::any_cast<SpawnResult>(&a.detail)) {
    const std::string d = differs(x->primary, std::any_cast<const SpawnResult&>(b.detail).primary);
    if (!d.empty()) return "primary: " + d;
  }
  return "";
}

// Empty when the answers agree; else what differs.
std::string differs(const ExactAnswer& a, const ExactAnswer& b) {
  if (a.valid != b.valid || a.error != b.error) return "validity";
  if (a.verdict != b.verdict) return "verdict " + a.verdict + " vs " + b.verdict;
  if (a.boundary != b.boundary) return "boundary";
  if (a.has_t != b.has_t || (a.has_t && !same(a.t, b.t))) return "t";
  if (a.has_surface != b.has_surface || (a.has_surface && !same(a.surface_t, b.surface_t))) return "surface t";
  if (a.root_count != b.root_count) return "root count";
  for (int i = 0; i < a.root_count; ++i)
    if (!same(a.roots[i], b.roots[i])) return "root " + std::to_string(i);
  if (!same_bits(a.cancellation_bits, b.cancellation_bits)) return "cancellation";
  if (!same_bits(a.grazing, b.grazing)) return "grazing";
  if (a.normal.has_normal != b.normal.has_normal) return "normal present";
  if (a.normal.has_normal)
    for (int k = 0; k < 3; ++k)
      if (!same(a.normal.n[k], b.normal.n[k])) return "normal";
  return differs_detail(a, b);
}

int count_per_generator() {
  const char* v = std::getenv("GRAZE_THREE_WAY_COUNT");
  const int n = v ? std::atoi(v) : 0;
  return n > 0 ? n : 300;
}

// The generators: every plain one and every NAME@KIND of the ray families.
std::vector<std::string> all_generators() {
  std::vector<std::string> names;
  for (const auto& g : gen::generators()) {
    names.push_back(g.name);
    if (g.family->transformable())
      for (int kind = 1; kind <= static_cast<int>(gen::TransformKind::chain); ++kind)
        names.push_back(g.name + "@" + std::string(gen::to_string(static_cast<gen::TransformKind>(kind))));
  }
  return names;
}

// The expression routines' judge (Herbie's quadp and quadm) asks for one
// root by its sign; filtered, it takes the quadratic's proven roots.
TEST(ThreeWayHerbie, EverySignOnEveryQuadraticGeneratorAgreesToTheBit) {
  for (const char* name : {"quadratic/uniform", "quadratic/bitpattern", "quadratic/bitpattern32"}) {
    const auto* g = gen::find_generator(name);
    ASSERT_NE(g, nullptr) << name;
    for (int i = 0; i < 3 * count_per_generator(); ++i) {
      const Case c = gen::generate(*g, 14, static_cast<std::uint64_t>(i));
      const auto& k = c.as<QuadraticCase>().coef;
      if (!std::isfinite(k[0]) || !std::isfinite(k[1]) || !std::isfinite(k[2])) continue;
      for (int sign : {+1, -1}) {
        const auto ref = exact::herbie_quadratic(k[0], k[1], k[2], sign, exact::kAllFormats, exact::Method::reference);
        for (exact::Method m : {exact::Method::integer, exact::Method::filtered}) {
          const auto got = exact::herbie_quadratic(k[0], k[1], k[2], sign, exact::kAllFormats, m);
          ASSERT_EQ(got.has_value(), ref.has_value()) << exact::to_string(m) << " sign " << sign << " on " << to_json_line(c);
          if (ref) {
            ASSERT_TRUE(same(*got, *ref)) << exact::to_string(m) << " sign " << sign << " on " << to_json_line(c);
          }
        }
      }
    }
  }
}

// The expression routines are judged from the family's own exact answer
// where it holds two simple roots (src/families/quadratic.cpp): the outcome
// must be the one against Herbie's value asked of the reference method, for
// every expression routine (both signs, every type, f32 on the inputs
// rounded to f32 as a run judges it) on every quadratic generator.
TEST(ThreeWayHerbie, JudgedFromTheFamilysRootsAsFromTheReferenceValue) {
  int from_roots = 0;
  for (const char* name : {"quadratic/uniform", "quadratic/bitpattern", "quadratic/bitpattern32"}) {
    const auto* g = gen::find_generator(name);
    ASSERT_NE(g, nullptr) << name;
    for (int i = 0; i < count_per_generator(); ++i) {
      const Case c = gen::generate(*g, 14, static_cast<std::uint64_t>(i));
      if (!validate(c).empty()) continue;
      const CaseResult cr = evaluate_case(c, select_routines("quadratic/*"), exact::Method::filtered);
      for (const auto& pr : cr.per_routine) {
        if (pr.routine->shape != Shape::expression) continue;
        const bool f32 = pr.routine->type == Scalar::f32;
        if (f32 && !cr.f32_valid) continue;
        const Case seen = f32 ? rounded_to_float(c) : c;
        const auto& k = seen.as<QuadraticCase>().coef;
        const Outcome want = judge_value(
            pr.routine->type, pr.answer.value,
            exact::herbie_quadratic(k[0], k[1], k[2], pr.routine->param, exact::kAllFormats, exact::Method::reference));
        from_roots += (f32 ? cr.exact32 : cr.exact64).verdict == "two";
        ASSERT_EQ(pr.outcome.cls, want.cls) << pr.routine->name << " on " << to_json_line(c);
        ASSERT_EQ(pr.outcome.has_error, want.has_error) << pr.routine->name << " on " << to_json_line(c);
        ASSERT_EQ(pr.outcome.err.ulps, want.err.ulps) << pr.routine->name << " on " << to_json_line(c);
        if (want.has_error) {
          ASSERT_EQ(pr.outcome.exact_t, want.exact_t) << pr.routine->name << " on " << to_json_line(c);
        }
      }
    }
  }
  EXPECT_GT(from_roots, 0);
}

class ThreeWay : public ::testing::TestWithParam<std::string> {};

// What a run asks of the oracle: every format (a transformed case also its
// world normal), and the f32-rounded inputs in f32.
TEST_P(ThreeWay, ReferenceFastAndFilteredAgreeToTheBit) {
  const auto* g = gen::find_generator(GetParam());
  ASSERT_NE(g, nullptr) << gen::generator_error();
  const int n = count_per_generator() / (g->family->name() == "implicit" || g->family->name() == "scene" ||
                                                 g->family->name() == "spawn"
                                             ? 10
                                             : 1);
  for (int i = 0; i < std::max(n, 10); ++i) {
    const Case c = gen::generate(*g, 14, static_cast<std::uint64_t>(i));
    if (!validate(c).empty()) continue;
    const unsigned formats = exact::kAllFormats | (c.transform ? exact::kNormal : 0u);
    const ExactAnswer ref = oracle(c, formats, exact::Method::reference);
    for (exact::Method m : {exact::Method::integer, exact::Method::filtered}) {
      const std::string d = differs(oracle(c, formats, m), ref);
      ASSERT_EQ(d, "") << exact::to_string(m) << " vs reference on " << to_json_line(c);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryGenerator, ThreeWay, ::testing::ValuesIn(all_generators()), [](const auto& info) {
  std::string n = info.param;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

}  // namespace
