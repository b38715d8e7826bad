// src/store.cpp
#include "src/store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace graze {

namespace {

// The schema: graze.db/2 keeps routine states by name (format 2, with
// format-1 states of graze.db/1 read by migration, src/stats_state.cpp).
// A graze.db/1 store opened for writing is marked graze.db/2, so that an
// older graze refuses it instead of misreading the new states.
constexpr const char* kSchema = "graze.db/2";
constexpr const char* kSchemaMigrated = "graze.db/1";

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) throw StoreError(sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s); }
  Stmt& bind(int i, std::int64_t v) { sqlite3_bind_int64(s, i, v); return *this; }
  Stmt& bind(int i, double v) { sqlite3_bind_double(s, i, v); return *this; }
  Stmt& bind(int i, const std::string& v) { sqlite3_bind_text(s, i, v.c_str(), -1, SQLITE_TRANSIENT); return *this; }
  bool step() {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw StoreError(sqlite3_errmsg(sqlite3_db_handle(s)));
  }
  std::int64_t i64(int c) { return sqlite3_column_int64(s, c); }
  double dbl(int c) { return sqlite3_column_double(s, c); }
  std::string text(int c) {
    const auto* t = sqlite3_column_text(s, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
};

// A findings row selected as (routine, generator, reason, bits, case_json, case_index).
Finding read_finding(Stmt& s) {
  return {s.text(0), s.text(1), s.text(2), s.dbl(3), static_cast<std::uint64_t>(s.i64(5)),
          nlohmann::json::parse(s.text(4))};
}

}  // namespace

std::string finding_signature(const Finding& f) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char ch : s) h = (h ^ ch) * 0x100000001b3ull;
    h = (h ^ 0xff) * 0x100000001b3ull;
  };
  mix(f.routine);
  mix(f.reason);
  nlohmann::json c = f.case_json;
  c.erase("id");
  c.erase("graze");
  mix(c.dump());
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void Store::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : "sqlite error";
    sqlite3_free(err);
    throw StoreError(path_ + ": " + m);
  }
}

Store::Store(const std::string& path, bool create) : path_(path) {
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open as a graze campaign database (" + m + ")");
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    // A foreign or corrupt file fails here with "file is not a database".
    bool has_meta = false, empty = false;
    {
      Stmt t(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='meta'");
      t.step();
      has_meta = t.i64(0) > 0;
      Stmt any(db_, "SELECT count(*) FROM sqlite_master");
      any.step();
      empty = any.i64(0) == 0;
    }
    if (!has_meta && !empty) throw StoreError(path + ": an SQLite file, but not a graze campaign database (no meta table)");
    if (!has_meta && !create) throw StoreError(path + ": not a graze campaign database (empty)");
    exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    if (!has_meta) {
      exec("BEGIN;"
           "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);"
           "CREATE TABLE runs(id INTEGER PRIMARY KEY, generator TEXT, seed INTEGER, count INTEGER, shard INTEGER,"
           " shards INTEGER, routines TEXT, oracle TEXT, chunk INTEGER,"
           " UNIQUE(generator, seed, count, shard, shards, routines, oracle, chunk));"
           "CREATE TABLE chunks(run INTEGER, chunk INTEGER, routine TEXT, state TEXT, PRIMARY KEY(run, chunk, routine));"
           "CREATE TABLE done(run INTEGER, chunk INTEGER, PRIMARY KEY(run, chunk));"
           "CREATE TABLE findings(signature TEXT PRIMARY KEY, run INTEGER, routine TEXT, generator TEXT, reason TEXT,"
           " bits REAL, case_json TEXT, case_index INTEGER);"
           "COMMIT;");
      {
        Stmt m(db_, "INSERT INTO meta VALUES ('schema', ?), ('created', ?)");
        m.bind(1, std::string(kSchema)).bind(2, std::to_string(std::time(nullptr)));
        m.step();
      }
    } else {
      std::string schema;
      {
        Stmt m(db_, "SELECT value FROM meta WHERE key='schema'");
        schema = m.step() ? m.text(0) : "none";
      }
      if (schema == kSchemaMigrated && create) {
        Stmt u(db_, "UPDATE meta SET value=? WHERE key='schema'");
        u.bind(1, std::string(kSchema));
        u.step();
      } else if (schema != kSchema && schema != kSchemaMigrated) {
        throw StoreError(path + ": a graze database of schema " + schema + "; this graze reads " + kSchema + " and " +
                         kSchemaMigrated);
      }
    }
  } catch (const StoreError& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string m = e.what();
    throw StoreError(m.find(path) == 0 ? m : path + ": not a graze campaign database (" + m + ")");
  }
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
}

std::int64_t Store::find_run(const RunKey& k) {
  Stmt s(db_, "SELECT id FROM runs WHERE generator=? AND seed=? AND count=? AND shard=? AND shards=? AND routines=? AND"
              " oracle=? AND chunk=?");
  s.bind(1, k.generator).bind(2, static_cast<std::int64_t>(k.seed)).bind(3, static_cast<std::int64_t>(k.count));
  s.bind(4, static_cast<std::int64_t>(k.shard)).bind(5, static_cast<std::int64_t>(k.shards)).bind(6, k.routines);
  s.bind(7, k.oracle).bind(8, static_cast<std::int64_t>(k.chunk));
  return s.step() ? s.i64(0) : -1;
}

std::int64_t Store::add_run(const RunKey& k) {
  Stmt s(db_, "INSERT INTO runs(generator, seed, count, shard, shards, routines, oracle, chunk) VALUES (?,?,?,?,?,?,?,?)");
  s.bind(1, k.generator).bind(2, static_cast<std::int64_t>(k.seed)).bind(3, static_cast<std::int64_t>(k.count));
  s.bind(4, static_cast<std::int64_t>(k.shard)).bind(5, static_cast<std::int64_t>(k.shards)).bind(6, k.routines);
  s.bind(7, k.oracle).bind(8, static_cast<std::int64_t>(k.chunk));
  s.step();
  return sqlite3_last_insert_rowid(db_);
}

std::vector<std::uint64_t> Store::done_chunks(std::int64_t run) {
  std::vector<std::uint64_t> v;
  Stmt s(db_, "SELECT chunk FROM done WHERE run=? ORDER BY chunk");
  s.bind(1, run);
  while (s.step()) v.push_back(static_cast<std::uint64_t>(s.i64(0)));
  return v;
}

// Within the caller's transaction; a finding already there is kept once.
void Store::insert_findings(std::int64_t run, const std::vector<Finding>& fs) {
  Stmt f(db_, "INSERT OR IGNORE INTO findings VALUES (?,?,?,?,?,?,?,?)");
  for (const auto& x : fs) {
    f.bind(1, finding_signature(x)).bind(2, run).bind(3, x.routine).bind(4, x.generator).bind(5, x.reason);
    f.bind(6, x.bits).bind(7, x.case_json.dump()).bind(8, static_cast<std::int64_t>(x.case_index));
    f.step();
    sqlite3_reset(f.s);
  }
}

void Store::commit_chunk(std::int64_t run, std::uint64_t chunk,
                         const std::vector<std::pair<std::string, nlohmann::json>>& states,
                         const std::vector<Finding>& fs) {
  exec("BEGIN IMMEDIATE;");
  try {
    Stmt c(db_, "INSERT OR REPLACE INTO chunks VALUES (?,?,?,?)");
    for (const auto& [routine, st] : states) {
      c.bind(1, run).bind(2, static_cast<std::int64_t>(chunk)).bind(3, routine).bind(4, st.dump());
      c.step();
      sqlite3_reset(c.s);
    }
    insert_findings(run, fs);
    Stmt d(db_, "INSERT OR IGNORE INTO done VALUES (?,?)");
    d.bind(1, run).bind(2, static_cast<std::int64_t>(chunk));
    d.step();
    exec("COMMIT;");
  } catch (...) {
    exec("ROLLBACK;");
    throw;
  }
}

std::vector<Store::RunRow> Store::runs() {
  std::vector<RunRow> v;
  Stmt s(db_, "SELECT id, generator, seed, count, shard, shards, routines, oracle, chunk FROM runs ORDER BY id");
  while (s.step()) {
    RunRow r;
    r.id = s.i64(0);
    r.key = {s.text(1), static_cast<std::uint64_t>(s.i64(2)), static_cast<std::uint64_t>(s.i64(3)),
             static_cast<unsigned>(s.i64(4)), static_cast<unsigned>(s.i64(5)), s.text(6), s.text(7),
             static_cast<std::uint64_t>(s.i64(8))};
    v.push_back(r);
  }
  return v;
}

std::vector<std::pair<std::string, nlohmann::json>> Store::states(std::int64_t run) {
  std::vector<std::pair<std::string, nlohmann::json>> v;
  Stmt s(db_, "SELECT routine, state, chunk FROM chunks WHERE run=? AND chunk IN (SELECT chunk FROM done WHERE run=?)"
              " ORDER BY chunk, routine");
  s.bind(1, run).bind(2, run);
  while (s.step()) {
    try {
      v.push_back({s.text(0), nlohmann::json::parse(s.text(1))});
    } catch (const nlohmann::json::exception&) {
      throw StoreError(path_ + ": row chunks(run " + std::to_string(run) + ", chunk " + std::to_string(s.i64(2)) +
                       ", routine '" + s.text(0) + "'): the state is not JSON");
    }
  }
  return v;
}

std::vector<Finding> Store::findings(const std::string& generator) {
  std::vector<Finding> v;
  Stmt s(db_, generator.empty()
                  ? "SELECT routine, generator, reason, bits, case_json, case_index FROM findings ORDER BY generator,"
                    " routine, case_index"
                  : "SELECT routine, generator, reason, bits, case_json, case_index FROM findings WHERE generator=?"
                    " ORDER BY routine, case_index");
  if (!generator.empty()) s.bind(1, generator);
  while (s.step())
    v.push_back(read_finding(s));
  return v;
}

std::optional<Finding> Store::finding(const std::string& signature) {
  Stmt s(db_, "SELECT routine, generator, reason, bits, case_json, case_index FROM findings WHERE signature LIKE ?"
              " ORDER BY signature LIMIT 2");
  s.bind(1, signature + "%");
  std::optional<Finding> f;
  int n = 0;
  while (s.step()) {
    ++n;
    f = read_finding(s);
  }
  if (n > 1) throw StoreError("the finding id '" + signature + "' is ambiguous: give more digits");
  return f;
}

std::uint64_t Store::finding_count() {
  Stmt s(db_, "SELECT count(*) FROM findings");
  s.step();
  return static_cast<std::uint64_t>(s.i64(0));
}

void Store::merge_from(const std::string& other_path) {
  Store other(other_path, false);  // validates it
  for (const auto& r : other.runs()) {
    std::int64_t id = find_run(r.key);
    if (id < 0) id = add_run(r.key);
    const auto done = other.done_chunks(r.id);
    const auto mine = done_chunks(id);
    // Chunk by chunk, the states and findings of each done chunk.
    for (std::uint64_t ch : done) {
      if (std::binary_search(mine.begin(), mine.end(), ch)) continue;
      std::vector<std::pair<std::string, nlohmann::json>> st;
      Stmt s(other.db_, "SELECT routine, state FROM chunks WHERE run=? AND chunk=?");
      s.bind(1, r.id).bind(2, static_cast<std::int64_t>(ch));
      while (s.step()) st.push_back({s.text(0), nlohmann::json::parse(s.text(1))});
      commit_chunk(id, ch, st, {});
    }
    std::vector<Finding> fs;
    Stmt f(other.db_, "SELECT routine, generator, reason, bits, case_json, case_index FROM findings WHERE run=?");
    f.bind(1, r.id);
    while (f.step())
      fs.push_back(read_finding(f));
    if (!fs.empty()) {
      exec("BEGIN IMMEDIATE;");
      insert_findings(id, fs);
      exec("COMMIT;");
    }
  }
}

}  // namespace graze
