// src/runner.cpp
#include "src/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>

#include "src/metrics.hpp"

namespace graze {

namespace {

unsigned formats_needed(const std::vector<const Routine*>& rs, Kind k, bool& any_f32) {
  unsigned f = 0;
  any_f32 = false;
  for (const Routine* r : rs) {
    if (r->family != k) continue;
    if (r->type == Scalar::f32) any_f32 = true;
    if (r->type == Scalar::f64) f |= exact::kF64;
    if (r->type == Scalar::f80) f |= exact::kF80;
  }
  if (any_f32) f |= exact::kF32;  // the input-rounding figure
  return f;
}

}  // namespace

CaseResult evaluate_case(const Case& c, const std::vector<const Routine*>& routines, exact::Method method) {
  CaseResult cr;
  bool any_f32 = false;
  const unsigned formats = formats_needed(routines, c.kind, any_f32);
  cr.exact64 = oracle(c, formats, method);
  Case c32;
  if (any_f32) {
    c32 = rounded_to_float(c);
    cr.f32_error = validate(c32);
    cr.f32_valid = cr.f32_error.empty();
    if (cr.f32_valid) cr.exact32 = oracle(c32, exact::kF32, method);
  }
  for (const Routine* r : routines) {
    if (r->family != c.kind) continue;
    CaseResult::PerRoutine pr{r, {}, {}, std::nullopt};
    const bool f32 = r->type == Scalar::f32;
    if (f32 && !cr.f32_valid) {
      cr.per_routine.push_back(pr);  // invalid: the inputs do not survive rounding to f32
      continue;
    }
    pr.answer = r->run(c);
    if (r->shape == Shape::expression) {
      const Case& in = f32 ? c32 : c;
      pr.expression = exact::herbie_quadratic(in.quadratic[0], in.quadratic[1], in.quadratic[2],
                                              r->expression_sign,
                                              f32 ? exact::kF32 : (r->type == Scalar::f64 ? exact::kF64 : exact::kF80),
                                              method);
    }
    pr.outcome = evaluate(*r, pr.answer, f32 ? cr.exact32 : cr.exact64, pr.expression);
    cr.per_routine.push_back(pr);
  }
  return cr;
}

namespace {

// How far rounding the inputs to f32 alone moves the exact answer: the f32
// rounding of the exact answer on the given inputs against the f32 rounding
// of the exact answer on the rounded inputs.
void input_rounding(const Exact& orig, const Exact& r32, RoutineStats& st) {
  ++st.input_compared;
  if (orig.verdict != r32.verdict) {
    ++st.input_verdict_changes;
    return;
  }
  if (orig.has_t && r32.has_t) {
    const Error e = error_of<float>(orig.t.f32, r32.t.f32);
    st.input_ulps.add_ulps(e.ulps, e.bits);
  } else if (!orig.has_t && orig.root_count > 0 && orig.root_count == r32.root_count) {
    Error worst;
    for (int i = 0; i < orig.root_count; ++i) {
      const Error e = error_of<float>(orig.roots[i].f32, r32.roots[i].f32);
      if (e.ulps >= worst.ulps) worst = e;
    }
    st.input_ulps.add_ulps(worst.ulps, worst.bits);
  }
}

struct Shard {
  std::vector<RoutineStats> stats;
  std::uint64_t skipped = 0;  // cases of a kind no selected routine answers
};

void work(const RunOptions& opt, std::uint64_t begin, std::uint64_t end, unsigned stride, Shard& shard) {
  shard.stats.resize(opt.routines.size());
  for (std::uint64_t i = begin; i < end; i += stride) {
    const Case c = opt.generator ? gen::generate(*opt.generator, opt.seed, i) : opt.cases[i];
    CaseResult cr = evaluate_case(c, opt.routines, opt.method);
    if (cr.per_routine.empty()) {
      ++shard.skipped;
      continue;
    }
    for (const auto& pr : cr.per_routine) {
      const std::size_t k = static_cast<std::size_t>(
          std::find(opt.routines.begin(), opt.routines.end(), pr.routine) - opt.routines.begin());
      RoutineStats& st = shard.stats[k];
      const bool f32 = pr.routine->type == Scalar::f32;
      st.add(i, c, pr.outcome, f32 ? cr.exact32 : cr.exact64, *pr.routine);
      if (pr.routine->shape != Shape::expression) {
        if (f32 && cr.f32_valid) input_rounding(cr.exact64, cr.exact32, st);
        else if (!f32) ++st.input_compared;  // f64 and f80 see the inputs exactly
      }
    }
  }
}

}  // namespace

nlohmann::json run(const RunOptions& opt, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t n = opt.generator ? opt.count : opt.cases.size();
  const unsigned threads = std::max(1u, std::min<unsigned>(opt.threads, n > 0 ? static_cast<unsigned>(std::min<std::uint64_t>(n, 1024)) : 1u));
  std::vector<Shard> shards(threads);
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, std::cref(opt), t, n, threads, std::ref(shards[t]));
  work(opt, 0, n, threads, shards[0]);
  for (auto& th : pool) th.join();
  std::vector<RoutineStats> stats(opt.routines.size());
  std::uint64_t skipped = 0;
  for (auto& s : shards) {
    skipped += s.skipped;
    for (std::size_t k = 0; k < stats.size(); ++k) stats[k].merge(std::move(s.stats[k]));
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j;
  j["schema"] = "graze.run/1";
  j["generator"] = opt.generator ? opt.generator->name : "file:" + opt.cases_source;
  j["seed"] = opt.seed;
  j["count"] = n;
  j["cases_without_routine"] = skipped;
  j["threads"] = threads;
  j["oracle"] = opt.method == exact::Method::fast ? "fast" : "reference";
  j["seconds"] = secs;
  nlohmann::json rs = nlohmann::json::array();
  for (std::size_t k = 0; k < stats.size(); ++k)
    if (stats[k].cases > 0) rs.push_back(stats[k].summary(*opt.routines[k]));
  j["routines"] = rs;
  log << "graze run: " << n << " cases, " << rs.size() << " routines, " << std::fixed << std::setprecision(2)
      << secs << " s (" << std::setprecision(0) << (secs > 0 ? n / secs : 0.0) << " cases/s, " << threads
      << " threads)\n";
  return j;
}

void print_table(const nlohmann::json& s, std::ostream& out) {
  out << "generator " << s["generator"].get<std::string>() << ", seed " << s["seed"] << ", " << s["count"]
      << " cases\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-34s %7s %6s %7s %7s %7s %9s %7s %7s %7s\n", "routine", "strict", "bndry",
                "f.hit", "f.miss", "w.root", "mis.rate", "bits.mn", "p99", "max");
  out << line;
  std::string not_applicable;
  for (const auto& r : s["routines"]) {
    if (r["invalid"] == r["cases"]) {
      not_applicable += " " + r["routine"].get<std::string>();
      continue;
    }
    std::snprintf(line, sizeof line, "%-34s %7llu %6llu %7llu %7llu %7llu %9.2e %7.2f %7.2f %7.2f\n",
                  r["routine"].get<std::string>().c_str(), r["strict"].get<unsigned long long>(),
                  r["boundary"].get<unsigned long long>(), r["false_hit"].get<unsigned long long>(),
                  r["false_miss"].get<unsigned long long>(), r["wrong_root"].get<unsigned long long>(),
                  r["misclassified_rate"]["rate"].get<double>(), r["bits"]["mean"].get<double>(),
                  r["bits"]["p99"].get<double>(), r["bits"]["max"].get<double>());
    out << line;
  }
  if (!not_applicable.empty()) out << "no valid case for:" << not_applicable << '\n';
}

}  // namespace graze
