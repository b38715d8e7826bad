// fuzz/generators.hpp — seeded, deterministic case generators, by family.
//
// Case `i` of seed `s` depends on (s, i) alone and is the same on every
// machine (fuzz/rng.hpp). Each case carries its nominal grazing parameter
// (the exact one comes from the oracle) and, where the generator sweeps one,
// its sweep coordinate.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fuzz/rng.hpp"
#include "src/case.hpp"

namespace graze::gen {

struct Generator {
  std::string name;  // family/name
  Kind kind;
  std::string summary;
  std::function<Case(Rng&)> make;
};

const std::vector<Generator>& generators();
std::vector<Generator> polyhedron_generators();  // fuzz/generators_polyhedron.cpp
std::vector<Generator> polygon_generators();     // fuzz/generators_polygon.cpp
const Generator* find_generator(const std::string& name);

// Case `index` of the run with `seed`, with id "<generator>:<seed>:<index>".
Case generate(const Generator& g, std::uint64_t seed, std::uint64_t index);

}  // namespace graze::gen
