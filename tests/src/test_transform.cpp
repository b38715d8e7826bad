// Modelling transforms: the case field, and the exact oracle under a
// transform — its two exact paths (model and world) agree, the identity and
// power-of-two scales change nothing they must not, and the world normal is
// the inverse transpose's (values stated by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gen/generators.hpp"
#include "gen/transforms.hpp"
#include "src/case.hpp"
#include "campaign/runner.hpp"

namespace {

using namespace graze;

Case parse(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_TRUE(p.c) << p.error;
  return p.c ? *p.c : Case{};
}

template <class F> bool same_bits(F a, F b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof(F) == 16 ? 10 : sizeof(F)) == 0;
}
bool same(const exact::Rounded& a, const exact::Rounded& b) {
  return same_bits(a.f32, b.f32) && same_bits(a.f64, b.f64) && same_bits(a.f80, b.f80);
}
bool same_figure(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// What the two answers must share: the verdict, boundary, t and the normal.
void expect_same_answer(const ExactAnswer& a, const ExactAnswer& b, const std::string& what) {
  ASSERT_EQ(a.valid, b.valid) << what;
  EXPECT_EQ(a.verdict, b.verdict) << what;
  EXPECT_EQ(a.boundary, b.boundary) << what;
  ASSERT_EQ(a.has_t, b.has_t) << what;
  if (a.has_t) {
    EXPECT_TRUE(same(a.t, b.t)) << what << " t " << a.t.f64 << " vs " << b.t.f64;
  }
  ASSERT_EQ(a.normal.has_normal, b.normal.has_normal) << what;
  if (a.normal.has_normal) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(same(a.normal.n[k], b.normal.n[k])) << what << " normal[" << k << "]";
  }
}

constexpr unsigned kAll = exact::kAllFormats | exact::kNormal;

std::vector<const gen::Generator*> ray_generators() {
  std::vector<const gen::Generator*> v;
  for (const auto& g : gen::generators())
    if (g.family->transformable()) v.push_back(&g);
  return v;
}

}  // namespace

TEST(TransformCases, AreReadCheckedAndWrittenBack) {
  const Case c = parse(R"({"kind":"sphere","ray":{"o":[-10,0,0],"d":[1,0,0]},"center":[0,0,0],"radius":1,)"
                       R"("transform":[2,0,0,0, 0,1,0,0, 0,0,1,"0x1p-3"]})");
  ASSERT_TRUE(c.transform);
  EXPECT_EQ(c.transform->m[11], 0.125);
  const Case back = parse(to_json_line(c));
  ASSERT_TRUE(back.transform);
  EXPECT_EQ(std::memcmp(back.transform->m, c.transform->m, sizeof c.transform->m), 0);
}

TEST(TransformCases, ASingularTransformIsAnErrorNamingTheField) {
  const ParsedLine p = parse_case_line(
      R"({"kind":"sphere","ray":{"o":[-10,0,0],"d":[1,0,0]},"center":[0,0,0],"radius":1,"transform":[1,2,3,0, 2,4,6,0, 0,0,1,0]})", 7);
  EXPECT_EQ(p.error, "line 7: field \"transform\": singular (det A = 0 exactly)");
}

TEST(TransformCases, ANearlySingularTransformIsACase) {
  // det = 2^-1074 · 1 · 1: the smallest subnormal, exactly nonzero.
  const ParsedLine p = parse_case_line(
      R"({"kind":"sphere","ray":{"o":[-10,0,0],"d":[1,0,0]},"center":[0,0,0],"radius":1,"transform":["0x1p-1074",0,0,0, 0,1,0,0, 0,0,1,0]})", 1);
  EXPECT_EQ(p.error, "");
}

TEST(TransformCases, ATransformWithTooFewNumbersIsAnError) {
  const ParsedLine p = parse_case_line(
      R"({"kind":"plane","ray":{"o":[0,0,0],"d":[1,0,0]},"plane":[1,0,0,-1],"transform":[1,0,0]})", 2);
  EXPECT_EQ(p.error, "line 2: field \"transform\": expected 12 numbers, got 3");
}

TEST(TransformCases, AQuadraticTakesNoTransform) {
  const ParsedLine p = parse_case_line(R"({"kind":"quadratic","coef":[1,2,3],"transform":[1,0,0,0,0,1,0,0,0,0,1,0]})", 3);
  EXPECT_EQ(p.error, "line 3: field \"transform\": a quadratic case takes no transform (only the ray families do)");
}

TEST(TransformCases, RoundingToFloatRoundsTheTransform) {
  const Case c = parse(R"({"kind":"plane","ray":{"o":[0,0,0],"d":[1,0,0]},"plane":[1,0,0,-1],)"
                       R"("transform":["0x1.0000000000001p+0",0,0,0, 0,1,0,0, 0,0,1,0]})");
  EXPECT_EQ(rounded_to_float(c).transform->m[0], 1.0);
}

TEST(TransformOracle, TheIdentityChangesNoFigure) {
  for (const auto* g : ray_generators())
    for (int i = 0; i < 12; ++i) {
      const Case c = gen::generate(*g, 5, i);
      Case id = c;
      gen::Rng r(1, 1);
      id.transform = gen::make_transform(gen::TransformKind::identity, r).m;
      const ExactAnswer a = oracle(c, kAll), b = oracle(id, kAll);
      const std::string what = g->name + " " + to_json_line(c);
      expect_same_answer(a, b, what);
      EXPECT_TRUE(same_figure(a.grazing, b.grazing)) << what;
      EXPECT_TRUE(same_figure(a.cancellation_bits, b.cancellation_bits)) << what;
    }
}

// The reference method (rationals and CGAL's Root_of_2 for quadrics, where
// it differs) agrees as well.
TEST(TransformOracle, ModelAndWorldPathsAgreeOnEveryGeneratorAndKind) {
  int compared = 0, hits = 0;
  for (const auto* g : ray_generators())
    for (int kind = 1; kind <= static_cast<int>(gen::TransformKind::chain); ++kind) {
      const auto* w = gen::find_generator(g->name + "@" + std::string(gen::to_string(static_cast<gen::TransformKind>(kind))));
      ASSERT_NE(w, nullptr) << gen::generator_error();
      for (int i = 0; i < 16; ++i) {
        const Case c = gen::generate(*w, 6, i);
        ASSERT_EQ(validate(c), "") << to_json_line(c);
        const ExactAnswer model = oracle(c, kAll), world = oracle(c, kAll | exact::kWorldPath);
        expect_same_answer(model, world, w->name + " " + to_json_line(c));
        expect_same_answer(model, oracle(c, kAll, exact::Method::reference), "reference " + w->name + " " + to_json_line(c));
        ++compared;
        hits += model.has_t;
      }
    }
  EXPECT_GT(compared, 3000);
  EXPECT_GT(hits, compared / 5);  // not a test of misses only
}

TEST(TransformOracle, APowerOfTwoScaleOfTheWholeSceneKeepsTExactly) {
  // The model object under M = 2^k I seen by the ray 2^k o + t 2^k d is the
  // untransformed case scaled by 2^k: the same t, bit for bit.
  for (const auto* g : ray_generators())
    for (int i = 0; i < 8; ++i) {
      const Case c = gen::generate(*g, 7, i);
      for (int k : {-40, -3, 1, 17, 60}) {
        Case s = c;
        Ray& r = *s.family->ray(s);
        bool finite = true;
        for (int a = 0; a < 3; ++a) {
          r.o[a] = std::ldexp(r.o[a], k), r.d[a] = std::ldexp(r.d[a], k);
          finite = finite && std::isfinite(r.o[a]) && std::isfinite(r.d[a]) && (r.o[a] == 0 || std::fabs(r.o[a]) > 0x1p-1000) &&
                   (r.d[a] == 0 || std::fabs(r.d[a]) > 0x1p-1000);
        }
        if (!finite) continue;  // the scaled ray must stay exact
        exact::Affine m{};
        m.m[0] = m.m[5] = m.m[10] = std::ldexp(1.0, k);
        s.transform = m;
        const ExactAnswer a = oracle(c, kAll), b = oracle(s, kAll);
        expect_same_answer(a, b, g->name + " k=" + std::to_string(k) + " " + to_json_line(c));
      }
    }
}

TEST(TransformOracle, ThePlaneNormalUnderDiag211IsTheInverseTransposeOne) {
  // x + y = 2 with normal (1, 1, 0); under diag(2, 1, 1) the world plane is
  // x/2 + y = 2, normal A⁻ᵀ(1, 1, 0) = (1/2, 1, 0) ∝ (1, 2, 0)/√5. Rounded
  // by hand (60 digits): 1/√5 = 0x1.c9f25c5bfedd9p-2, 2/√5 = 0x1.c9f25c5bfedd9p-1.
  const Case c = parse(R"({"kind":"plane","ray":{"o":[0,0,0],"d":[1,1,0]},"plane":[1,1,0,-2],"transform":[2,0,0,0, 0,1,0,0, 0,0,1,0]})");
  for (unsigned path : {0u, unsigned(exact::kWorldPath)}) {
    const ExactAnswer e = oracle(c, kAll | path);
    ASSERT_TRUE(e.normal.has_normal);
    EXPECT_EQ(e.normal.n[0].f64, 0x1.c9f25c5bfedd9p-2);
    EXPECT_EQ(e.normal.n[1].f64, 0x1.c9f25c5bfedd9p-1);
    EXPECT_EQ(e.normal.n[2].f64, 0.0);
    EXPECT_EQ(e.t.f64, 4.0 / 3.0);  // t/2 + t = 2
  }
}

TEST(TransformOracle, TheSphereNormalUnderDiag211IsTheInverseTransposeOne) {
  // The unit sphere under diag(2, 1, 1): x²/4 + y² + z² = 1. The ray y = 3/5
  // from x = −10 meets it at x = −8/5 (t = 42/5), the model point
  // (−4/5, 3/5, 0), whose normal (−4/5, 3/5, 0) maps to (−2/5, 3/5, 0) ∝
  // (−2, 3, 0)/√13: −2/√13 = −0x1.1c01aa03be896p-1, 3/√13 = 0x1.aa027f059dce1p-1.
  // 3/5 is not a double: the ray is at y = 0x1.3333333333333p-1, which
  // moves the answer by far less than the last place of neither.
  const Case c = parse(R"({"kind":"sphere","ray":{"o":[-10,0.6,0],"d":[1,0,0]},"center":[0,0,0],"radius":1,"transform":[2,0,0,0, 0,1,0,0, 0,0,1,0]})");
  for (unsigned path : {0u, unsigned(exact::kWorldPath)}) {
    const ExactAnswer e = oracle(c, kAll | path);
    ASSERT_TRUE(e.normal.has_normal);
    EXPECT_NEAR(e.normal.n[0].f64, -0x1.1c01aa03be896p-1, 0x1p-48);
    EXPECT_NEAR(e.normal.n[1].f64, 0x1.aa027f059dce1p-1, 0x1p-48);
    EXPECT_EQ(e.normal.n[2].f64, 0.0);
    EXPECT_NEAR(e.t.f64, 8.4, 1e-13);
  }
}

TEST(TransformOracle, TheUntransformedSphereNormalIsCorrectlyRounded) {
  // The unit sphere and the ray y = 3/4 from x = −10: the hit
  // (−√7/4, 3/4, 0) has the normal (−√7/4, 3/4, 0), whose components round
  // to −0x1.52a7fa9d2f8eap-1 (√7/4 to 60 digits, by hand) and 0.75.
  const Case c = parse(R"({"kind":"sphere","ray":{"o":[-10,0.75,0],"d":[1,0,0]},"center":[0,0,0],"radius":1})");
  const ExactAnswer e = oracle(c, kAll);
  ASSERT_TRUE(e.normal.has_normal);
  EXPECT_EQ(e.normal.n[0].f64, -0x1.52a7fa9d2f8eap-1);
  EXPECT_EQ(e.normal.n[1].f64, 0.75);
  EXPECT_EQ(e.normal.n[1].f32, 0.75f);
}

TEST(TransformOracle, AMirrorKeepsTheInverseTransposeNormal) {
  // The triangle z = 0 wound counter-clockwise (normal +z) under z ↦ 1 − 3z:
  // A⁻ᵀ(0, 0, 1) = (0, 0, −1/3): the normal is −z on both paths, though the
  // mirrored triangle's winding gives +z in world space.
  const Case c = parse(R"({"kind":"polygon","ray":{"o":[0.2,0.2,5],"d":[0,0,-1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]],"transform":[1,0,0,0, 0,1,0,0, 0,0,-3,1]})");
  for (unsigned path : {0u, unsigned(exact::kWorldPath)}) {
    const ExactAnswer e = oracle(c, kAll | path);
    ASSERT_TRUE(e.normal.has_normal);
    EXPECT_EQ(e.normal.n[2].f64, -1.0);
    EXPECT_EQ(e.t.f64, 4.0);
  }
}

// The model strategy's normal, on cases it hits right, is the exact normal
// to far better than 10⁻⁶ rad on well-conditioned transforms (rotations),
// in every family that forms one: the two normals are one convention. (A
// hit near an edge may go to the neighbouring face, whose normal it then
// has: a mesh's hit on another triangle is left out, and a polyhedron's
// near an edge, where the nearly tied faces' order is a rounding, may miss
// by a face in at most 5% of its judged cases.)
TEST(TransformStrategies, TheModelNormalMatchesTheExactOneUnderRotations) {
  const char* gens[] = {"sphere/uniform", "quadric/uniform", "plane/uniform", "polygon/uniform",
                        "mesh/seams",     "polyhedron/uniform", "implicit/torus-uniform"};
  for (const char* name : gens) {
    const auto* g = gen::find_generator(std::string(name) + "@rotation");
    ASSERT_NE(g, nullptr);
    const std::string fam = std::string(name).substr(0, std::string(name).find('/'));
    const Routine* r = nullptr;
    for (const Routine& x : routines())
      if (x.family == g->family && x.type == Scalar::f64 && x.variant.find('@') == std::string::npos && !r) r = &x;
    ASSERT_NE(r, nullptr);
    int judged = 0, off = 0;
    for (int i = 0; i < 200; ++i) {
      const Case c = gen::generate(*g, 8, i);
      const CaseResult cr = evaluate_case(c, {r}, exact::Method::integer);
      const Outcome& o = cr.per_routine[0].outcome;
      if (!o.has_normal) continue;
      if (fam == "mesh" && cr.per_routine[0].answer.triangle != cr.exact64.as<exact::MeshResult>().triangle) continue;
      ++judged;
      if (fam == "polyhedron" && o.normal_angle >= 1e-6) {
        ++off;
        continue;
      }
      EXPECT_LT(o.normal_angle, 1e-6) << r->name << " " << to_json_line(c);
      EXPECT_FALSE(o.normal_flipped) << r->name << " " << to_json_line(c);
    }
    if (fam != "implicit") {
      EXPECT_GT(judged, 10) << name;
    }
    EXPECT_LE(off * 20, judged) << name;
  }
}

namespace {
const Routine& routine(const std::string& name) {
  const Routine* r = find_routine(name);
  EXPECT_NE(r, nullptr) << name;
  return *r;
}
}  // namespace

TEST(TransformStrategies, UnderDiag211TheMatrixNormalMissesBy36Point87Degrees) {
  // x + y = 2, normal (1, 1, 0)/√2, under diag(2, 1, 1). The right world
  // normal is A⁻ᵀ n ∝ (1, 2, 0); the matrix gives A n ∝ (2, 1, 0). The angle
  // between (1, 2) and (2, 1): cos = 4/5, acos(4/5) = 0.6435011087932844 rad
  // = 36.8699°, by hand.
  const Case c = parse(R"({"kind":"plane","ray":{"o":[0,0,0],"d":[1,1,0]},"plane":[1,1,0,-2],"transform":[2,0,0,0, 0,1,0,0, 0,0,1,0]})");
  const Routine& right = routine("plane/textbook/f64");
  const Routine& wrong = routine("plane/textbook@normal-matrix/f64");
  const CaseResult cr = evaluate_case(c, {&right, &wrong}, exact::Method::integer);
  const Outcome& a = cr.per_routine[0].outcome;
  const Outcome& b = cr.per_routine[1].outcome;
  ASSERT_TRUE(a.has_normal);
  ASSERT_TRUE(b.has_normal);
  EXPECT_LE(a.normal_ulps, 4.0);
  EXPECT_NEAR(b.normal_angle, 0.6435011087932844, 1e-12);
  EXPECT_FALSE(b.normal_flipped);  // wrong, but on the same side
}

TEST(TransformStrategies, TheIdentityChangesNoRoutinesAnswer) {
  // Under the identity, every strategy but the normalising ones maps the
  // ray and the object exactly (x·1 + y·0 + z·0 = x), so each routine
  // answers what it answers on the untransformed case, bit for bit — but
  // for a −0 coordinate, which x + 0 turns into +0: mesh/seams gives rays
  // with −0 direction components, to which the BVH routines' slab tests
  // answer otherwise than to +0 (1/−0 = −∞), so those cases are left out.
  const char* gens[] = {"sphere/grazing", "quadric/grazing", "plane/near-parallel", "polygon/edges",
                        "mesh/seams",     "polyhedron/edges", "implicit/torus-silhouette"};
  for (const char* name : gens) {
    const auto* g = gen::find_generator(name);
    ASSERT_NE(g, nullptr);
    std::vector<const Routine*> plain, strategies;
    for (const Routine& r : routines()) {
      if (r.family != g->family || r.type == Scalar::f80) continue;
      const bool normalising = r.variant.find("@model-normalized") != std::string::npos;
      if (r.variant.find('@') == std::string::npos) plain.push_back(&r);
      else if (!normalising) strategies.push_back(&r);
    }
    for (int i = 0; i < 30; ++i) {
      const Case c = gen::generate(*g, 9, i);
      if (to_json_line(c).find("\"-0x0p+0\"") != std::string::npos) continue;
      Case id = c;
      gen::Rng rng(1, 1);
      id.transform = gen::make_transform(gen::TransformKind::identity, rng).m;
      for (const Routine* r : plain) {
        const Answer a = r->run(c), b = r->run(id);
        ASSERT_EQ(a.hit, b.hit) << r->name << " " << to_json_line(c);
        if (a.hit) {
          EXPECT_TRUE(same_bits(a.t, b.t)) << r->name << " " << to_json_line(c);
        }
        const std::string base = r->variant;
        for (const Routine* s : strategies) {
          if (s->type != r->type || s->variant.rfind(base + "@", 0) != 0) continue;
          const Answer x = s->run(id);
          if (!x.applicable) continue;
          ASSERT_EQ(a.hit, x.hit) << s->name << " " << to_json_line(c);
          if (a.hit) {
            EXPECT_TRUE(same_bits(a.t, x.t)) << s->name << " " << to_json_line(c);
          }
        }
      }
    }
  }
}

TEST(TransformStrategies, NormalizingWithoutRescalingGetsTWrongByTheModelLength) {
  // The unit sphere under a uniform scale by 4, the ray from x = −10 along
  // +x: the world hit is at x = −4, t = 6. In model space d' = (1/4, 0, 0):
  // normalised, the model t is 6/4 = 1.5, which the bug reports as is.
  const Case c = parse(R"({"kind":"sphere","ray":{"o":[-10,0,0],"d":[1,0,0]},"center":[0,0,0],"radius":1,"transform":[4,0,0,0, 0,4,0,0, 0,0,4,0]})");
  EXPECT_EQ(routine("sphere/textbook/f64").run(c).t, 6.0L);
  EXPECT_EQ(routine("sphere/textbook@model-normalized/f64").run(c).t, 6.0L);
  EXPECT_EQ(routine("sphere/textbook@model-normalized-bug/f64").run(c).t, 1.5L);
  EXPECT_EQ(routine("sphere/as-quadric@world/f64").run(c).t, 6.0L);
}

TEST(TransformStrategies, StrategiesDoNotApplyWithoutATransform) {
  const Case c = parse(R"({"kind":"sphere","ray":{"o":[-10,0,0],"d":[1,0,0]},"center":[0,0,0],"radius":1})");
  EXPECT_FALSE(routine("sphere/textbook@model-inverse/f64").run(c).applicable);
  EXPECT_FALSE(routine("sphere/as-quadric@world/f64").run(c).applicable);
  EXPECT_EQ(find_routine("sphere/textbook@world/f64"), nullptr);  // a sphere routine takes no quadric
}

TEST(TransformStrategies, AMatrixSingularInFloatIsNotApplicableThere) {
  // det = 2^-40 in double; rounded to float, 1 + 2^-40 is 1 and the matrix
  // is singular: the f32 routine that stores the exact inverse has none to
  // store (it threw, ending a campaign in its timing pass).
  const Case c = parse(R"({"kind":"sphere","ray":{"o":[-10,0,0],"d":[1,0,0]},"center":[0,0,0],"radius":1,)"
                       R"("transform":[1,1,0,0, 1,"0x1.0000000001p+0",0,0, 0,0,1,0]})");
  EXPECT_FALSE(routine("sphere/textbook@model-inverse/f32").run(c).applicable);
  EXPECT_TRUE(routine("sphere/textbook@model-inverse/f64").run(c).applicable);
  EXPECT_NE(validate(rounded_to_float(c)), "");
}

TEST(TransformOracle, AnImplicitSphereHasTheQuadricsNormal) {
  // The same surface in two families, whose oracles share no code for the
  // normal: x² + y² + z² − r² (integer r) as monomials and as a quadric,
  // under rotations and shears. Both round the same exact unit normal.
  gen::Rng rng(11, 0);
  int hits = 0;
  for (int i = 0; i < 60; ++i) {
    const int r = static_cast<int>(rng.range(1, 3));
    const auto o = rng.in_ball3();
    const auto d = rng.unit3();
    const auto M = gen::make_transform(i % 2 ? gen::TransformKind::rotation : gen::TransformKind::shear, rng).m;
    nlohmann::json ray = {{"o", {-4 * d[0] + o[0], -4 * d[1] + o[1], -4 * d[2] + o[2]}}, {"d", {d[0], d[1], d[2]}}};
    nlohmann::json m = nlohmann::json::array();
    for (double x : M.m) m.push_back(x);
    nlohmann::json imp = {{"kind", "implicit"}, {"ray", ray}, {"transform", m},
                          {"terms", {{1, 2, 0, 0}, {1, 0, 2, 0}, {1, 0, 0, 2}, {-r * r, 0, 0, 0}}},
                          {"bound", {{"center", {0, 0, 0}}, {"radius", r}}}};
    nlohmann::json quad = {{"kind", "quadric"}, {"ray", ray}, {"transform", m},
                           {"coef", {1, 0, 0, 1, 0, 1, 0, 0, 0, -r * r}}};
    const ExactAnswer a = oracle(parse(imp.dump()), kAll), b = oracle(parse(quad.dump()), kAll);
    expect_same_answer(a, b, imp.dump());
    hits += a.normal.has_normal;
  }
  EXPECT_GT(hits, 20);
}

// The regression of a slow path the libFuzzer transform harness found: a
// torus under a transform, met tangentially (double roots) where its world
// normal is (0, 0, 1), two components exactly zero. Each zero component was
// decided only after 256 bisections per comparison, on an interval every
// call narrowed further (43 s for the two paths). Both paths agree, and the
// normal is there.
TEST(TransformOracle, AZeroNormalComponentAtATangentTorusRootIsDecided) {
  const Case c = parse(
      R"({"kind":"implicit","ray":{"d":["0x0p+0","0x1p-12","0x0p+0"],"o":["-0x1.4p-9","0x0p+0","0x1p-13"]},)"
      R"("torus":{"R":"0x1p+1","axis":"x","center":["0x0p+0","0x0p+0","0x0p+0"],"r":"0x1p+0"},)"
      R"("transform":["0x1p-12","0x0p+0","0x1.ff8p+7","0x0p+0","0x1.801p+9","0x1p+3","0x1.fe8p-9","0x1.fep-9",)"
      R"("0x1p-13","0x0p+0","0x0p+0","0x0p+0"]})");
  const unsigned all = exact::kAllFormats | exact::kNormal;
  const ExactAnswer model = oracle(c, all), world = oracle(c, all | exact::kWorldPath);
  EXPECT_EQ(model.verdict, "tangent");
  expect_same_answer(model, world, "tangent torus");
  ASSERT_TRUE(model.normal.has_normal);
  EXPECT_EQ(model.normal.n[0].f64, 0.0);
  EXPECT_EQ(model.normal.n[1].f64, 0.0);
}
