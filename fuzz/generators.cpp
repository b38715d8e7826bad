// fuzz/generators.cpp — the generators of every family, by name.
#include "fuzz/generators.hpp"

namespace graze::gen {

const std::vector<Generator>& generators() {
  static const std::vector<Generator> all = [] {
    std::vector<Generator> v;
    for (const Family* f : families())
      for (auto& g : f->generators()) v.push_back(std::move(g));
    return v;
  }();
  return all;
}

const Generator* find_generator(const std::string& name) {
  for (const auto& g : generators())
    if (g.name == name) return &g;
  return nullptr;
}

Case generate(const Generator& g, std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  Case c = g.make(rng);
  c.id = g.name + ":" + std::to_string(seed) + ":" + std::to_string(index);
  return c;
}

}  // namespace graze::gen
