// campaign/diff.cpp
#include "campaign/diff.hpp"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <stdexcept>

namespace graze {

using nlohmann::json;

std::vector<Condition> parse_conditions(const std::string& expr) {
  std::vector<Condition> out;
  std::size_t start = 0;
  while (start < expr.size()) {
    std::size_t end = expr.find(',', start);
    if (end == std::string::npos) end = expr.size();
    std::string part = expr.substr(start, end - start);
    start = end + 1;
    while (!part.empty() && part.front() == ' ') part.erase(part.begin());
    while (!part.empty() && part.back() == ' ') part.pop_back();
    if (part.empty()) continue;
    Condition c;
    c.text = part;
    const std::size_t p = part.find_first_of("<>=!");
    if (p == std::string::npos || p == 0) throw std::invalid_argument("no comparison in '" + part + "' (e.g. misclassified>0)");
    c.path = part.substr(0, p);
    std::size_t q = p + 1;
    if (q < part.size() && part[q] == '=') ++q;
    c.op = part.substr(p, q - p);
    if (c.op != ">" && c.op != ">=" && c.op != "<" && c.op != "<=" && c.op != "==" && c.op != "!=")
      throw std::invalid_argument("unknown comparison '" + c.op + "' in '" + part + "'");
    std::string v = part.substr(q);
    c.relative = !v.empty() && (v[0] == '+' || v[0] == '-');
    try {
      std::size_t used = 0;
      c.value = std::stod(v, &used);
      if (used != v.size() || !std::isfinite(c.value)) throw std::invalid_argument("");
    } catch (...) {
      throw std::invalid_argument("not a finite number: '" + v + "' in '" + part + "'");
    }
    out.push_back(c);
  }
  return out;
}

namespace {

// The number at a dotted path of a routine's object, if there is one.
bool lookup(const json& r, const std::string& path, double& out) {
  const json* cur = &r;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('.', start);
    if (end == std::string::npos) end = path.size();
    const std::string key = path.substr(start, end - start);
    if (!cur->is_object() || !cur->contains(key)) return false;
    cur = &(*cur)[key];
    start = end + 1;
  }
  if (!cur->is_number()) return false;
  out = cur->get<double>();
  return true;
}

bool holds(double x, const std::string& op, double v) {
  if (op == ">") return x > v;
  if (op == ">=") return x >= v;
  if (op == "<") return x < v;
  if (op == "<=") return x <= v;
  if (op == "==") return x == v;
  return x != v;
}

}  // namespace

namespace {

// The dotted paths of a routine's numbers in a summary ("bits.p99",
// "crack_rate.rate"), for naming the nearest to a mistyped one.
void number_paths(const nlohmann::json& j, const std::string& at, std::vector<std::string>& out) {
  if (j.is_number()) out.push_back(at);
  if (!j.is_object()) return;
  for (const auto& [k, v] : j.items())
    if (k != "worst" && k != "by_grazing" && k != "by_sweep") number_paths(v, at.empty() ? k : at + "." + k, out);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

std::string nearest_path(const nlohmann::json& routine, const std::string& path) {
  std::vector<std::string> paths;
  number_paths(routine, "", paths);
  std::string best;
  std::size_t best_d = path.size() / 2 + 2;  // farther than that is no suggestion
  for (const auto& p : paths)
    if (const std::size_t d = edit_distance(p, path); d < best_d) best = p, best_d = d;
  return best;
}

}  // namespace

DiffResult diff(const json& old_s, const json& new_s, const std::vector<Condition>& conditions, std::ostream& table) {
  DiffResult res;
  std::map<std::string, const json*> old_by_name;
  for (const auto& r : old_s["routines"]) old_by_name[r["routine"].get<std::string>()] = &r;
  char line[512];
  std::snprintf(line, sizeof line, "%-34s %17s %17s %17s %17s\n", "routine", "misclassified", "bits.mean", "bits.p99",
                "bits.max");
  table << line;
  std::vector<bool> seen(conditions.size(), false);
  for (const auto& r : new_s["routines"]) {
    const std::string name = r["routine"].get<std::string>();
    const auto it = old_by_name.find(name);
    const json* o = it == old_by_name.end() ? nullptr : it->second;
    auto cell = [&](const char* path) {
      double n = 0, b = 0;
      lookup(r, path, n);
      if (!o || !lookup(*o, path, b)) return std::string("      new ") + std::to_string(n).substr(0, 7);
      char c[64];
      std::snprintf(c, sizeof c, "%7.4g → %-7.4g", b, n);
      return std::string(c);
    };
    std::snprintf(line, sizeof line, "%-34s %17s %17s %17s %17s\n", name.c_str(), cell("misclassified").c_str(),
                  cell("bits.mean").c_str(), cell("bits.p99").c_str(), cell("bits.max").c_str());
    table << line;
    for (std::size_t ci = 0; ci < conditions.size(); ++ci) {
      const Condition& c = conditions[ci];
      double n = 0, b = 0;
      if (!lookup(r, c.path, n)) continue;
      seen[ci] = true;
      const bool has_baseline = o && lookup(*o, c.path, b);
      // A change is measured against a baseline: a routine new to this run
      // has none, so a relative condition does not apply to it (an absolute
      // one does).
      if (c.relative && !has_baseline) continue;
      const double x = c.relative ? n - b : n;
      if (holds(x, c.op, c.value)) {
        char v[256];
        if (has_baseline)
          std::snprintf(v, sizeof v, "%s: %s = %.6g (was %.6g) meets %s", name.c_str(), c.path.c_str(), n, b,
                        c.text.c_str());
        else
          std::snprintf(v, sizeof v, "%s: %s = %.6g (new: no baseline) meets %s", name.c_str(), c.path.c_str(), n,
                        c.text.c_str());
        res.violations.push_back(v);
      }
    }
  }
  // A gate on a figure no routine has (a typo: 'misclassifed') would pass
  // silently: it is an error instead, naming the nearest path there is.
  for (std::size_t ci = 0; ci < conditions.size(); ++ci)
    if (!seen[ci] && !new_s["routines"].empty()) {
      const std::string near = nearest_path(new_s["routines"][0], conditions[ci].path);
      res.errors.push_back("--fail-if '" + conditions[ci].text + "': no routine has a number at '" +
                           conditions[ci].path + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                           " (see the metrics in docs/reference.md for the paths)");
    }
  return res;
}

}  // namespace graze
