// fuzz/generators.cpp — the generators of every family, by name.
#include "fuzz/generators.hpp"

#include <deque>
#include <mutex>

namespace graze {

std::optional<gen::Generator> Family::generator_with_argument(const std::string&, std::string&) const {
  return std::nullopt;
}

}  // namespace graze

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
  std::lock_guard<std::mutex> lock(mu);
  for (const auto& g : made)
    if (g.name == name) return &g;
  for (const Family* f : families()) {
    std::string error;
    if (auto g = f->generator_with_argument(name, error)) {
      made.push_back(std::move(*g));
      return &made.back();
    }
    if (!error.empty()) {
      last_error = error;
      return nullptr;
    }
  }
  last_error = "unknown generator '" + name + "' (see 'graze list')";
  return nullptr;
}

Case generate(const Generator& g, std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  Case c = g.make(rng);
  c.id = g.name + ":" + std::to_string(seed) + ":" + std::to_string(index);
  return c;
}

}  // namespace graze::gen
