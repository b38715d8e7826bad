// campaign/stats_serialise.cpp — RoutineStats saved by name (format 2), and read back
// from format 2 or from format 1 (graze 0.1: positional counters).
#include <string>

#include "campaign/json_out.hpp"
#include "campaign/stats.hpp"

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

void write_bucket(JsonOut& out, const Bucket& b) {
  out.begin_object().key("counts").begin_object();
  for (const auto& k : kBucketCounters) out.field(k.name, b.*k.field);
  out.end_object().key("bits");
  b.bits.write_state(out);
  out.end_object();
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

void write_worst(JsonOut& out, const std::vector<WorstCase>& v) {
  out.begin_array();
  for (const auto& w : v)
    out.begin_object().field("index", w.index).field("bits", w.bits).field("reason", w.reason).field("item", w.item_json()).end_object();
  out.end_array();
}
std::vector<WorstCase> worst_from(const json& a) {
  std::vector<WorstCase> v;
  for (const auto& w : a)
    v.push_back({w.at("index").get<std::uint64_t>(), w.at("bits").get<double>(), w.at("reason").get<std::string>(),
                 w.at("item"), {}});
  return v;
}

}  // namespace

json RoutineStats::state() const { return json::parse(state_text()); }

std::string RoutineStats::state_text() const {
  JsonOut out;
  out.begin_object().field("format", kStateFormat).key("counts").begin_object();
  for (const Counter& k : kCounters) out.field(k.name, this->*k.field);
  out.end_object();
  if (iteration_max > 0) out.field("iteration_max", iteration_max);
  if (normal_cases > 0) {
    out.key("normal_ulps");
    normal_ulps.write_state(out);
    out.field("normal_angle_max", normal_angle_max);
  }
  out.key("figures").begin_object();
  for (const auto& [name, n] : figures) out.field(name, n);
  out.end_object();
  out.key("errors");
  errors.write_state(out);
  out.key("cancellation");
  cancellation.write_state(out);
  out.key("input_ulps");
  input_ulps.write_state(out);
  if (cost.count() > 0) {
    out.key("cost_ps");
    cost.write_state(out);
  }
  out.key("by_grazing").begin_array();
  for (const auto& [k, b] : by_grazing) {
    out.begin_object().field("side", k.first).field("log2", k.second).key("bucket");
    write_bucket(out, b);
    out.end_object();
  }
  out.end_array().key("by_sweep").begin_array();
  for (const auto& [k, b] : by_sweep) {
    out.begin_object().field("value", k).key("bucket");
    write_bucket(out, b);
    out.end_object();
  }
  out.end_array().field("sweep_name", sweep_name).key("worst_errors");
  write_worst(out, worst_errors);
  out.key("worst_misclassified");
  write_worst(out, worst_misclassified);
  out.end_object();
  return out.take();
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
