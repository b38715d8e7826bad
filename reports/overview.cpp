// reports/overview.cpp — the first screen, the tidy table and the
// comparison of two campaigns (reports/overview.hpp).
#include "reports/overview.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "src/family.hpp"
#include "src/reasons.hpp"
#include "campaign/reproducers.hpp"
#include "campaign/stats.hpp"

namespace graze {

using nlohmann::json;

namespace {

std::uint64_t u64(const json& j, const char* k) {
  auto it = j.find(k);
  return it != j.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : 0;
}
double num(const json& j, const char* k, double otherwise = 0) {
  auto it = j.find(k);
  return it != j.end() && it->is_number() ? it->get<double>() : otherwise;
}
std::string str(const json& j, const char* k) {
  auto it = j.find(k);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}
double rate(const json& r) { return r.contains("misclassified_rate") ? num(r["misclassified_rate"], "rate") : 0; }
double mean_bits(const json& r) { return r.contains("bits") ? num(r["bits"], "mean") : 0; }
double max_bits(const json& r) { return r.contains("bits") ? num(r["bits"], "max") : 0; }

}  // namespace

double ns_per_case(const json& summary, const std::string& routine) {
  if (!summary.contains("timing") || !summary["timing"].is_object()) return NAN;
  const json& t = summary["timing"];
  if (!t.contains("routines") || !t["routines"].is_object() || !t["routines"].contains(routine)) return NAN;
  return num(t["routines"][routine], "ns_per_case", NAN);
}

namespace {

std::size_t family_order(const std::string& name) {
  const auto& fs = families();
  for (std::size_t i = 0; i < fs.size(); ++i)
    if (fs[i]->name() == name) return i;
  return fs.size();
}

}  // namespace

std::pair<double, double> hardness(const json& campaign) {
  double worst = 0, bits = 0;
  for (const auto& r : campaign["summary"]["routines"]) {
    worst = std::max(worst, rate(r));
    bits = std::max(bits, mean_bits(r));
  }
  return {worst, bits};
}

std::pair<std::uint64_t, std::uint64_t> hardness_counts(const json& campaign) {
  double worst = -1;
  std::pair<std::uint64_t, std::uint64_t> out{0, 0};
  for (const auto& r : campaign["summary"]["routines"])
    if (u64(r, "strict") > 0 && rate(r) > worst) {
      worst = rate(r);
      out = {u64(r, "misclassified"), u64(r, "strict")};
    }
  return out;
}

std::string counted_rate(std::uint64_t k, std::uint64_t n) {
  if (n == 0) return "no case judged";
  char b[96];
  std::snprintf(b, sizeof b, "%.3g%% (%llu of %llu%s)", 100.0 * static_cast<double>(k) / static_cast<double>(n),
                static_cast<unsigned long long>(k), static_cast<unsigned long long>(n), n < 30 ? ", few cases" : "");
  return b;
}

std::vector<FamilyOverview> overview(const json& report) {
  std::map<std::string, FamilyOverview> by_family;
  std::map<std::string, std::map<std::string, RoutineOverview>> rows;
  // Per campaign, the routines that judged a case.
  std::vector<std::set<std::string>> judged(report["campaigns"].size());
  const json& cs = report["campaigns"];
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const json& c = cs[i];
    const std::string gen = str(c, "generator");
    std::string fam;
    for (const auto& r : c["summary"]["routines"]) {
      fam = str(r, "family");
      // Transform strategies ("textbook@world") are compared in their
      // campaigns' own tables; the ranking is of the routines.
      if (str(r, "variant").find('@') != std::string::npos) continue;
      RoutineOverview& o = rows[fam][str(r, "routine")];
      o.routine = str(r, "routine");
      o.family = fam;
      o.cases += u64(r, "cases");
      o.strict += u64(r, "strict");
      if (u64(r, "strict") > 0) judged[i].insert(o.routine);
      const std::uint64_t mis = u64(r, "misclassified");
      o.misclassified += mis;
      o.crashes += u64(r, "crashes");
      o.timeouts += u64(r, "timeouts");
      if (mis > 0) {
        o.failing_generators.push_back(gen);
        if (rate(r) > o.worst_rate) {
          o.worst_rate = rate(r);
          o.worst_generator = gen;
        }
      }
      if (o.max_bits_generator.empty() || max_bits(r) > o.max_bits) {
        o.max_bits = max_bits(r);
        o.max_bits_generator = gen;
      }
      // Not under a transform, where the strategy's own machinery (a copy
      // of the case, M⁻¹) is most of a fast routine's time.
      if (const double ns = gen.find('@') == std::string::npos ? ns_per_case(c["summary"], o.routine) : NAN; !std::isnan(ns))
        // The campaigns' medians, combined as the slowest (the cost on the hardest inputs).
        o.ns_per_case = std::isnan(o.ns_per_case) ? ns : std::max(o.ns_per_case, ns);
    }
    if (!fam.empty()) {
      by_family[fam].family = fam;
      by_family[fam].campaigns.push_back(i);
    }
  }
  // The most telling finding per routine: the highest-ranked reason, then the most bits.
  std::map<std::string, const json*> best;
  for (const auto& f : report["findings"]) {
    const std::string r = str(f, "routine");
    auto it = best.find(r);
    auto key = [](const json& x) { return std::make_pair(reason_rank(str(x, "reason")), -num(x, "bits")); };
    if (it == best.end() || key(f) < key(*it->second)) best[r] = &f;
  }
  std::vector<FamilyOverview> out;
  for (auto& [fam, fo] : by_family) {
    for (auto& [name, o] : rows[fam]) {
      if (auto it = best.find(name); it != best.end()) o.finding = str(*it->second, "id");
      for (std::size_t i : fo.campaigns)
        if (!judged[i].empty() && !judged[i].count(name)) o.not_run.push_back(str(cs[i], "generator"));
      fo.routines.push_back(std::move(o));
    }
    // Routines that ran every generator first: a rate over fewer cases is
    // not compared with one over all of them.
    std::stable_sort(fo.routines.begin(), fo.routines.end(), [](const RoutineOverview& a, const RoutineOverview& b) {
      if (a.not_run.empty() != b.not_run.empty()) return a.not_run.empty();
      const double ra = a.strict ? double(a.misclassified) / a.strict : 0, rb = b.strict ? double(b.misclassified) / b.strict : 0;
      if (a.crashes + a.timeouts != b.crashes + b.timeouts) return a.crashes + a.timeouts < b.crashes + b.timeouts;
      if (ra != rb) return ra < rb;
      if (a.max_bits != b.max_bits) return a.max_bits < b.max_bits;
      return a.routine < b.routine;
    });
    std::stable_sort(fo.campaigns.begin(), fo.campaigns.end(),
                     [&](std::size_t a, std::size_t b) { return hardness(cs[a]) > hardness(cs[b]); });
    out.push_back(std::move(fo));
  }
  std::stable_sort(out.begin(), out.end(), [](const FamilyOverview& a, const FamilyOverview& b) {
    const auto oa = family_order(a.family), ob = family_order(b.family);
    return oa != ob ? oa < ob : a.family < b.family;
  });
  return out;
}

std::vector<FailureMode> failure_modes(const json& report) {
  // A report made by report_json counted them over every finding, before it
  // kept only the findings it shows.
  if (report.contains("failure_modes") && report["failure_modes"].is_array()) {
    std::vector<FailureMode> out;
    for (const auto& m : report["failure_modes"]) {
      FailureMode f;
      f.family = str(m, "family"), f.variant = str(m, "variant"), f.reason = str(m, "reason");
      for (const char* k : {"routines", "generators"})
        if (m.contains(k) && m[k].is_array())
          for (const auto& x : m[k])
            if (x.is_string()) (std::string(k) == "routines" ? f.routines : f.generators).push_back(x.get<std::string>());
      f.findings = u64(m, "findings");
      f.example = m.contains("example") && m["example"].is_object() ? m["example"] : json::object();
      out.push_back(std::move(f));
    }
    return out;
  }
  std::map<std::tuple<std::string, std::string, std::string>, FailureMode> modes;
  for (const auto& f : report["findings"]) {
    const std::string routine = str(f, "routine"), reason = str(f, "reason");
    const auto key = failure_mode_of(routine, reason);
    if (!key) continue;
    FailureMode& m = modes[{key->family, key->variant, key->reason}];
    m.family = key->family;
    m.variant = key->variant;
    m.reason = key->reason;
    if (std::find(m.routines.begin(), m.routines.end(), routine) == m.routines.end()) m.routines.push_back(routine);
    const std::string gen = str(f, "generator");
    if (std::find(m.generators.begin(), m.generators.end(), gen) == m.generators.end()) m.generators.push_back(gen);
    ++m.findings;
    // The example: the simplest case (the one campaign/reproducers.cpp shrank).
    if (m.example.is_null() || simpler_example(f["case"], m.example["case"])) m.example = f;
  }
  std::vector<FailureMode> out;
  for (auto& [k, m] : modes) {
    std::sort(m.routines.begin(), m.routines.end());
    std::sort(m.generators.begin(), m.generators.end());
    out.push_back(std::move(m));
  }
  std::stable_sort(out.begin(), out.end(), [](const FailureMode& a, const FailureMode& b) {
    const auto oa = family_order(a.family), ob = family_order(b.family);
    if (oa != ob) return oa < ob;
    if (reason_rank(a.reason) != reason_rank(b.reason)) return reason_rank(a.reason) < reason_rank(b.reason);
    return a.findings > b.findings;
  });
  return out;
}

namespace {

// A CSV cell: text quoted (quotes doubled), a leading = + - @ neutralised.
std::string text_cell(const std::string& s) {
  std::string q = "\"";
  if (!s.empty() && (s[0] == '=' || s[0] == '+' || s[0] == '-' || s[0] == '@' || s[0] == '\t' || s[0] == '\r'))
    q += '\'';
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
std::string number_cell(double x) {
  if (!std::isfinite(x)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
std::string count_cell(const json& j, const char* k) { return std::to_string(u64(j, k)); }

}  // namespace

std::string report_csv(const json& report) {
  std::ostringstream o;
  o << "generator,seed,family,routine,variant,type,scope,side,log2_grazing,sweep_name,sweep_value,cases,strict,"
       "boundary,misclassified,false_hit,false_miss,wrong_root,misclassified_rate,misclassified_lo,misclassified_hi,"
       "bits_mean,bits_p99,bits_max,ns_per_case\r\n";
  for (const auto& c : report["campaigns"]) {
    const std::string gen = str(c, "generator");
    const std::string seed = std::to_string(u64(c, "seed"));
    for (const auto& r : c["summary"]["routines"]) {
      const std::string head = text_cell(gen) + "," + seed + "," + text_cell(str(r, "family")) + "," +
                               text_cell(str(r, "routine")) + "," + text_cell(str(r, "variant")) + "," +
                               text_cell(str(r, "type")) + ",";
      auto row = [&](const std::string& scope, const std::string& side, const std::string& log2, const std::string& sweep,
                     const std::string& value, const json& b, const std::string& ns) {
        const json rate_j = b.contains("misclassified_rate") ? b["misclassified_rate"] : json::object();
        const json bits_j = b.contains("bits") ? b["bits"] : json::object();
        o << head << text_cell(scope) << "," << side << "," << log2 << "," << sweep << "," << value << ","
          << count_cell(b, "cases") << "," << count_cell(b, "strict") << "," << count_cell(b, "boundary") << ","
          << count_cell(b, "misclassified") << "," << count_cell(b, "false_hit") << "," << count_cell(b, "false_miss")
          << "," << (b.contains("wrong_root") ? count_cell(b, "wrong_root") : std::string()) << ","
          << number_cell(num(rate_j, "rate", NAN)) << "," << number_cell(num(rate_j, "lo", NAN)) << ","
          << number_cell(num(rate_j, "hi", NAN)) << "," << number_cell(num(bits_j, "mean", NAN)) << ","
          << number_cell(num(bits_j, "p99", NAN)) << "," << number_cell(num(bits_j, "max", NAN)) << "," << ns << "\r\n";
      };
      row("all", "", "", "", "", r, number_cell(ns_per_case(c["summary"], str(r, "routine"))));
      if (r.contains("by_grazing"))
        for (const auto& b : r["by_grazing"])
          row("grazing", text_cell(str(b, "side")), number_cell(num(b, "log2_grazing", NAN)), "", "", b, "");
      if (r.contains("by_sweep") && r["by_sweep"].is_object() && r["by_sweep"].contains("buckets"))
        for (const auto& b : r["by_sweep"]["buckets"])
          row("sweep", "", "", text_cell(str(r["by_sweep"], "name")), number_cell(num(b, "value", NAN)), b, "");
    }
  }
  return o.str();
}

json compare_reports(const json& now, const json& before) {
  auto index = [](const json& rep) {
    std::map<std::pair<std::string, std::string>, json> m;
    for (const auto& c : rep["campaigns"])
      for (const auto& r : c["summary"]["routines"]) m[{str(c, "generator"), str(r, "routine")}] = r;
    return m;
  };
  // Routines either store names that this graze cannot describe: listed,
  // not compared (their figures cannot be read as a routine's).
  json unknown = json::array();
  for (const auto* rep : {&now, &before})
    for (const auto& c : (*rep)["campaigns"])
      if (c["summary"].contains("unknown_routines"))
        for (const auto& u : c["summary"]["unknown_routines"])
          unknown.push_back({{"generator", str(c, "generator")}, {"routine", str(u, "routine")},
                             {"in", rep == &now ? "this campaign" : "the baseline"}, {"why", str(u, "why")}});
  const auto a = index(now), b = index(before);
  json rows = json::array(), only_new = json::array(), only_old = json::array();
  for (const auto& [key, rn] : a) {
    auto it = b.find(key);
    if (it == b.end()) {
      only_new.push_back({{"generator", key.first}, {"routine", key.second}});
      continue;
    }
    const json& ro = it->second;
    const std::uint64_t kn = u64(rn, "misclassified"), nn = u64(rn, "strict");
    const std::uint64_t ko = u64(ro, "misclassified"), no = u64(ro, "strict");
    const Interval wn = wilson(kn, nn), wo = wilson(ko, no);
    // Newcombe (1998), method 10: the difference of two proportions, from
    // their Wilson score intervals.
    const double d = wn.rate - wo.rate;
    const double lo = d - std::sqrt((wn.rate - wn.lo) * (wn.rate - wn.lo) + (wo.hi - wo.rate) * (wo.hi - wo.rate));
    const double hi = d + std::sqrt((wn.hi - wn.rate) * (wn.hi - wn.rate) + (wo.rate - wo.lo) * (wo.rate - wo.lo));
    std::string verdict = "no significant change";
    if (lo > 0) verdict = "regression";
    else if (hi < 0) verdict = "improvement";
    const double dmax = max_bits(rn) - max_bits(ro), dmean = mean_bits(rn) - mean_bits(ro);
    // Bits: no interval (the summary keeps no variance); a change of a
    // whole bit in the largest error is flagged.
    std::string bits_verdict = "no change";
    if (dmax >= 1) bits_verdict = "more bits lost";
    else if (dmax <= -1) bits_verdict = "fewer bits lost";
    rows.push_back({{"generator", key.first},
                    {"routine", key.second},
                    {"misclassified_rate", {{"new", wn.rate}, {"old", wo.rate}, {"change", d}, {"lo", lo}, {"hi", hi}}},
                    {"misclassified", {{"new", kn}, {"old", ko}}},
                    {"strict", {{"new", nn}, {"old", no}}},
                    {"verdict", verdict},
                    {"bits_mean", {{"new", mean_bits(rn)}, {"old", mean_bits(ro)}, {"change", dmean}}},
                    {"bits_max", {{"new", max_bits(rn)}, {"old", max_bits(ro)}, {"change", dmax}}},
                    {"bits_verdict", bits_verdict}});
  }
  for (const auto& [key, ro] : b)
    if (!a.count(key)) only_old.push_back({{"generator", key.first}, {"routine", key.second}});
  auto order = [](const json& r) {
    const std::string v = r["verdict"], bv = r["bits_verdict"];
    const int rank = v == "regression" ? 0 : bv == "more bits lost" ? 1 : v == "improvement" ? 2 : bv == "fewer bits lost" ? 3 : 4;
    return std::make_pair(rank, -std::fabs(r["misclassified_rate"]["change"].get<double>()));
  };
  std::vector<json> v(rows.begin(), rows.end());
  std::stable_sort(v.begin(), v.end(), [&](const json& x, const json& y) { return order(x) < order(y); });
  return {{"rows", v}, {"only_new", only_new}, {"only_old", only_old}, {"unknown", unknown}};
}

// A type's colour in every plot (Okabe and Ito's colour-blind-safe palette).
std::string type_colour(const std::string& type) {
  if (type == "f32") return "#E69F00";
  if (type == "f64") return "#0072B2";
  if (type == "f80") return "#009E73";
  // Transform strategies (the report's per-strategy curves), same palette.
  if (type == "model (plain)") return "#0072B2";
  if (type == "model-inverse") return "#56B4E9";
  if (type == "model-normalized") return "#009E73";
  if (type == "model-normalized-bug") return "#D55E00";
  if (type == "normal-matrix") return "#F0E442";
  if (type == "world") return "#E69F00";
  return "#CC79A7";
}

// Small multiples: one panel per variant of a family, its types as at most
// three curves in fixed colours (Okabe and Ito's colour-blind-safe palette:
// f32 orange, f64 blue, f80 green), so that a routine has one colour and one
// place in every plot; a curve is broken where a bucket has no data.

// Per variant, per type: y against |grazing| = 2^e, from the buckets of
// by_grazing: the misclassified fraction (both sides), or the mean bits of
// error on the hit side (a miss has no t to be wrong about).
std::vector<Panel> grazing_panels(const json& summary, bool misclassification) {
  std::map<std::string, Panel> by_variant;
  std::vector<std::string> order;
  for (const auto& r : summary["routines"]) {
    if (!r.contains("by_grazing") || !r["by_grazing"].is_array()) continue;
    std::map<int, std::pair<double, double>> acc;  // e → (num, den)
    for (const auto& b : r["by_grazing"]) {
      if (b["log2_grazing"].is_null()) continue;
      const int e = b["log2_grazing"].get<int>();
      if (misclassification) {
        acc[e].first += b["misclassified"].get<double>();
        acc[e].second += b["strict"].get<double>();
      } else if (b.value("side", std::string()) == "hit") {
        const double n = b["strict"].get<double>();
        acc[e].first += b["bits"]["mean"].get<double>() * n;
        acc[e].second += n;
      }
    }
    Curve c{r.value("type", std::string("?")), type_colour(r.value("type", std::string())), {}, {}};
    int last = 0;
    bool any = false;
    for (const auto& [e, v] : acc) {
      if (v.second <= 0) continue;
      const double y = v.first / v.second;
      if (misclassification && y <= 0) continue;  // a log axis: the curve breaks there
      c.gap_before.push_back(any && e != last + 1);
      c.pts.push_back({std::ldexp(1.0, e), y});
      last = e;
      any = true;
    }
    if (c.pts.empty()) continue;
    const std::string variant = r.value("variant", std::string("?"));
    if (!by_variant.count(variant)) order.push_back(variant);
    by_variant[variant].title = variant;
    by_variant[variant].curves.push_back(std::move(c));
  }
  std::vector<Panel> out;
  for (const auto& v : order) out.push_back(std::move(by_variant[v]));
  return out;
}

}  // namespace graze
