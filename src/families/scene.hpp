// src/families/scene.hpp — the scene family: objects of any ray family
// (each with its own transform) and one ray; which object the ray meets
// first. Its case struct; everything else is in src/families/scene.cpp.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/family.hpp"

namespace graze {

struct SceneCase {
  Ray ray;
  // Cases of ray families; each one's own ray is the scene's (kept equal by
  // the family: object_with_ray).
  std::vector<Case> objects;
  static const Family& family();
};

// The oracle's per-object answers and what they decide.
struct SceneResult {
  std::vector<ExactAnswer> objects;
  int nearest = -1;          // the object met first (−1: none)
  std::vector<int> tied;     // every object met at exactly that t (2 or more: a tie)
  int second = -1;           // the object met next after the first ones, if any
  double gap = std::numeric_limits<double>::quiet_NaN();  // (t_second − t_first) / t_first, to double
};

// An object as the scene's ray meets it: `o` itself when its ray is the
// scene's, else a copy in `scratch` with the ray set.
const Case& object_with_ray(const Case& o, const Ray& r, Case& scratch);

// A scene case of the given objects (each given as a case of its family;
// their rays are replaced by r).
Case scene_of(std::vector<Case> objects, const Ray& r);

// The routine of family f that a scene kit ("naive", "epsilon", "robust")
// runs in type s (nullptr: no such kit), and the first surface point a
// routine's answer gives (t; a solid's exit t1 where it says the origin is
// inside).
const Routine* kit_routine(const std::string& kit, const Family& f, Scalar s);

// A scene case's nearest hit by a kit's routines in type s (its object in
// Answer::object; not applicable for a kit that does not exist). The kits
// are the scene routines' and "mitsuba" (Mitsuba 3's own tests, which no
// scene routine runs).
Answer kit_nearest(const std::string& kit, Scalar s, const Case& scene);
std::optional<long double> surface_t(const Routine& r, const Answer& a);

// A camera: the eye E and a screen of width × height pixels, the pixel
// (i, j) centred at P = corner + (i + ½) right + (j + ½) up (j = 0 the
// bottom row). The pixel ray is E + t (P − E): o = E and d = P − E, each
// component the exact sum corner − E + (i + ½) right + (j + ½) up rounded
// once to nearest (exactly P − E when the numbers allow, as the built-in
// scenes' do).
struct Camera {
  Vec3d eye{}, corner{}, right{}, up{};
  int width = 0, height = 0;
};
Ray pixel_ray(const Camera& cam, int i, int j);

// The built-in scenes `graze render` draws (gen/generators_scene.cpp):
// objects and a camera, the whole scene 2^k from the origin (k ≥ 0) or at
// it (no offset), its coordinates rounded there as a renderer's world
// space holds them.
struct BuiltinScene {
  std::string name, summary;
  std::vector<Case> objects;
  Camera camera;
};
std::vector<std::pair<std::string, std::string>> builtin_scene_names();  // name, summary
std::optional<BuiltinScene> builtin_scene(const std::string& name, std::optional<int> k);

}  // namespace graze
