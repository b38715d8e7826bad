// src/store.cpp
#include "src/store.hpp"

#include "src/case.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <functional>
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
  // One campaign (generator, seed, count, routines, oracle) in one layout:
  // its shards i/N beside an unsharded run, or shards of another N, would be
  // summed into a campaign counted twice.
  Stmt c(db_, "SELECT shard, shards FROM runs WHERE generator=? AND seed=? AND count=? AND routines=? AND oracle=? AND "
              "shards<>?");
  c.bind(1, k.generator).bind(2, static_cast<std::int64_t>(k.seed)).bind(3, static_cast<std::int64_t>(k.count));
  c.bind(4, k.routines).bind(5, k.oracle).bind(6, static_cast<std::int64_t>(k.shards));
  if (c.step()) {
    auto layout = [](std::int64_t i, std::int64_t n) { return n > 1 ? "shard " + std::to_string(i) + "/" + std::to_string(n) : std::string("unsharded"); };
    throw StoreError(path_ + ": holds this campaign " + layout(c.i64(0), c.i64(1)) + "; a " +
                     layout(static_cast<std::int64_t>(k.shard), static_cast<std::int64_t>(k.shards)) +
                     " run of it would count its cases twice (merge shards of one layout)");
  }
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
    f.bind(6, x.bits).bind(7, dump_json(x.case_json)).bind(8, static_cast<std::int64_t>(x.case_index));
    f.step();
    sqlite3_reset(f.s);
  }
}

void Store::write_chunk(std::int64_t run, std::uint64_t chunk,
                        const std::vector<std::pair<std::string, nlohmann::json>>& states,
                        const std::vector<Finding>& fs) {
  Stmt c(db_, "INSERT OR REPLACE INTO chunks VALUES (?,?,?,?)");
  for (const auto& [routine, st] : states) {
    c.bind(1, run).bind(2, static_cast<std::int64_t>(chunk)).bind(3, routine).bind(4, dump_json(st));
    c.step();
    sqlite3_reset(c.s);
  }
  insert_findings(run, fs);
  Stmt d(db_, "INSERT OR IGNORE INTO done VALUES (?,?)");
  d.bind(1, run).bind(2, static_cast<std::int64_t>(chunk));
  d.step();
}

void Store::commit_chunk(std::int64_t run, std::uint64_t chunk,
                         const std::vector<std::pair<std::string, nlohmann::json>>& states,
                         const std::vector<Finding>& fs) {
  exec("BEGIN IMMEDIATE;");
  try {
    write_chunk(run, chunk, states, fs);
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

void Store::for_each_state(std::int64_t run, const std::function<void(const std::string&, nlohmann::json&)>& fn) {
  Stmt s(db_, "SELECT routine, state, chunk FROM chunks WHERE run=? AND chunk IN (SELECT chunk FROM done WHERE run=?)"
              " ORDER BY chunk, routine");
  s.bind(1, run).bind(2, run);
  while (s.step()) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(s.text(1));
    } catch (const nlohmann::json::exception&) {
      throw StoreError(path_ + ": row chunks(run " + std::to_string(run) + ", chunk " + std::to_string(s.i64(2)) +
                       ", routine '" + valid_utf8(s.text(0)) + "'): the state is not JSON");
    }
    fn(s.text(0), j);
  }
}

std::vector<std::pair<std::string, nlohmann::json>> Store::states(std::int64_t run) {
  std::vector<std::pair<std::string, nlohmann::json>> v;
  for_each_state(run, [&](const std::string& name, nlohmann::json& st) { v.push_back({name, std::move(st)}); });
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
  while (s.step()) {
    try {
      v.push_back(read_finding(s));
    } catch (const nlohmann::json::exception&) {
      throw StoreError(path_ + ": table findings: the finding of routine '" + valid_utf8(s.text(0)) + "' at case " +
                       std::to_string(s.i64(5)) + ": case_json is not JSON");
    }
  }
  return v;
}

std::optional<Finding> Store::finding(const std::string& signature) {
  if (signature.empty() || signature.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw StoreError("'" + valid_utf8(signature) + "' is not a finding id (hex digits, as the report prints them)");
  Stmt s(db_, "SELECT routine, generator, reason, bits, case_json, case_index FROM findings WHERE signature LIKE ?"
              " ORDER BY signature LIMIT 2");
  s.bind(1, signature + "%");
  std::optional<Finding> f;
  int n = 0;
  while (s.step()) {
    ++n;
    try {
      f = read_finding(s);
    } catch (const nlohmann::json::exception&) {
      throw StoreError(path_ + ": table findings: finding " + signature + ": case_json is not JSON");
    }
  }
  if (n > 1) throw StoreError("the finding id '" + signature + "' is ambiguous: give more digits");
  return f;
}

std::uint64_t Store::finding_count() {
  Stmt s(db_, "SELECT count(*) FROM findings");
  s.step();
  return static_cast<std::uint64_t>(s.i64(0));
}

void Store::merge_from(const std::string& other_path) { merge_from(std::vector<std::string>{other_path}); }

void Store::merge_from(const std::vector<std::string>& paths) {
  // Everything is read (and every row checked) before anything is written;
  // then one transaction: a merge is all or nothing.
  struct Pending {
    RunKey key;
    std::vector<std::pair<std::uint64_t, std::vector<std::pair<std::string, nlohmann::json>>>> chunks;
    std::vector<Finding> findings;
  };
  std::vector<Pending> all;
  for (const std::string& other_path : paths) {
  Store other(other_path, false);  // validates it
  for (const auto& r : other.runs()) {
    Pending p{r.key, {}, {}};
    for (std::uint64_t ch : other.done_chunks(r.id)) {
      std::vector<std::pair<std::string, nlohmann::json>> st;
      Stmt s(other.db_, "SELECT rowid, routine, state FROM chunks WHERE run=? AND chunk=?");
      s.bind(1, r.id).bind(2, static_cast<std::int64_t>(ch));
      while (s.step()) {
        nlohmann::json j;
        try {
          j = nlohmann::json::parse(s.text(2));
        } catch (const nlohmann::json::exception&) {
        }
        if (!j.is_object())
          throw StoreError(other_path + ": table chunks, row " + std::to_string(s.i64(0)) + " (run " +
                           std::to_string(r.id) + ", chunk " + std::to_string(ch) + "): the state is not a JSON object");
        st.push_back({s.text(1), std::move(j)});
      }
      p.chunks.push_back({ch, std::move(st)});
    }
    Stmt f(other.db_, "SELECT routine, generator, reason, bits, case_json, case_index, rowid FROM findings WHERE run=?");
    f.bind(1, r.id);
    while (f.step()) {
      try {
        p.findings.push_back(read_finding(f));
      } catch (const nlohmann::json::exception&) {
        throw StoreError(other_path + ": table findings, row " + std::to_string(f.i64(6)) + ": case_json is not JSON");
      }
    }
    all.push_back(std::move(p));
  }
  }
  exec("BEGIN IMMEDIATE;");
  try {
    for (const auto& p : all) {
      std::int64_t id = find_run(p.key);
      if (id < 0) id = add_run(p.key);
      const auto mine = done_chunks(id);
      for (const auto& [ch, st] : p.chunks)
        if (!std::binary_search(mine.begin(), mine.end(), ch)) write_chunk(id, ch, st, {});
      insert_findings(id, p.findings);
    }
    exec("COMMIT;");
  } catch (...) {
    exec("ROLLBACK;");
    throw;
  }
}

}  // namespace graze
