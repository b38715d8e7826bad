// src/stats_state.cpp — RoutineStats saved by name (format 2), and read back
// from format 2 or from format 1 (graze 0.1: positional counters).
#include <string>

#include "src/stats.hpp"

namespace graze {

namespace {

using nlohmann::json;

std::uint64_t count(const json& obj, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) return 0;  // a counter this state did not have yet
  if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<long long>() >= 0))
    throw StateError(std::string("counter \"") + key + "\" is not a count");
  return it->get<std::uint64_t>();
}

// Format 1's positional list: the eight counters below, then the mesh family's
// three figures, then the two input-rounding counters.
constexpr std::uint64_t RoutineStats::*kFormat1Counts[] = {
    &RoutineStats::cases,     &RoutineStats::strict,     &RoutineStats::boundary,   &RoutineStats::invalid,
    &RoutineStats::false_hit, &RoutineStats::false_miss, &RoutineStats::wrong_root, &RoutineStats::boundary_hits};
constexpr const char* kFormat1Figures[] = {"seam", "crack", "double_hit"};  // c[8], c[9], c[10]
constexpr std::size_t kFormat1Counters = 13, kFormat1BucketCounters = 8;

json bucket_state(const Bucket& b) {
  json c;
  for (const auto& k : kBucketCounters) c[k.name] = b.*k.field;
  return {{"counts", c}, {"bits", b.bits.state()}};
}

Bucket bucket_from(const json& j, int format) {
  Bucket b;
  if (format == 1) {
    const json& c = j.at("c");
    if (!c.is_array() || c.size() != kFormat1BucketCounters)
      throw StateError("a bucket of format 1 with " + std::to_string(c.size()) + " counters, expected 8");
    for (std::size_t i = 0; i < kFormat1BucketCounters; ++i) b.*kBucketCounters[i].field = c.at(i).get<std::uint64_t>();
  } else {
    const json& c = j.at("counts");
    for (const auto& k : kBucketCounters) b.*k.field = count(c, k.name);
  }
  b.bits = Hist::from_state(j.at("bits"));
  return b;
}

json worst_state(const std::vector<WorstCase>& v) {
  json a = json::array();
  for (const auto& w : v) a.push_back({{"index", w.index}, {"bits", w.bits}, {"reason", w.reason}, {"item", w.item}});
  return a;
}
std::vector<WorstCase> worst_from(const json& a) {
  std::vector<WorstCase> v;
  for (const auto& w : a)
    v.push_back({w.at("index").get<std::uint64_t>(), w.at("bits").get<double>(), w.at("reason").get<std::string>(),
                 w.at("item")});
  return v;
}

}  // namespace

json RoutineStats::state() const {
  json j;
  j["format"] = kStateFormat;
  json c;
  for (const Counter& k : kCounters) c[k.name] = this->*k.field;
  j["counts"] = c;
  if (iteration_max > 0) j["iteration_max"] = iteration_max;
  if (normal_cases > 0) {
    j["normal_ulps"] = normal_ulps.state();
    j["normal_angle_max"] = normal_angle_max;
  }
  j["figures"] = figures;
  j["errors"] = errors.state();
  j["cancellation"] = cancellation.state();
  j["input_ulps"] = input_ulps.state();
  if (cost.count() > 0) j["cost_ps"] = cost.state();
  json g = json::array();
  for (const auto& [k, b] : by_grazing) g.push_back({{"side", k.first}, {"log2", k.second}, {"bucket", bucket_state(b)}});
  j["by_grazing"] = g;
  json sw = json::array();
  for (const auto& [k, b] : by_sweep) sw.push_back({{"value", k}, {"bucket", bucket_state(b)}});
  j["by_sweep"] = sw;
  j["sweep_name"] = sweep_name;
  j["worst_errors"] = worst_state(worst_errors);
  j["worst_misclassified"] = worst_state(worst_misclassified);
  return j;
}

RoutineStats RoutineStats::from_state(const json& j) {
  if (!j.is_object()) throw StateError("a routine's state is not a JSON object");
  int format = 1;  // graze 0.1 wrote no format
  if (auto f = j.find("format"); f != j.end()) {
    if (!f->is_number_integer()) throw StateError("a routine's state has a format that is not a number");
    format = f->get<int>();
  }
  if (format != 1 && format != kStateFormat)
    throw StateError("a routine's state of format " + std::to_string(format) + "; this graze reads formats 1 and " +
                     std::to_string(kStateFormat));
  RoutineStats s;
  try {
    if (format == 1) {
      const json& c = j.at("c");
      if (!c.is_array() || c.size() != kFormat1Counters)
        throw StateError("a state of format 1 with " + std::to_string(c.size()) + " counters, expected 13");
      for (int i = 0; i < 8; ++i) s.*kFormat1Counts[i] = c.at(i).get<std::uint64_t>();
      for (int i = 0; i < 3; ++i)
        if (const auto n = c.at(8 + i).get<std::uint64_t>()) s.figures[kFormat1Figures[i]] = n;
      s.input_verdict_changes = c.at(11).get<std::uint64_t>();
      s.input_compared = c.at(12).get<std::uint64_t>();
      for (const auto& e : j.at("by_grazing"))
        s.by_grazing[{e.at(0).get<int>(), e.at(1).get<int>()}] = bucket_from(e.at(2), 1);
      for (const auto& e : j.at("by_sweep")) s.by_sweep[e.at(0).get<double>()] = bucket_from(e.at(1), 1);
    } else {
      const json& c = j.at("counts");
      for (const Counter& k : kCounters) s.*k.field = count(c, k.name);
      for (const auto& [k, v] : j.at("figures").items()) s.figures[k] = v.get<std::uint64_t>();
      for (const auto& e : j.at("by_grazing"))
        s.by_grazing[{e.at("side").get<int>(), e.at("log2").get<int>()}] = bucket_from(e.at("bucket"), 2);
      for (const auto& e : j.at("by_sweep")) s.by_sweep[e.at("value").get<double>()] = bucket_from(e.at("bucket"), 2);
    }
    s.errors = Hist::from_state(j.at("errors"));
    s.cancellation = Hist::from_state(j.at("cancellation"));
    s.input_ulps = Hist::from_state(j.at("input_ulps"));
    if (j.contains("iteration_max")) s.iteration_max = j.at("iteration_max").get<std::uint64_t>();
    if (j.contains("normal_ulps")) s.normal_ulps = Hist::from_state(j.at("normal_ulps"));
    if (j.contains("normal_angle_max")) s.normal_angle_max = j.at("normal_angle_max").get<double>();
    if (j.contains("cost_ps")) s.cost = Hist::from_state(j.at("cost_ps"));  // absent before timing was measured
    s.sweep_name = j.at("sweep_name").get<std::string>();
    s.worst_errors = worst_from(j.at("worst_errors"));
    s.worst_misclassified = worst_from(j.at("worst_misclassified"));
  } catch (const nlohmann::json::exception& e) {
    throw StateError("a routine's state of format " + std::to_string(format) + " is malformed: " + e.what());
  }
  return s;
}

}  // namespace graze
