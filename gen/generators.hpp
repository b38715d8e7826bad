// gen/generators.hpp — seeded, deterministic case generators, by family.
//
// Case `i` of seed `s` depends on (s, i) alone and is the same on every
// machine (gen/rng.hpp). Each case carries its nominal grazing parameter
// (the exact one comes from the oracle) and, where the generator sweeps one,
// its sweep coordinate. The generators register under their family's name
// here, on the generation side: a family knows no generator.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gen/rng.hpp"
#include "src/family.hpp"

namespace graze::gen {

struct Generator {
  std::string name;  // family/name
  const Family* family = nullptr;
  std::string summary;
  std::function<Case(Rng&)> make;
};

// Every family's generators, in the families' order.
const std::vector<Generator>& generators();

// Each family's generators (gen/generators_FAMILY.cpp), and the generators
// with an argument in their name, made on demand ("mesh/file:PATH": nullopt
// when the name is not the family's; a problem, such as a file that does
// not read, in `error`).
std::vector<Generator> quadratic_generators();   // gen/generators_quadric.cpp
std::vector<Generator> sphere_generators();      // gen/generators_quadric.cpp
std::vector<Generator> quadric_generators();     // gen/generators_quadric.cpp
std::vector<Generator> plane_generators();       // gen/generators_plane.cpp
std::vector<Generator> polygon_generators();     // gen/generators_polygon.cpp
std::vector<Generator> mesh_generators();        // gen/generators_polygon.cpp
std::vector<Generator> polyhedron_generators();  // gen/generators_polyhedron.cpp
std::vector<Generator> box_generators();         // gen/generators_box.cpp
std::vector<Generator> pip_generators();         // gen/generators_pip.cpp
std::vector<Generator> implicit_generators();    // gen/generators_implicit.cpp
std::vector<Generator> scene_generators();       // gen/generators_scene.cpp
std::vector<Generator> spawn_generators();       // gen/generators_scene.cpp
// mesh/file:PATH — the user's mesh (OFF, PLY, OBJ).
std::optional<Generator> mesh_file_generator(const std::string& path, std::string& error);

struct FamilyGenerators {
  const char* family;  // Family::name()
  std::vector<Generator> (*list)();
  std::optional<Generator> (*with_argument)(const std::string& name, std::string& error);  // or nullptr
};
// The registrations, one line a family (gen/generators.cpp).
const std::vector<FamilyGenerators>& family_generators();
// A generator by name, including those with an argument ("mesh/file:PATH",
// made once per name); nullptr when there is none, with the reason in
// generator_error() (this thread's last lookup).
const Generator* find_generator(const std::string& name);
const std::string& generator_error();

// Case `index` of the run with `seed`, with id "<generator>:<seed>:<index>".
Case generate(const Generator& g, std::uint64_t seed, std::uint64_t index);

}  // namespace graze::gen
