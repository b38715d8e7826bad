// src/families/family_list.cpp — the one list of families. Adding a family is
// one line here (docs/adding-a-family.md).
#include "src/families/box.hpp"
#include "src/families/implicit.hpp"
#include "src/families/mesh.hpp"
#include "src/families/plane.hpp"
#include "src/families/point_in_polygon.hpp"
#include "src/families/polygon.hpp"
#include "src/families/polyhedron.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/quadric.hpp"
#include "src/families/scene.hpp"
#include "src/families/spawn.hpp"
#include "src/families/sphere.hpp"
#include "src/routines.hpp"

namespace graze {

const std::vector<const Family*>& families() {
  static const std::vector<const Family*> all = {
      &QuadraticCase::family(), &SphereCase::family(),  &QuadricCase::family(),
      &PolygonCase::family(),   &MeshCase::family(),    &PolyhedronCase::family(), &BoxCase::family(),
      &PlaneCase::family(),     &ImplicitCase::family(), &SceneCase::family(), &SpawnCase::family(),
      &PointInPolygonCase::family(),
  };
  return all;
}

Answer Family::plugin_call(const graze_routine&, const PluginCase&, PluginScratch&) const {
  Answer a;
  a.fault = "the family has no plugin ABI";
  return a;
}

const std::vector<Figure>& Family::figures() const {
  static const std::vector<Figure> none;
  return none;
}

const Family* find_family(std::string_view name) {
  for (const Family* f : families())
    if (f->name() == name) return f;
  return nullptr;
}

std::string family_names() {
  std::string s;
  const auto& all = families();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) s += i + 1 == all.size() ? " or " : ", ";
    s += all[i]->name();
  }
  return s;
}

}  // namespace graze
