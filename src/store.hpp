// src/store.hpp — a campaign's findings store: one SQLite file (WAL).
//
// A campaign is processed in chunks of case indices; each chunk's figures
// (every routine's RoutineStats state) and its findings are committed in one
// transaction with the chunk's "done" mark, so a campaign killed at any
// moment loses only the chunks in flight, and --resume skips the committed
// ones. Findings are deduplicated by a signature: routine, reason and the
// case's exact inputs. Schema graze.db/2 (graze.db/1 is read, and migrated
// when opened for writing):
//   meta(key, value)                      schema, created
//   runs(id, generator, seed, count, shard, shards, routines, oracle, chunk)
//   chunks(run, chunk, routine, state)    RoutineStats::state() as JSON, by name and versioned
//   done(run, chunk)
//   findings(signature, run, routine, generator, reason, bits, case_json, case_index)
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
  // One transaction: the chunk's states, its findings, its done mark.
  void commit_chunk(std::int64_t run, std::uint64_t chunk, const std::vector<std::pair<std::string, nlohmann::json>>& states,
                    const std::vector<Finding>& findings);

  struct RunRow {
    std::int64_t id;
    RunKey key;
  };
  std::vector<RunRow> runs();
  // Every chunk state of a run: (routine, state).
  std::vector<std::pair<std::string, nlohmann::json>> states(std::int64_t run);
  // The same, one at a time (memory flat in the number of chunks).
  void for_each_state(std::int64_t run, const std::function<void(const std::string&, nlohmann::json&)>& fn);
  std::vector<Finding> findings(const std::string& generator = "");
  std::uint64_t finding_count();
  // The finding with this signature (or a unique prefix of it).
  std::optional<Finding> finding(const std::string& signature);

  // Copies every run, chunk and finding of `other` into this store
  // (findings and done chunks already present are kept once).
  void merge_from(const std::vector<std::string>& other_paths);  // all of them, or nothing
  void merge_from(const std::string& other_path);

  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql);
  // commit_chunk's writes, inside a transaction the caller holds.
  void write_chunk(std::int64_t run, std::uint64_t chunk, const std::vector<std::pair<std::string, nlohmann::json>>& states,
                   const std::vector<Finding>& fs);
  void insert_findings(std::int64_t run, const std::vector<Finding>& fs);
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A stable signature of a finding (FNV-1a 64 of routine, reason and the
// case's inputs as hex floats), as 16 hex digits.
std::string finding_signature(const Finding& f);

}  // namespace graze
