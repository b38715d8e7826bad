// src/families/spawn.hpp — the spawn family: a scene, a primary ray and a
// secondary ray to spawn from the routine's own hit (a shadow segment to a
// light, the reflection, the refraction). Its case struct; everything else
// is in src/families/spawn.cpp.
#pragma once

#include "src/families/scene.hpp"

namespace graze {

enum class SpawnKind { shadow, reflect, refract };

struct SpawnCase {
  Case scene;  // a scene case: its objects and the primary ray
  SpawnKind kind = SpawnKind::shadow;
  Vec3d light{};     // shadow: the point light
  double ior = 1.5;  // refract: the objects' index of refraction (outside 1)
  static const Family& family();
};

// The exact answer's detail: the primary ray's (a scene's).
struct SpawnResult {
  ExactAnswer primary;
};

Case spawn_of(Case scene, SpawnKind kind, Vec3d light, double ior = 1.5);

}  // namespace graze
