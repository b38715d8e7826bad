// fuzz/generators.hpp — seeded, deterministic case generators, by family.
//
// Case `i` of seed `s` depends on (s, i) alone and is the same on every
// machine (fuzz/rng.hpp). Each case carries its nominal grazing parameter
// (the exact one comes from the oracle) and, where the generator sweeps one,
// its sweep coordinate. Each family lists its own (Family::generators).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fuzz/rng.hpp"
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
// A generator by name, including those with an argument ("mesh/file:PATH",
// made once per name); nullptr when there is none, with the reason in
// generator_error() (this thread's last lookup).
const Generator* find_generator(const std::string& name);
const std::string& generator_error();

// Case `index` of the run with `seed`, with id "<generator>:<seed>:<index>".
Case generate(const Generator& g, std::uint64_t seed, std::uint64_t index);

}  // namespace graze::gen
