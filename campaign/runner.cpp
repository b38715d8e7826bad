// campaign/runner.cpp
#include "campaign/runner.hpp"

#include "gen/generators.hpp"  // the runner generates the cases (the generation layer above it)

#include "exact/budget.hpp"

#include "campaign/shard.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>
#include <atomic>
#include <map>
#include <memory>
#include <mutex>

#include "campaign/store.hpp"

namespace graze {

namespace {

// How far rounding the inputs to f32 alone moves the exact answer: the f32
// rounding of the exact answer on the given inputs against the f32 rounding
// of the exact answer on the rounded inputs.
void input_rounding(const ExactAnswer& orig, const ExactAnswer& r32, RoutineStats& st) {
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

// The case indices of this process: positions p of its shard map to global
// indices p·shards + shard.
std::uint64_t shard_length(const RunOptions& o, std::uint64_t n) {
  return shard_positions(n, o.shard, o.shards);
}

// One chunk of cases: every routine's figures, and the findings among them.
struct ChunkResult {
  std::vector<RoutineStats> stats;
  std::uint64_t skipped = 0;
};

// Part `part` of `parts` of a chunk (its positions split evenly; every part
// is computed alike and their figures merged, which gives the chunk's own:
// RoutineStats do not depend on the order in which cases are added). The
// routines' own time is measured in part 0 only: one value per chunk.
ChunkResult compute_chunk(const RunOptions& opt, std::uint64_t chunk, std::uint64_t positions, unsigned part,
                          unsigned parts) {
  ChunkResult cr_out;
  cr_out.stats.resize(opt.routines.size());
  // Given cases are put back by with_given_cases; a store keeps a worst
  // case by its index and annotation only (regenerated when it is read), so
  // its inputs' JSON is not built while the chunk runs.
  // (Given cases in a store keep theirs: no generator can make them again.)
  if (opt.generator || opt.db.empty())
    for (auto& st : cr_out.stats) st.keep_case_json = false;
  const std::uint64_t chunk_first = chunk * opt.chunk, chunk_last = std::min(positions, chunk_first + opt.chunk);
  const std::uint64_t len = chunk_last - chunk_first;
  const std::uint64_t first = chunk_first + len * part / parts, last = chunk_first + len * (part + 1) / parts;
  auto index_of = [&](std::uint64_t p) { return opt.generator ? p * opt.shards + opt.shard : p; };
  auto case_at = [&](std::uint64_t p) {
    return opt.generator ? gen::generate(*opt.generator, opt.seed, index_of(p)) : opt.cases[index_of(p)];
  };
  // Routines that run in batches (plugins, out of process): the chunk's
  // cases of their family in one round trip, before the per-case work.
  std::vector<BatchAnswers> batched(opt.routines.size());
  std::vector<std::vector<std::size_t>> batch_slot(opt.routines.size());  // position − first → answer, or npos
  bool any_batch = false;
  for (const Routine* r : opt.routines) any_batch = any_batch || static_cast<bool>(r->run_batch);
  std::vector<Case> cases;
  // The routines' own time is measured after the judged pass on a sample
  // of the chunk's cases, spread over it (at most 256: the median over
  // chunks needs no more, and the routines' time is not paid twice — a
  // mesh routine over a file mesh costs as much as the judged pass).
  // Built-in routines only: a plugin's routine is timed by its worker, over
  // the batch's calls (its round trip is not the routine's cost).
  bool timed = false;
  for (const Routine* r : opt.routines) timed = timed || (opt.measure_cost && !r->run_batch && part == 0);
  const std::uint64_t stride = std::max<std::uint64_t>(1, (last - first + 255) / 256);
  std::vector<Case> sample;
  if (any_batch) {
    for (std::uint64_t p = first; p < last; ++p) cases.push_back(case_at(p));
    // An f32 routine is not run on inputs that do not survive rounding to
    // f32 (evaluate_case counts them invalid): not sent to it either.
    std::vector<char> f32_ok;
    for (std::size_t k = 0; k < opt.routines.size(); ++k) {
      const Routine* r = opt.routines[k];
      if (!r->run_batch) continue;
      if (r->type == Scalar::f32 && f32_ok.empty())
        for (const Case& c : cases) f32_ok.push_back(validate(rounded_to_float(c)).empty());
      std::vector<const Case*> mine;
      batch_slot[k].assign(cases.size(), static_cast<std::size_t>(-1));
      for (std::size_t j = 0; j < cases.size(); ++j)
        if (cases[j].family == r->family && (r->type != Scalar::f32 || f32_ok[j])) {
          batch_slot[k][j] = mine.size();
          mine.push_back(&cases[j]);
        }
      if (mine.empty()) continue;
      batched[k] = r->run_batch(mine);
      if (opt.measure_cost && part == 0 && batched[k].timed > 0) {
        const double per = std::round(1000.0 * static_cast<double>(batched[k].routine_ns) /
                                      static_cast<double>(batched[k].timed));
        cr_out.stats[k].cost.add_ulps(per, std::log2(1 + per));
      }
    }
  }
  std::vector<const Answer*> given(opt.routines.size(), nullptr);
  Case scratch;
  for (std::uint64_t p = first; p < last; ++p) {
    const std::uint64_t i = index_of(p);
    const Case& c = any_batch ? cases[p - first] : (scratch = case_at(p));
    if (timed && (p - first) % stride == 0) sample.push_back(c);
    for (std::size_t k = 0; k < opt.routines.size(); ++k) {
      given[k] = nullptr;
      if (!batch_slot[k].empty()) {
        const std::size_t s = batch_slot[k][p - first];
        if (s != static_cast<std::size_t>(-1)) given[k] = &batched[k].answers[s];
      }
    }
    CaseResult cr;
    bool any = false;
    evaluate_each(c, opt.routines, opt.method, any_batch ? &given : nullptr, 0, cr,
                  [&](std::size_t k, const Routine& r, const Answer&, const Outcome& o) {
                    any = true;
                    RoutineStats& st = cr_out.stats[k];
                    const bool f32 = r.type == Scalar::f32;
                    st.add(i, c, o, f32 ? cr.exact32 : cr.exact64, r);
                    if (r.shape != Shape::expression) {
                      if (f32 && cr.f32_valid) input_rounding(cr.exact64, cr.exact32, st);
                      else if (!f32) ++st.input_compared;  // f64 and f80 see the inputs exactly
                    }
                  });
    if (!any) ++cr_out.skipped;
  }
  if (timed)
    for (std::size_t k = 0; k < opt.routines.size(); ++k) {
      const Routine* r = opt.routines[k];
      if (r->run_batch || cr_out.stats[k].cases == 0) continue;
      volatile int sink = 0;
      std::uint64_t n = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (const Case& c : sample)
        if (c.family == r->family) {
          sink = sink + static_cast<int>(r->answer(c).hit);
          ++n;
        }
      const double ps = std::chrono::duration<double, std::pico>(std::chrono::steady_clock::now() - t0).count();
      if (n > 0) {
        const double per = std::round(ps / static_cast<double>(n));
        cr_out.stats[k].cost.add_ulps(per, std::log2(1 + per));
      }
    }
  return cr_out;
}

// A worst case kept by index and annotation ({"graze": ...}), with its
// generated case's inputs put back (an annotation missing from a store's
// item, which is untrusted, stays null).
nlohmann::json with_generated_case(const gen::Generator& g, std::uint64_t seed, const WorstCase& w) {
  nlohmann::json item = to_json(gen::generate(g, seed, w.index));
  const nlohmann::json& kept = w.item_json();
  const auto it = kept.is_object() ? kept.find("graze") : kept.end();
  item["graze"] = it != kept.end() ? *it : nlohmann::json();
  return item;
}

// A store campaign's findings (its chunks keep worst cases without their
// inputs, compute_chunk): each finding's case generated again, once per case.
// A chunk's findings, under the campaign's generator name (a given cases
// file's "file:NAME#HASH"); a given case's inputs are kept in its worst-case
// item (compute_chunk), a generated one's made again from its index.
std::vector<Finding> findings_of(const RunOptions& opt, const ChunkResult& cr, const std::string& generator) {
  std::vector<Finding> out;
  std::map<std::uint64_t, nlohmann::json> made;
  auto with_case = [&](const WorstCase& w) {
    if (!opt.generator) return w.item_json();
    auto it = made.find(w.index);
    if (it == made.end()) it = made.emplace(w.index, with_generated_case(*opt.generator, opt.seed, w)).first;
    return it->second;
  };
  for (std::size_t k = 0; k < opt.routines.size(); ++k) {
    const RoutineStats& st = cr.stats[k];
    auto add = [&](const WorstCase& w) {
      out.push_back({opt.routines[k]->name, generator, w.reason, w.bits, w.index, with_case(w)});
    };
    for (const auto& w : st.worst_misclassified) add(w);
    for (const auto& w : st.worst_errors)
      if (w.bits >= opt.finding_bits) add(w);
  }
  return out;
}

nlohmann::json summary_json(const RunOptions& opt, std::uint64_t n, const std::vector<RoutineStats>& stats,
                            const std::vector<const Routine*>& routines, std::uint64_t skipped) {
  nlohmann::json j;
  j["schema"] = "graze.run/1";
  j["generator"] = opt.generator ? opt.generator->name : "file:" + opt.cases_source;
  j["seed"] = opt.seed;
  j["count"] = n;
  if (opt.shards > 1) j["shard"] = std::to_string(opt.shard) + "/" + std::to_string(opt.shards);
  j["cases_without_routine"] = skipped;
  j["oracle"] = {{"method", std::string(exact::to_string(opt.method))}};
  nlohmann::json rs = nlohmann::json::array(), timing = nlohmann::json::object();
  for (std::size_t k = 0; k < stats.size(); ++k) {
    if (stats[k].cases > 0) rs.push_back(stats[k].summary(*routines[k]));
    if (stats[k].cost.count() > 0)
      timing[routines[k]->name] = {{"ns_per_case", stats[k].cost.quantile_ulps(0.5) / 1000},
                                   {"chunks", stats[k].cost.count()}};
  }
  j["routines"] = rs;
  if (!timing.empty())
    j["timing"] = {{"what", "each routine's own time per case, away from the oracle (a built-in's loop over a sample "
                            "of a chunk's cases, a plugin's calls as its worker timed them): the median over chunks; "
                            "noisy (the machine is shared), not a figure"},
                   {"routines", timing}};
  return j;
}


// A run of given cases: each worst case's inputs put back from the case
// list, once per case however many routines kept it. A case larger than
// kEmbeddedCaseBytes as JSON (a mesh of some 10^4 triangles) is named by
// its id and position in the file instead of copied into every routine's
// list: the summary of one 10^5-triangle mesh and 18 routines was 62 MB.
constexpr std::size_t kEmbeddedCaseBytes = 1 << 20;

void with_given_cases(const RunOptions& opt, std::vector<RoutineStats>& stats) {
  std::map<std::uint64_t, nlohmann::json> made;
  for (auto& st : stats)
    for (auto* list : {&st.worst_errors, &st.worst_misclassified})
      for (auto& w : *list) {
        if (w.item_json().contains("kind") || w.index >= opt.cases.size()) continue;
        auto it = made.find(w.index);
        if (it == made.end()) {
          nlohmann::json c = to_json(opt.cases[w.index]);
          if (dump_json(c).size() > kEmbeddedCaseBytes) {
            nlohmann::json ref = {{"kind", c["kind"]},
                                  {"case_omitted", "larger than 1 MiB as JSON: case " + std::to_string(w.index + 1) +
                                                       " of " + opt.cases_source + " (replay it from there)"}};
            if (c.contains("id")) ref["id"] = c["id"];
            c = std::move(ref);
          }
          it = made.emplace(w.index, std::move(c)).first;
        }
        nlohmann::json item = it->second;
        item["graze"] = std::move(w.item["graze"]);
        w.item = std::move(item);
      }
}

// A generated run without a store likewise: each worst case's inputs made
// again from its index once the chunks are merged (once per case), not
// written out for every candidate while the chunks run.
void with_generated_cases(const RunOptions& opt, std::vector<RoutineStats>& stats) {
  std::map<std::uint64_t, nlohmann::json> made;  // by index: the case's JSON, without an annotation
  for (auto& st : stats)
    for (auto* list : {&st.worst_errors, &st.worst_misclassified})
      for (auto& w : *list) {
        const nlohmann::json& kept = w.item_json();
        if (kept.contains("kind")) continue;
        auto it = made.find(w.index);
        if (it == made.end()) it = made.emplace(w.index, to_json(gen::generate(*opt.generator, opt.seed, w.index))).first;
        nlohmann::json item = it->second;
        item["graze"] = kept.contains("graze") ? kept["graze"] : nlohmann::json();
        w.item = std::move(item);
      }
}

}  // namespace

nlohmann::json summarize(Store& store, const std::vector<std::int64_t>& runs, bool worst_cases) {
  std::map<std::string, RoutineStats> by_routine;
  RunOptions opt;
  std::uint64_t count = 0;
  for (const auto& row : store.runs()) {
    if (std::find(runs.begin(), runs.end(), row.id) == runs.end()) continue;
    opt.generator = gen::find_generator(row.key.generator);
    opt.seed = row.key.seed;
    opt.method = row.key.oracle == "reference" ? exact::Method::reference
                 : row.key.oracle == "integer" ? exact::Method::integer
                                               : exact::Method::filtered;
    count = std::max(count, row.key.count);
    // A run's totals at a time (an older store's chunk states merged as
    // read: memory flat in the number of chunks); the worst cases are kept
    // by index and regenerated once, after the merge, only for those that
    // remain.
    for (auto& [name, st] : store.take_current_totals(row.id)) {
      auto [it, fresh] = by_routine.try_emplace(name);
      if (fresh) it->second = std::move(st);  // as merging into an empty one gives, without the walk
      else it->second.merge(std::move(st));
    }
  }
  for (auto& [name, st] : by_routine)
    for (auto* list : {&st.worst_errors, &st.worst_misclassified}) {
      if (!worst_cases) list->clear();
      else if (opt.generator)
        for (auto& w : *list)
          if (!w.item_json().contains("kind")) w.item = with_generated_case(*opt.generator, opt.seed, w);
    }
  // The registry's order, so that the summary reads like a run's; then the
  // routines this process has not loaded (a plugin's, in a report made
  // without --plugin), described from their names.
  std::vector<RoutineStats> stats;
  std::vector<const Routine*> rs;
  for (const auto& r : routines())
    if (auto it = by_routine.find(r.name); it != by_routine.end()) {
      rs.push_back(&r);
      stats.push_back(std::move(it->second));
      by_routine.erase(it);
    }
  static std::mutex mu;
  static std::map<std::string, Routine> described;  // stable: the summary points to them
  // A name this graze cannot describe (a family or type of another graze,
  // f128 say) is kept by name, with why, never dropped in silence.
  nlohmann::json unknown = nlohmann::json::array();
  for (auto& [name, st] : by_routine) {
    const auto a = name.find('/'), b = name.rfind('/');
    const Family* f = a == std::string::npos ? nullptr : find_family(name.substr(0, a));
    const auto type = b == a ? std::nullopt : scalar_from_string(std::string_view(name).substr(b + 1));
    if (!f || !type) {
      const std::string why = a == std::string::npos || b == a ? "not a routine's name (family/variant/type)"
                              : !f ? "a family this graze does not know ('" + valid_utf8(name.substr(0, a)) + "')"
                                   : "a type this graze does not know ('" + valid_utf8(name.substr(b + 1)) + "')";
      unknown.push_back({{"routine", valid_utf8(name)}, {"why", why}, {"cases", st.cases}});
      continue;
    }
    std::lock_guard<std::mutex> lock(mu);
    Routine& r = described[name];
    r.name = name;
    r.family = f;
    r.variant = name.substr(a + 1, b - a - 1);
    r.type = *type;
    rs.push_back(&r);
    stats.push_back(std::move(st));
  }
  nlohmann::json j = summary_json(opt, count, stats, rs, 0);
  if (!unknown.empty()) j["unknown_routines"] = unknown;
  return j;
}

namespace {

// The filtered oracle's decisions since `before` (decision_counts() is
// process-wide): per decision, how often its filter answered and how often
// it fell to the exact stage; decisions not attempted are left out.
nlohmann::json decisions_since(const std::vector<exact::DecisionCount>& before) {
  nlohmann::json d = nlohmann::json::object();
  const auto now = exact::decision_counts();
  for (std::size_t i = 0; i < now.size(); ++i) {
    const auto f = now[i].filtered - (i < before.size() ? before[i].filtered : 0);
    const auto e = now[i].exact - (i < before.size() ? before[i].exact : 0);
    if (f + e == 0) continue;
    d[now[i].name] = {{"filtered", f}, {"exact", e}, {"filtered_rate", static_cast<double>(f) / static_cast<double>(f + e)}};
  }
  return d;
}

}  // namespace

// Given cases in a store: the campaign is named by the file and its
// content ("file:NAME#HASH", FNV-1a of the cases as graze writes them), so
// that --resume continues only the same cases, and the report names it.
static std::string given_cases_name(const RunOptions& opt) {
  std::uint64_t h = 14695981039346656037ull;
  for (const Case& c : opt.cases)
    for (unsigned char ch : to_json_line(c) + "\n") h = (h ^ ch) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "file:" + opt.cases_source + "#" + hex;
}

nlohmann::json run(const RunOptions& opt, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto decisions_before = exact::decision_counts();
  const std::uint64_t n = opt.generator ? opt.count : opt.cases.size();
  const std::uint64_t positions = opt.generator ? shard_length(opt, n) : n;
  const std::uint64_t chunks = chunks_of(positions, opt.chunk);

  // The store and the chunks still to do.
  std::unique_ptr<Store> store;
  std::int64_t run_id = -1;
  // The chunks still to do: every chunk index below `chunks` not in `done`
  // (computed, not listed: --count 1e12 --chunk 1 costs no memory).
  std::vector<std::uint64_t> done;
  std::uint64_t done_before = 0;
  const std::string campaign_name = opt.generator ? opt.generator->name : given_cases_name(opt);
  if (!opt.db.empty()) {
    store = std::make_unique<Store>(opt.db, true);
    RunKey key{campaign_name, opt.generator ? opt.seed : 0,
               opt.generator ? opt.count : opt.cases.size(), opt.shard, opt.shards, opt.routine_patterns,
               std::string(exact::to_string(opt.method)), opt.chunk};
    run_id = store->find_run(key);
    if (run_id >= 0 && !opt.resume)
      throw StoreError(opt.db + ": this campaign is already there; --resume continues it");
    if (run_id < 0 && opt.resume) {
      // --resume of another campaign would quietly start a new one: refuse,
      // naming what differs from the campaigns the store holds.
      std::string held;
      for (const auto& row : store->runs()) {
        const RunKey& k = row.key;
        std::string diff;
        auto differs = [&](const char* name, const std::string& theirs, const std::string& ours) {
          if (theirs != ours) diff += std::string(diff.empty() ? "" : ", ") + name + " " + theirs + " (here " + ours + ")";
        };
        differs("--generator", k.generator, key.generator);
        differs("--seed", std::to_string(k.seed), std::to_string(key.seed));
        differs("--count", std::to_string(k.count), std::to_string(key.count));
        differs("--shard", std::to_string(k.shard) + "/" + std::to_string(k.shards),
                std::to_string(key.shard) + "/" + std::to_string(key.shards));
        differs("--routines", "'" + k.routines + "'", "'" + key.routines + "'");
        differs("--oracle", k.oracle, key.oracle);
        differs("--chunk", std::to_string(k.chunk), std::to_string(key.chunk));
        held += "\n  campaign " + std::to_string(row.id) + ": " + diff;
      }
      throw StoreError(opt.db + ": --resume: no campaign here was run with these arguments" +
                       (held.empty() ? std::string(" (the store is empty)") : "; the store holds" + held));
    }
    if (run_id < 0) run_id = store->add_run(key);
    done = store->done_chunks(run_id);
    std::sort(done.begin(), done.end());
    done_before = done.size();
  }
  const std::uint64_t to_do = chunks - std::min<std::uint64_t>(chunks, done.size());

  // As many threads as asked, but not more than the cases still to do: a
  // chunk is computed in one part per thread (below), so that a single chunk
  // still uses them all. (to_do chunks hold at most to_do · chunk cases,
  // formed only where it is below positions, so that it cannot overflow.)
  const std::uint64_t work = to_do >= positions / opt.chunk ? positions : to_do * opt.chunk;
  const auto threads = static_cast<unsigned>(std::max<std::uint64_t>(1, std::min<std::uint64_t>(opt.threads, work)));
  std::atomic<std::uint64_t> next{0};
  // An error in a worker thread (a store that stays locked, a full disk)
  // stops the others and is thrown from run(), not std::terminate.
  std::atomic<bool> failed{false};
  std::string failure;
  std::atomic<std::uint64_t> cases_done{0}, findings{0};
  std::atomic<bool> out_of_time{false};
  std::mutex mu;        // pending
  std::mutex store_mu;  // the store (its commits), or the totals without one
  std::vector<RoutineStats> total(opt.routines.size());
  std::uint64_t skipped = 0;
  // Each chunk (the unit a store commits) is computed in `parts` parts,
  // one per thread, taken in turn by whichever thread is free, and
  // committed by the thread that finishes its last part: with chunks whole,
  // 5 chunks on 2 threads would leave one idle for the last chunk. Parts in flight wait in `pending` (at most a
  // chunk per thread).
  const unsigned parts = threads;
  struct Pending {
    ChunkResult cr;
    unsigned parts_done = 0;
  };
  std::map<std::uint64_t, Pending> pending;
  auto worker = [&] {
    for (;;) {
      if (opt.time_budget > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > opt.time_budget) {
        out_of_time = true;
        return;
      }
      if (failed) return;
      std::uint64_t task = 0, chunk = 0;
      do task = next++, chunk = task / parts;
      while (chunk < chunks && std::binary_search(done.begin(), done.end(), chunk));
      if (chunk >= chunks) return;
      const auto part = static_cast<unsigned>(task % parts);
      try {
      ChunkResult mine = compute_chunk(opt, chunk, positions, part, parts);
      // The parts already in are merged into this one outside the lock
      // (another may come in meanwhile: taken in turn), and the chunk is
      // committed under the store's own lock by the thread that merges its
      // last part — with both under one lock, a commit would hold up the
      // other thread's parts.
      unsigned merged = 1;
      std::unique_lock<std::mutex> lock(mu);
      while (pending[chunk].parts_done > 0) {
        Pending& pe = pending[chunk];
        ChunkResult other = std::move(pe.cr);
        merged += pe.parts_done;
        pe.parts_done = 0;
        lock.unlock();
        for (std::size_t r = 0; r < mine.stats.size(); ++r) mine.stats[r].merge(std::move(other.stats[r]));
        mine.skipped += other.skipped;
        lock.lock();
      }
      if (merged < parts) {
        Pending& pe = pending[chunk];
        pe.cr = std::move(mine);
        pe.parts_done = merged;
        continue;
      }
      pending.erase(chunk);
      lock.unlock();
      ChunkResult cr = std::move(mine);
      const std::uint64_t in_chunk = std::min(positions, (chunk + 1) * opt.chunk) - chunk * opt.chunk;
      if (store) {
        const auto fs = findings_of(opt, cr, campaign_name);
        // The worst cases are kept by index and annotation only (no case
        // JSON was built, compute_chunk): regenerated when the store is read.
        std::vector<std::pair<std::string, RoutineStats>> states;
        for (std::size_t r = 0; r < opt.routines.size(); ++r)
          if (cr.stats[r].cases > 0) states.push_back({opt.routines[r]->name, std::move(cr.stats[r])});
        std::lock_guard<std::mutex> committing(store_mu);
        store->commit_chunk(run_id, chunk, std::move(states), fs);
        findings += fs.size();
      } else {
        std::lock_guard<std::mutex> adding(store_mu);
        for (std::size_t r = 0; r < total.size(); ++r) total[r].merge(std::move(cr.stats[r]));
        skipped += cr.skipped;
      }
      cases_done += in_chunk;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failed) failure = e.what();
        failed = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  // The progress line, when asked for (a terminal).
  const std::uint64_t remaining = positions - std::min(positions, done_before * opt.chunk);
  while (opt.progress) {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = secs > 0 ? cases_done / secs : 0;
    char line[200];
    std::snprintf(line, sizeof line, "\rgraze: %llu/%llu cases, %.0f cases/s, %llu findings, ETA %.0f s   ",
                  static_cast<unsigned long long>(cases_done.load()), static_cast<unsigned long long>(remaining), rate,
                  static_cast<unsigned long long>(findings.load()),
                  rate > 0 ? (remaining - std::min<double>(remaining, cases_done)) / rate : 0.0);
    log << line << std::flush;
    if (cases_done >= remaining || out_of_time || failed || next >= chunks * parts + threads) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  for (auto& th : pool) th.join();
  if (opt.progress) log << '\n';
  if (failed) throw StoreError(failure);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!opt.generator) with_given_cases(opt, total);
  else if (!store) with_generated_cases(opt, total);
  nlohmann::json j = store ? summarize(*store, {run_id}) : summary_json(opt, n, total, opt.routines, skipped);
  j["oracle"]["decisions"] = decisions_since(decisions_before);
  if (store) {
    j["seed"] = opt.seed;
    j["count"] = n;
    if (opt.shards > 1) j["shard"] = std::to_string(opt.shard) + "/" + std::to_string(opt.shards);
    j["db"] = opt.db;
    const auto done = store->done_chunks(run_id);
    j["complete"] = done.size() == chunks;
    j["findings"] = store->finding_count();
  }
  j["threads"] = threads;
  j["seconds"] = secs;
  log << "graze run: " << cases_done.load() << " cases, " << j["routines"].size() << " routines, " << std::fixed
      << std::setprecision(2) << secs << " s (" << std::setprecision(0) << (secs > 0 ? cases_done / secs : 0.0)
      << " cases/s, " << threads << " threads)";
  if (out_of_time) log << "; time budget reached, --resume continues";
  log << '\n';
  return j;
}

void print_table(const nlohmann::json& s, std::ostream& out) {
  out << "generator " << s["generator"].get<std::string>() << ", seed " << s["seed"] << ", " << s["count"]
      << " cases\n";
  char line[256];
  // Iterative routines (implicit surfaces) add their mean evaluations.
  // Transformed cases add the normals' p99 error (in ε of the type) and
  // how many faced the wrong way.
  bool iters = false, normals = false, outside = false;
  for (const auto& r : s["routines"]) {
    iters = iters || r.contains("iterations"), normals = normals || r.contains("normal");
    outside = outside || r.value("outside_contract", std::uint64_t{0}) > 0;
  }
  // The family's own figures (meshes: seams, cracks, double hits), by their
  // summary keys, and the cases outside a routine's contract where any is.
  std::vector<std::string> extra;
  if (!s["routines"].empty() && s["routines"][0].contains("family") && s["routines"][0]["family"].is_string())
    if (const Family* f = find_family(s["routines"][0]["family"].get<std::string>()))
      for (const Figure& fig : f->figures())  // a column where some routine counts it
        if (std::any_of(s["routines"].begin(), s["routines"].end(), [&](const auto& r) { return r.contains(fig.count_key); }))
          extra.push_back(fig.count_key);
  if (outside) extra.push_back("outside_contract");
  std::snprintf(line, sizeof line, "%-34s %7s %6s %7s %7s %7s %9s %7s %7s %7s", "routine", "strict", "bndry", "f.hit",
                "f.miss", "w.root", "mis.rate", "bits.mn", "p99", "max");
  out << line;
  for (const auto& k : extra) out << ' ' << std::setw(static_cast<int>(std::max<std::size_t>(7, k.size()))) << k;
  out << (iters ? "   iters" : "") << (normals ? "  n.p99eps  n.flip" : "") << '\n';
  std::string not_applicable;
  for (const auto& r : s["routines"]) {
    if (r["invalid"] == r["cases"]) {
      not_applicable.append(" ").append(r["routine"].get<std::string>());
      continue;
    }
    std::snprintf(line, sizeof line, "%-34s %7llu %6llu %7llu %7llu %7llu %9.2e", r["routine"].get<std::string>().c_str(),
                  r["strict"].get<unsigned long long>(), r["boundary"].get<unsigned long long>(),
                  r["false_hit"].get<unsigned long long>(), r["false_miss"].get<unsigned long long>(),
                  r["wrong_root"].get<unsigned long long>(), r["misclassified_rate"]["rate"].get<double>());
    out << line;
    // No error measured (a family without a t, or no hit judged): no bits figure, not 0.00.
    const bool measured = !r.contains("errors_measured") || r["errors_measured"] != 0;
    for (const char* k : {"mean", "p99", "max"}) {
      if (measured) std::snprintf(line, sizeof line, " %7.2f", r["bits"][k].get<double>());
      out << (measured ? line : "       \u2014");
    }
    for (const auto& k : extra) {
      const int width = static_cast<int>(std::max<std::size_t>(7, k.size()));
      // "—" is one column in three bytes: padded by hand, not by setw's bytes.
      if (r.contains(k) && r[k].is_number_unsigned()) out << ' ' << std::setw(width) << r[k].get<std::uint64_t>();
      else out << ' ' << std::string(static_cast<std::size_t>(width - 1), ' ') << "\u2014";
    }
    if (r.contains("iterations")) {
      std::snprintf(line, sizeof line, " %7.1f", r["iterations"]["mean"].get<double>());
      out << line;
    } else if (iters) {
      out << "        ";
    }
    if (r.contains("normal")) {
      std::snprintf(line, sizeof line, " %9.3g %7llu", r["normal"]["ulps"]["p99"].get<double>(),
                    r["normal"]["flipped"].get<unsigned long long>());
      out << line;
    }
    out << '\n';
  }
  if (!not_applicable.empty()) out << "no valid case for:" << not_applicable << '\n';
  // Audited code's faults, where there were any.
  for (const auto& r : s["routines"]) {
    const auto n = [&](const char* k) { return r.value(k, std::uint64_t{0}); };
    if (n("over_budget") > 0) {
      std::snprintf(line, sizeof line, "%s: %llu cases undecided by the exact oracle within --case-budget\n",
                    r["routine"].get<std::string>().c_str(), static_cast<unsigned long long>(n("over_budget")));
      out << line;
    }
    if (n("nan_answers") > 0) {
      std::snprintf(line, sizeof line, "%s: %llu answers hold a NaN (a hit's t, an exit t1 or a root)\n",
                    r["routine"].get<std::string>().c_str(), static_cast<unsigned long long>(n("nan_answers")));
      out << line;
    }
    if (n("crashes") + n("timeouts") + n("bad_returns") + n("fpenv") == 0) continue;
    std::snprintf(line, sizeof line, "%s: %llu crashes, %llu timeouts, %llu bad returns, %llu left the fp environment changed\n",
                  r["routine"].get<std::string>().c_str(), static_cast<unsigned long long>(n("crashes")),
                  static_cast<unsigned long long>(n("timeouts")), static_cast<unsigned long long>(n("bad_returns")),
                  static_cast<unsigned long long>(n("fpenv")));
    out << line;
  }
}

}  // namespace graze
