// src/routines.cpp — the routines of every family, by name.
#include "src/routines.hpp"

#include <stdexcept>

#include "src/families/strategies.hpp"

namespace graze {

std::string_view to_string(Scalar s) {
  switch (s) {
    case Scalar::f32: return "f32";
    case Scalar::f64: return "f64";
    case Scalar::f80: return "f80";
  }
  return "?";
}

std::optional<Scalar> scalar_from_string(std::string_view s) {
  for (Scalar x : {Scalar::f32, Scalar::f64, Scalar::f80})
    if (to_string(x) == s) return x;
  return std::nullopt;
}

int format_width(Scalar s) {
  switch (s) {
    case Scalar::f32: return 32;
    case Scalar::f64: return 64;
    case Scalar::f80: return 80;
  }
  return 0;
}

namespace {
std::deque<Routine>& registry() {
  static std::deque<Routine> all = [] {
    std::vector<Routine> v;
    for (const Family* f : families()) {
      const std::size_t first = v.size();
      f->add_routines(v);
      if (f->transformable()) add_strategies(*f, v, first);
    }
    return std::deque<Routine>(std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  }();
  return all;
}
}  // namespace

const std::deque<Routine>& routines() { return registry(); }

void add_routines(std::vector<Routine> rs) {
  for (auto& r : rs) {
    if (find_routine(r.name)) throw std::invalid_argument("a routine named '" + r.name + "' is already registered");
    registry().push_back(std::move(r));
  }
}

std::string fpenv_reason(unsigned bits) {
  std::string s = "fpenv:";
  const char* names[] = {"rounding", "ftz", "daz", "other"};
  bool first = true;
  for (int i = 0; i < 4; ++i)
    if (bits & (1u << i)) {
      if (!first) s += ',';
      s += names[i];
      first = false;
    }
  return s;
}

const Routine* find_routine(std::string_view name) {
  for (const Routine& r : routines())
    if (r.name == name) return &r;
  return nullptr;
}

bool glob_match(std::string_view p, std::string_view s) {
  // Iterative '*' and '?' matching with backtracking to the last star.
  std::size_t pi = 0, si = 0, star = std::string_view::npos, mark = 0;
  while (si < s.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == s[si])) {
      ++pi;
      ++si;
    } else if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = si;
    } else if (star != std::string_view::npos) {
      pi = star + 1;
      si = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

namespace {
// A plugin's routines by the plugin's name alone: 'sphere/mine/*' (or
// 'sphere/mine') also selects sphere/mine.<name>/<type> — a plugin's prefix
// is its name, and built-in variants never contain '.'.
std::string plugin_pattern(std::string_view pat) {
  const auto a = pat.find('/');
  if (a == std::string_view::npos) return {};
  const auto b = pat.find('/', a + 1);
  const std::string_view variant = pat.substr(a + 1, b == std::string_view::npos ? std::string_view::npos : b - a - 1);
  if (variant.empty() || variant.find('.') != std::string_view::npos || variant.find('*') != std::string_view::npos)
    return {};
  std::string p(pat.substr(0, a + 1));
  p += variant;
  p += ".*/";
  p += b == std::string_view::npos ? std::string("*") : std::string(pat.substr(b + 1));
  return p;
}
}  // namespace

std::vector<const Routine*> select_routines(std::string_view patterns) {
  std::vector<const Routine*> out;
  std::size_t start = 0;
  while (start <= patterns.size()) {
    std::size_t end = patterns.find(',', start);
    if (end == std::string_view::npos) end = patterns.size();
    std::string_view pat = patterns.substr(start, end - start);
    while (!pat.empty() && pat.front() == ' ') pat.remove_prefix(1);
    while (!pat.empty() && pat.back() == ' ') pat.remove_suffix(1);
    if (!pat.empty()) {
      bool any = false;
      for (const Routine& r : routines()) {
        // A bare family or family/variant selects every type under it.
        // A transform strategy ("textbook@world") only where the pattern names one.
        const bool strategy = r.variant.find('@') != std::string::npos;
        bool m = (!strategy || pat.find('@') != std::string_view::npos) &&
                 (glob_match(pat, r.name) || glob_match(std::string(pat) + "/*", r.name) ||
                  glob_match(plugin_pattern(pat), r.name));
        if (m) {
          any = true;
          bool dup = false;
          for (const Routine* q : out) dup = dup || q == &r;
          if (!dup) out.push_back(&r);
        }
      }
      if (!any) throw std::invalid_argument("no routine matches '" + std::string(pat) + "' (see 'graze list')");
    }
    start = end + 1;
  }
  if (out.empty()) throw std::invalid_argument("--routines '" + std::string(patterns) + "' names no routine (see 'graze list')");
  return out;
}

bool is_shipped_library(std::string_view plugin_name) {
  // Every adapter in plugins/ and plugins/js (JsAdapters.* checks the latter).
  static constexpr std::string_view kShipped[] = {"embree", "bullet",  "ode",        "cgal",   "osg",
                                                  "three",  "three-mesh-bvh", "babylon", "rapier", "playcanvas",
                                                  "cannon", "manifold", "boost", "geos", "vtk", "open3d", "pip", "turf", "d3-polygon", "robust-pip"};
  for (auto n : kShipped)
    if (n == plugin_name) return true;
  return false;
}

}  // namespace graze
