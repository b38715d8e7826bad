// campaign/store.hpp — a campaign's findings store: one SQLite file (WAL).
//
// A campaign is processed in chunks of case indices; each chunk's figures
// are added to the run's totals (every routine's RoutineStats state) and
// committed in one transaction with its findings and the chunk's "done"
// mark, so a campaign killed at any moment loses only the chunks in flight,
// and --resume skips the committed ones. The store grows with the findings
// and the done marks, not with figures per chunk. Findings are deduplicated
// by a signature: routine, reason and the case's exact inputs. Schema
// graze.db/3 (graze.db/2 and /1, with a state per chunk, are read, and
// folded into totals when opened for writing):
//   meta(key, value)                      schema, created
//   runs(id, generator, seed, count, shard, shards, routines, oracle, chunk)
//   totals(run, routine, state)           RoutineStats::state() as JSON, by name and versioned
//   chunks(run, chunk, routine, state)    graze.db/2 and /1 only (empty in /3)
//   done(run, chunk)
//   findings(signature, run, routine, generator, reason, bits, case_json, case_index)
//   reproducers(signature, case_json, shrunk)   a failure mode's example, shrunk
//                                         (graze shrink --db; absent until then)
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/stats.hpp"

struct sqlite3;

namespace graze {


struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunKey {
  std::string generator;
  std::uint64_t seed = 1, count = 0;
  unsigned shard = 0, shards = 1;
  std::string routines, oracle;
  std::uint64_t chunk = 1000;  // cases per chunk
};

struct Finding {
  std::string routine, generator, reason;
  double bits = 0;
  std::uint64_t case_index = 0;
  nlohmann::json case_json;
};

// A failure mode's reproducer, made when the store is written (graze shrink
// --db; campaign/reproducers.hpp): the example finding's case, shrunk by
// graze's shrinker, or as found where it could not be (shrunk false).
struct StoredReproducer {
  nlohmann::json case_json;
  bool shrunk = false;
};

class Store {
 public:
  // Opens (creating if `create`) a campaign file; throws StoreError with a
  // clear message for a file that is not one (corrupt, foreign, newer).
  Store(const std::string& path, bool create);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  std::int64_t find_run(const RunKey& k);  // −1 when absent
  std::int64_t add_run(const RunKey& k);
  std::vector<std::uint64_t> done_chunks(std::int64_t run);
  // One transaction: the chunk's figures (by routine name) added to the
  // run's totals, its findings, its done mark. A chunk already done (by
  // another process on the same store) adds its findings only.
  void commit_chunk(std::int64_t run, std::uint64_t chunk, std::vector<std::pair<std::string, RoutineStats>>&& states,
                    const std::vector<Finding>& findings);

  struct RunRow {
    std::int64_t id;
    RunKey key;
  };
  std::vector<RunRow> runs();
  // A run's figures, by routine: its totals (graze.db/3), or its chunks'
  // states merged (an older store read as it is). A state that cannot be
  // read is a StoreError naming the store, the run and the routine.
  std::map<std::string, RoutineStats> totals(std::int64_t run);
  // The same, taken out of the copy this process keeps of the totals it
  // last wrote while no other writer has added a chunk to the run since (a
  // campaign's own summary, at its end: reading back and parsing its states
  // was a twentieth of a sphere campaign, and copying every routine's
  // buckets part of a sweep campaign's serial tail); read as `totals`
  // otherwise. The next read of the run's totals reads the store.
  std::map<std::string, RoutineStats> take_current_totals(std::int64_t run) {
    auto t = std::move(totals_for(run));
    cache_.erase(run);
    return t;
  }
  std::vector<Finding> findings(const std::string& generator = "");
  std::uint64_t finding_count();
  // The finding with this signature (or a unique prefix of it).
  std::optional<Finding> finding(const std::string& signature);
  // The reproducers by their finding's signature (none in a store that has
  // never been shrunk), and one added or replaced.
  std::map<std::string, StoredReproducer> reproducers();
  void put_reproducer(const std::string& signature, const StoredReproducer& r);

  // Adds every run's figures and findings of `other` into this store
  // (findings already present are kept once; a run whose chunks are all
  // here already is skipped, one that is here in part is refused).
  void merge_from(const std::vector<std::string>& other_paths);  // all of them, or nothing
  void merge_from(const std::string& other_path);

  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql);
  void open(bool create);  // one attempt; throws BusyOnOpen (store.cpp) on SQLITE_BUSY
  // commit_chunk's writes, inside a transaction the caller holds.
  void write_chunk(std::int64_t run, std::uint64_t chunk, std::vector<std::pair<std::string, RoutineStats>>&& states,
                   const std::vector<Finding>& fs);
  void insert_findings(std::int64_t run, const std::vector<Finding>& fs);
  // Inside a transaction: the run's committed totals, by routine.
  std::map<std::string, RoutineStats>& totals_for(std::int64_t run);
  void write_totals(std::int64_t run, const std::map<std::string, RoutineStats>& totals,
                    const std::vector<std::string>& routines);
  void add_done(std::int64_t run, std::vector<std::pair<std::string, RoutineStats>>&& states,
                const std::vector<std::uint64_t>& chunks);
  // Every saved state of a run, (routine, state), one at a time.
  void for_each_state(std::int64_t run, const std::function<void(const std::string&, nlohmann::json&)>& fn);
  void migrate();
  sqlite3* db_ = nullptr;
  std::string path_;
  bool has_totals_ = false;
  bool told_waiting_ = false;  // the "waiting for the store" line is printed once
  struct Cached {
    bool loaded = false;
    std::uint64_t done = 0;  // the run's done chunks when `totals` was right
    std::map<std::string, RoutineStats> totals;
  };
  std::map<std::int64_t, Cached> cache_;
};

// A stable signature of a finding (FNV-1a 64 of routine, reason and the
// case's inputs as hex floats), as 16 hex digits.
std::string finding_signature(const Finding& f);

}  // namespace graze
