// gen/generators.cpp — the generators of every family, by name.
#include "gen/generators.hpp"

#include <deque>
#include <mutex>

#include "gen/transforms.hpp"
#include "src/case.hpp"

namespace graze::gen {

namespace {

std::optional<Generator> mesh_with_argument(const std::string& name, std::string& error) {
  const std::string prefix = "mesh/file:";
  if (name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  return mesh_file_generator(name.substr(prefix.size()), error);
}

}  // namespace

const std::vector<FamilyGenerators>& family_generators() {
  static const std::vector<FamilyGenerators> table = {
      {"quadratic", quadratic_generators, nullptr}, {"sphere", sphere_generators, nullptr},
      {"quadric", quadric_generators, nullptr},     {"plane", plane_generators, nullptr},
      {"polygon", polygon_generators, nullptr},     {"mesh", mesh_generators, mesh_with_argument},
      {"polyhedron", polyhedron_generators, nullptr}, {"box", box_generators, nullptr},
      {"point-in-polygon", pip_generators, nullptr},
      {"implicit", implicit_generators, nullptr},
      {"scene", scene_generators, nullptr},         {"spawn", spawn_generators, nullptr},
  };
  return table;
}

const std::vector<Generator>& generators() {
  static const std::vector<Generator> all = [] {
    std::vector<Generator> v;
    for (const Family* f : families())
      for (const auto& fg : family_generators())
        if (f->name() == fg.family)
          for (auto& g : fg.list()) v.push_back(std::move(g));
    return v;
  }();
  return all;
}

namespace {
thread_local std::string last_error;
}

const std::string& generator_error() { return last_error; }

const Generator* find_generator(const std::string& name) {
  last_error.clear();
  for (const auto& g : generators())
    if (g.name == name) return &g;
  static std::mutex mu;
  static std::deque<Generator> made;  // never freed: callers keep pointers
  {
    std::lock_guard<std::mutex> lock(mu);
    for (const auto& g : made)
      if (g.name == name) return &g;
  }
  // Made outside the lock: "base@kind" looks its base up first.
  std::optional<Generator> g;
  std::string error;
  g = transformed_generator(name, error);
  for (const auto& fg : family_generators()) {
    if (g || !error.empty()) break;
    if (fg.with_argument) g = fg.with_argument(name, error);
  }
  if (!g) {
    last_error = !error.empty() ? error : "unknown generator '" + name + "' (see 'graze list')";
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(mu);
  for (const auto& x : made)
    if (x.name == name) return &x;  // another thread made it meanwhile
  made.push_back(std::move(*g));
  return &made.back();
}

Case generate(const Generator& g, std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  Case c = g.make(rng);
  c.id = g.name + ":" + std::to_string(seed) + ":" + std::to_string(index);
  return c;
}

}  // namespace graze::gen
