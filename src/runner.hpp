// src/runner.hpp — graze run: routines beside the oracle on generated or
// given cases, aggregated into the JSON summary.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/case.hpp"
#include "src/judgement.hpp"
#include "src/stats.hpp"
#include "src/registry.hpp"

namespace graze {

struct RunOptions {
  std::vector<const Routine*> routines;
  const gen::Generator* generator = nullptr;  // or cases:
  std::vector<Case> cases;
  std::string cases_source;  // the file name, for the summary
  std::uint64_t count = 0;
  std::uint64_t seed = 1;
  unsigned threads = 1;
  exact::Method method = exact::Method::filtered;
  std::string routine_patterns = "*";  // as given, for the campaign's key
  // Campaigns (generated cases only):
  unsigned shard = 0, shards = 1;  // this process takes the indices ≡ shard (mod shards)
  std::string db;                  // the findings store; empty: in memory only
  bool resume = false;             // continue the campaign in db, skipping its committed chunks
  double time_budget = 0;          // seconds; 0: none. Stop taking chunks after it (resumable)
  std::uint64_t chunk = 5000;      // cases per committed chunk
  double finding_bits = 20;        // an error of at least this many bits is a finding
  bool progress = false;           // a progress line on stderr
  bool measure_cost = true;        // time each built-in routine's own loop per chunk ("timing")
};

// The time the exact oracle may take on one case (both its calls, on the
// inputs as given and rounded to f32) before the case is given up as
// undecided within the budget (Outcome::over_budget; the oracle never
// guesses); 0, the default, is none. `graze run --case-budget` sets it.
void set_case_budget(double seconds);

// The per-case work of a run, shared by `run` and `replay`: the oracle on the
// inputs as given and on the inputs rounded to f32, each routine's answer and
// its outcome.
struct CaseResult {
  ExactAnswer exact64;  // on the inputs as given (f32, f64, f80 roundings)
  ExactAnswer exact32;  // on the inputs rounded to f32 (f32 rounding), when f32_computed
  bool f32_computed = false;  // some routine was f32
  bool f32_valid = true;
  std::string f32_error;
  bool over_budget = false;  // the oracle did not decide within the case budget: no exact answer
  struct PerRoutine {
    const Routine* routine = nullptr;
    Answer answer;
    Outcome outcome;
  };
  std::vector<PerRoutine> per_routine;
};
// Routines of other families than the case's are left out. `given`, when
// not null, holds for each routine an answer computed beforehand (a plugin
// routine's, from a batch) or nullptr to run it here. `extra_formats` asks
// the oracle for more (exact::kNormal: `graze render` shades by it).
CaseResult evaluate_case(const Case& c, const std::vector<const Routine*>& routines,
                         exact::Method method = exact::Method::filtered,
                         const std::vector<const Answer*>* given = nullptr, unsigned extra_formats = 0);
// The outcome of an answer: the family's judgement, or the fault of audited
// code that gave none.
Outcome judge_answer(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex, exact::Method m);
// The oracle on a case (its family's), rounded to `formats`.
ExactAnswer oracle(const Case& c, unsigned formats, exact::Method method = exact::Method::filtered);

// The summary (schema graze.run/1). Progress and timing go to `log`. With
// opt.db, every chunk is committed to the store as it is done, and the
// summary is the store's view of this run (all its committed chunks).
// Throws StoreError for a store that cannot be used.
nlohmann::json run(const RunOptions& opt, std::ostream& log);

// The summary of a set of runs (shards of one campaign) in a store.
class Store;
nlohmann::json summarize(Store& store, const std::vector<std::int64_t>& runs);

// A fixed-width table of the summary, for people.
void print_table(const nlohmann::json& summary, std::ostream& out);

}  // namespace graze
