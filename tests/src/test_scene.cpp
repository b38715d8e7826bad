// Scenes: the nearest object across families and its
// ties (values stated by hand), the case format's errors, and the scene
// routines' wrong_object judgement.
#include <gtest/gtest.h>

#include <cmath>

#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/families/scene.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"
#include "campaign/runner.hpp"

namespace {

using namespace graze;

Case parse(const std::string& line) {
  ParsedLine p = parse_case_line(line, 1);
  EXPECT_TRUE(p.c) << p.error;
  return p.c ? *p.c : Case{};
}
std::string error_of(const std::string& line) { return parse_case_line(line, 7).error; }

const SceneResult& scene(const ExactAnswer& e) { return e.as<SceneResult>(); }

// Two spheres on the axis, the second listed met first by 3 ulps of t: A
// (centre z = 4, r = 1) at t = 3, B (centre z = 4 + 2^-50, r = 1 + 2^-52)
// at t = 3 + 3·2^-52; B listed first, A met first.
TEST(Scene, TheNearestOfTwoSpheresIsDecidedByUlpsOfT) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","center":[0,0,"0x1.0000000000001p+2"],"radius":"0x1.0000000000001p+0"},)"
      R"({"kind":"sphere","center":[0,0,4],"radius":1}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  EXPECT_EQ(e.verdict, "hit");
  EXPECT_FALSE(e.boundary);
  EXPECT_EQ(scene(e).nearest, 1);
  EXPECT_EQ(e.t.f64, 3.0);
  EXPECT_EQ(scene(e).second, 0);
  // 3 + 3·2^-52 is 1.5 ulps above 3: the tie goes to the even 3 + 2^-50.
  EXPECT_EQ(scene(e).objects[0].t.f64, 0x1.8000000000002p+1);
}

// One ulp the other way round: B nearer than A. B's centre z = 4 − 2^-51,
// radius 1: t = 3 − 2^-51 exactly.
TEST(Scene, OneUlpOfTheCentreChangesTheNearestObject) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","center":[0,0,4],"radius":1},)"
      R"({"kind":"sphere","center":[0,0,"0x1.fffffffffffffp+1"],"radius":1}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  EXPECT_EQ(scene(e).nearest, 1);
  EXPECT_EQ(e.t.f64, 0x1.7ffffffffffffp+1);
}

// A sphere and a plane through its near point: a tie at t = 3 (boundary).
TEST(Scene, ASphereAndAPlaneMetAtOneTAreATie) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","center":[0,0,4],"radius":1},)"
      R"({"kind":"plane","plane":[0,0,1,-3]}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  EXPECT_EQ(e.verdict, "tie");
  EXPECT_TRUE(e.boundary);
  EXPECT_EQ(scene(e).tied, (std::vector<int>{0, 1}));
}

// An oblique ray (an irrational t) meets one sphere given twice: as itself,
// and as a half-size model sphere under the scale 2 (its model-path
// quadratic has other integer coefficients): a tie, found by the gcd.
TEST(Scene, OneSphereGivenTwoWaysIsATieAtAnIrrationalT) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[0.25,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","center":[0,0,4],"radius":1},)"
      R"({"kind":"sphere","center":[0,0,2],"radius":0.5,"transform":[2,0,0,0,0,2,0,0,0,0,2,0]}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  EXPECT_EQ(e.verdict, "tie");
  // t = 4 − √(15/16), rounded (Python: float(4 − Decimal(0.9375).sqrt()) at 80 digits).
  EXPECT_EQ(e.t.f64, 0x1.8410853ac2c4ap+1);
}

// A torus's quartic root against a plane's rational t: the plane z = 1.5
// nearer than the torus (R = 2, r = 1 about the origin, axis z) met from
// above at t = 5 − 1 = 4 (rational, at x = 2 on the tube's top: z = 1).
TEST(Scene, ATorusAndAPlaneAreOrderedExactly) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[2,0,5],"d":[0,0,-1]},"objects":[)"
      R"({"kind":"implicit","torus":{"center":[0,0,0],"axis":"z","R":2,"r":1}},)"
      R"({"kind":"plane","plane":[0,0,1,"-0x1.8p+0"]}]})");
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  EXPECT_EQ(scene(e).nearest, 1);
  EXPECT_EQ(e.t.f64, 3.5);
  EXPECT_EQ(scene(e).objects[0].t.f64, 4.0);
}

TEST(Scene, AnObjectsBadFieldIsNamedWithItsIndex) {
  const std::string e = error_of(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[{"kind":"sphere","center":[0,0,4],"radius":1},)"
      R"({"kind":"sphere","center":[0,0,4],"radius":-1}]})");
  EXPECT_NE(e.find("line 7: field \"objects[1].radius\""), std::string::npos) << e;
}

TEST(Scene, AnObjectWithItsOwnRayIsRefused) {
  const std::string e = error_of(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","ray":{"o":[0,0,0],"d":[1,0,0]},"center":[0,0,4],"radius":1}]})");
  EXPECT_NE(e.find("objects[0].ray"), std::string::npos) << e;
}

TEST(Scene, ASceneInASceneAndAnEmptySceneAreRefused) {
  EXPECT_NE(error_of(R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[{"kind":"scene"}]})")
                .find("objects[0].kind"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[]})").find("at least one object"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[{"kind":"quadratic","a":1,"b":2,"c":1}]})")
                .find("objects[0]"),
            std::string::npos);
}

TEST(Scene, ACaseWritesAndReadsBackTheSame) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","center":[0,0,2],"radius":0.5,"transform":[2,0,0,0,0,2,0,0,0,0,2,0]},)"
      R"({"kind":"polygon","vertices":[[-1,-1,5],[1,-1,5],[0,1,5]]}]})");
  const std::string line = to_json_line(c);
  EXPECT_EQ(to_json_line(parse(line)), line);
  const nlohmann::json j = nlohmann::json::parse(line);  // kept: a range over parse(...).at(...) outlives the temporary
  for (const auto& o : j.at("objects")) EXPECT_FALSE(o.contains("ray")) << line;
}

// A renderer's loop that picks the other sphere is a wrong object, counted
// as a misclassification: the naive f32 kit on the one-ulp scene sees both
// spheres rounded to float at one place (a tie: boundary) — so f64 and a
// gap f64 resolves while the routine's answer is forced by hand.
TEST(Scene, AHitOnTheOtherObjectIsAWrongObject) {
  const Case c = parse(
      R"({"kind":"scene","ray":{"o":[0,0,0],"d":[0,0,1]},"objects":[)"
      R"({"kind":"sphere","center":[0,0,5],"radius":1},)"
      R"({"kind":"sphere","center":[0,0,4],"radius":1}]})");
  const Routine* r = find_routine("scene/naive/f64");
  ASSERT_NE(r, nullptr);
  const ExactAnswer e = oracle(c, exact::kAllFormats);
  Answer right = r->run(c);
  EXPECT_EQ(right.object, 1);
  EXPECT_FALSE(judge_answer(*r, c, right, e, exact::Method::integer).misclassified());
  Answer wrong = right;
  wrong.object = 0;
  wrong.t = 4;
  const Outcome o = judge_answer(*r, c, wrong, e, exact::Method::integer);
  EXPECT_TRUE(o.misclassified());
  EXPECT_TRUE(o.has(0));
}

// Every scene generator's cases are valid, and the oracle decides them
// (it never guesses: a throw would fail here).
TEST(Scene, EveryGeneratorsCasesAreDecided) {
  for (const auto& g : gen::generators()) {
    if (g.family != &SceneCase::family()) continue;
    for (int i = 0; i < 300; ++i) {
      const Case c = gen::generate(g, 3, i);
      ASSERT_EQ(validate(c), "") << g.name << " " << i;
      const ExactAnswer e = oracle(c, exact::kAllFormats);
      EXPECT_TRUE(e.valid) << g.name << " " << i << " " << e.error;
    }
  }
}

// The pixel ray of the camera: d = P − E exactly where the numbers allow.
TEST(Scene, APixelRayIsThePixelCentreMinusTheEye) {
  Camera cam;
  cam.eye = {0, 0, -4};
  cam.corner = {-1, -1, 0};
  cam.right = {0.25, 0, 0};
  cam.up = {0, 0.25, 0};
  cam.width = cam.height = 8;
  const Ray r = pixel_ray(cam, 3, 5);
  EXPECT_EQ(r.o, (Vec3d{0, 0, -4}));
  EXPECT_EQ(r.d, (Vec3d{-1 + 3.5 * 0.25, -1 + 5.5 * 0.25, 4}));
  // Rounded once: the exact corner − eye + 4.5·right rounded, where the
  // naive (c − e) + u·r rounds twice to 0x1.e54a50068487ep-1 (values found
  // and rounded with Python's fractions).
  cam.eye = {0x1.63c5ab66b09f0p-1, 0, 0};
  cam.corner = {-0x1.766938372453ep-1, 0, 0};
  cam.right = {0x1.0e1aef0813e26p-1, 0, 0};
  EXPECT_EQ(pixel_ray(cam, 4, 0).d[0], 0x1.e54a50068487dp-1);
}

}  // namespace
