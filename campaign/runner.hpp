// campaign/runner.hpp — graze run: routines beside the oracle on generated or
// given cases, aggregated into the JSON summary.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/stats.hpp"
#include "src/case.hpp"
#include "src/evaluate.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"

namespace graze {

namespace gen {
struct Generator;
}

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

// The summary (schema graze.run/1). Progress and timing go to `log`. With
// opt.db, every chunk is committed to the store as it is done, and the
// summary is the store's view of this run (all its committed chunks).
// Throws StoreError for a store that cannot be used.
nlohmann::json run(const RunOptions& opt, std::ostream& log);

// The summary of a set of runs (shards of one campaign) in a store; without
// worst_cases, its routines' "worst" lists are empty (a report keeps none:
// their cases are not regenerated for it).
class Store;
nlohmann::json summarize(Store& store, const std::vector<std::int64_t>& runs, bool worst_cases = true);

// A fixed-width table of the summary, for people.
void print_table(const nlohmann::json& summary, std::ostream& out);

}  // namespace graze
