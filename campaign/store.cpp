// campaign/store.cpp
#include "campaign/store.hpp"

#include "src/case.hpp"
#include "campaign/stats.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <cstdio>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <cstdlib>
#include <ctime>
#include <thread>

#include <unistd.h>

namespace graze {

namespace {

// The schema: graze.db/3 keeps one running total per run and routine
// (table totals; states by name, format 2, campaign/stats_serialise.cpp), so that a
// store grows with its findings, not its chunks. graze.db/2 and graze.db/1
// kept a state per chunk and routine (table chunks; format 1 in /1): they
// are read as they are, and folded into totals and marked graze.db/3 when
// opened for writing, so that an older graze refuses the store instead of
// reading a campaign with no figures.
constexpr const char* kSchema = "graze.db/3";
constexpr const char* kSchemasRead[] = {"graze.db/2", "graze.db/1"};

// A store another process is writing: waited for (its write lock is held
// for one chunk's commit, milliseconds, or for as long as a careless
// client keeps a transaction open), with one line on stderr after a
// second, up to GRAZE_STORE_WAIT seconds (default 60); then SQLITE_BUSY,
// reported by busy_message.
double store_wait_seconds() {
  if (const char* e = std::getenv("GRAZE_STORE_WAIT")) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end != e && *end == 0 && v >= 0 && v <= 86400) return v;
  }
  return 60;
}

int wait_for_lock(void* told, int attempt) {
  constexpr int kStepMs = 20;
  const double waited = attempt * kStepMs / 1000.0;
  if (waited >= store_wait_seconds()) return 0;
  if (waited >= 1 && !*static_cast<bool*>(told)) {
    *static_cast<bool*>(told) = true;
    std::fprintf(stderr, "graze: waiting for the campaign store: another process holds its write lock\n");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(kStepMs));
  return 1;
}

std::string sqlite_message_busy() {
  return "the store stayed locked by another process for " + std::to_string(static_cast<int>(store_wait_seconds())) +
         " s (GRAZE_STORE_WAIT); nothing of what was in hand was written: run again (--resume) when it is free";
}

std::string sqlite_message(sqlite3* db) {
  const int code = sqlite3_errcode(db);
  if (code == SQLITE_BUSY || code == SQLITE_LOCKED) return sqlite_message_busy();
  return sqlite3_errmsg(db);
}

// What SQLite refused (as against graze's own checks of a store).
struct SqliteError : StoreError {
  std::string bare;  // SQLite's message, without the store's name
  SqliteError(const std::string& where, const std::string& m) : StoreError(where + m), bare(m) {}
};

std::string path_of(sqlite3* db) {
  const char* f = sqlite3_db_filename(db, "main");
  return f && *f ? std::string(f) + ": " : std::string();
}

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) throw SqliteError(path_of(db), sqlite_message(db));
  }
  ~Stmt() { sqlite3_finalize(s); }
  Stmt& bind(int i, std::int64_t v) { sqlite3_bind_int64(s, i, v); return *this; }
  Stmt& bind(int i, double v) { sqlite3_bind_double(s, i, v); return *this; }
  Stmt& bind(int i, const std::string& v) { sqlite3_bind_text(s, i, v.c_str(), -1, SQLITE_TRANSIENT); return *this; }
  bool step() {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw SqliteError(path_of(sqlite3_db_handle(s)), sqlite_message(sqlite3_db_handle(s)));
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
    const int code = sqlite3_errcode(db_);
    if (code == SQLITE_BUSY || code == SQLITE_LOCKED) m = sqlite_message(db_);
    throw SqliteError(path_ + ": ", m);
  }
}

namespace {
// SQLITE_BUSY met while opening a store, before its busy handler could wait
// (SQLite answers a lock upgrade that could deadlock, such as two processes
// switching a new store to WAL at once, at once): the open is tried again.
struct BusyOnOpen {};
}  // namespace

Store::Store(const std::string& path, bool create) : path_(path) {
  const auto start = std::chrono::steady_clock::now();
  for (int attempt = 0;; ++attempt) {
    try {
      open(create);
      return;
    } catch (const BusyOnOpen&) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (waited >= store_wait_seconds()) throw StoreError(path + ": " + sqlite_message_busy());
      // 5..20 ms, varied per process so that two racing opens part.
      std::this_thread::sleep_for(std::chrono::milliseconds(5 + (attempt * 7 + getpid()) % 16));
    }
  }
}

void Store::open(bool create) {
  const std::string& path = path_;
  // Only a regular file is a store: a FIFO would block SQLite's open for
  // ever, a device (/dev/zero) is no database.
  {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
      throw StoreError(path + ": not a regular file, so not a graze campaign database");
  }
  // A store opened to be read is opened read-only: a report of a store on
  // read-only media, or one the user may not write, works.
  const int flags = create ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open as a graze campaign database (" + m + ")");
  }
  sqlite3_busy_handler(db_, wait_for_lock, &told_waiting_);
  try {
    // A foreign or corrupt file fails here with "file is not a database".
    bool has_meta = false, empty = false;
    {
      int rc = SQLITE_OK;
      {
        sqlite3_stmt* probe = nullptr;
        rc = sqlite3_prepare_v2(db_, "SELECT count(*) FROM sqlite_master", -1, &probe, nullptr);
        if (rc == SQLITE_OK) rc = sqlite3_step(probe);
        sqlite3_finalize(probe);
      }
      if (!create && (rc == SQLITE_READONLY || rc == SQLITE_CANTOPEN)) {
        // A WAL store in a folder this user cannot write (no -shm file can
        // be made): read as immutable, which is what read-only media are.
        sqlite3_close(db_);
        db_ = nullptr;
        std::string uri = "file:";
        for (unsigned char ch : path) {
          if (std::isalnum(ch) || ch == '/' || ch == '.' || ch == '-' || ch == '_') uri += static_cast<char>(ch);
          else {
            char hex[4];
            std::snprintf(hex, sizeof hex, "%%%02X", ch);
            uri += hex;
          }
        }
        uri += "?immutable=1";
        if (sqlite3_open_v2(uri.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) != SQLITE_OK)
          throw StoreError(path + ": cannot open as a graze campaign database (" + sqlite3_errmsg(db_) + ")");
      }
      Stmt t(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='meta'");
      t.step();
      has_meta = t.i64(0) > 0;
      Stmt any(db_, "SELECT count(*) FROM sqlite_master");
      any.step();
      empty = any.i64(0) == 0;
    }
    if (!has_meta && !empty) throw StoreError(path + ": an SQLite file, but not a graze campaign database (no meta table)");
    if (!has_meta && !create) throw StoreError(path + ": not a graze campaign database (empty)");
    if (create) exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    if (!has_meta) {
      // Two processes creating one store: the second waits for the first's
      // transaction and finds the tables there.
      exec("BEGIN IMMEDIATE;");
      Stmt again(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='meta'");
      again.step();
      has_meta = again.i64(0) > 0;
    }
    if (!has_meta) {
      exec("CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);"
           "CREATE TABLE runs(id INTEGER PRIMARY KEY, generator TEXT, seed INTEGER, count INTEGER, shard INTEGER,"
           " shards INTEGER, routines TEXT, oracle TEXT, chunk INTEGER,"
           " UNIQUE(generator, seed, count, shard, shards, routines, oracle, chunk));"
           "CREATE TABLE chunks(run INTEGER, chunk INTEGER, routine TEXT, state TEXT, PRIMARY KEY(run, chunk, routine));"
           "CREATE TABLE totals(run INTEGER, routine TEXT, state TEXT, PRIMARY KEY(run, routine));"
           "CREATE TABLE done(run INTEGER, chunk INTEGER, PRIMARY KEY(run, chunk));"
           "CREATE TABLE findings(signature TEXT PRIMARY KEY, run INTEGER, routine TEXT, generator TEXT, reason TEXT,"
           " bits REAL, case_json TEXT, case_index INTEGER);");
      {
        Stmt m(db_, "INSERT INTO meta VALUES ('schema', ?), ('created', ?)");
        m.bind(1, std::string(kSchema)).bind(2, std::to_string(std::time(nullptr)));
        m.step();
      }
      exec("COMMIT;");
    } else {
      if (sqlite3_get_autocommit(db_) == 0) exec("COMMIT;");  // the creation race: the other process made it
      std::string schema;
      {
        Stmt m(db_, "SELECT value FROM meta WHERE key='schema'");
        schema = m.step() ? m.text(0) : "none";
      }
      const bool older = schema == kSchemasRead[0] || schema == kSchemasRead[1];
      if (schema != kSchema && !older)
        throw StoreError(path + ": a graze database of schema " + schema + "; this graze reads " + kSchema + ", " +
                         kSchemasRead[0] + " and " + kSchemasRead[1]);
      if (older && create) migrate();
    }
    Stmt t(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='totals'");
    t.step();
    has_totals_ = t.i64(0) > 0;
  } catch (const SqliteError& e) {
    const int code = sqlite3_errcode(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    if (code == SQLITE_BUSY || code == SQLITE_LOCKED) throw BusyOnOpen{};
    throw StoreError(path + ": not a graze campaign database (" + e.bare + ")");
  } catch (const StoreError&) {  // graze's own checks name the store already
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
}

std::int64_t Store::find_run(const RunKey& k) {
  Stmt s(db_, "SELECT id FROM runs WHERE generator=? AND seed=? AND count=? AND shard=? AND shards=? AND routines=? AND"
              " (oracle=? OR (oracle='fast' AND ?='integer')) AND chunk=?");
  s.bind(1, k.generator).bind(2, static_cast<std::int64_t>(k.seed)).bind(3, static_cast<std::int64_t>(k.count));
  s.bind(4, static_cast<std::int64_t>(k.shard)).bind(5, static_cast<std::int64_t>(k.shards)).bind(6, k.routines);
  s.bind(7, k.oracle).bind(8, k.oracle).bind(9, static_cast<std::int64_t>(k.chunk));
  return s.step() ? s.i64(0) : -1;
}

std::int64_t Store::add_run(const RunKey& k) {
  // One campaign (generator, seed, count, routines, oracle) in one layout:
  // its shards i/N beside an unsharded run, or shards of another N, would be
  // summed into a campaign counted twice.
  Stmt c(db_, "SELECT shard, shards FROM runs WHERE generator=? AND seed=? AND count=? AND routines=? AND "
              "(oracle=? OR (oracle='fast' AND ?='integer')) AND shards<>?");
  c.bind(1, k.generator).bind(2, static_cast<std::int64_t>(k.seed)).bind(3, static_cast<std::int64_t>(k.count));
  c.bind(4, k.routines).bind(5, k.oracle).bind(6, k.oracle).bind(7, static_cast<std::int64_t>(k.shards));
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

// A read of the committed figures before they are changed: the totals
// this process last wrote are reused while no other writer has added a
// chunk to the run since (the number of done chunks tells).
std::map<std::string, RoutineStats>& Store::totals_for(std::int64_t run) {
  Stmt n(db_, "SELECT count(*) FROM done WHERE run=?");
  n.bind(1, run);
  n.step();
  const auto done = static_cast<std::uint64_t>(n.i64(0));
  Cached& c = cache_[run];
  if (!c.loaded || c.done != done) {
    c.totals = totals(run);
    c.loaded = true;
    c.done = done;
  }
  return c.totals;
}

std::map<std::string, RoutineStats> Store::totals(std::int64_t run) {
  std::map<std::string, RoutineStats> out;
  for_each_state(run, [&](const std::string& name, nlohmann::json& st) {
    try {
      out[name].merge(RoutineStats::from_state(st));
    } catch (const StateError& e) {
      throw StoreError(path_ + ": run " + std::to_string(run) + ", routine '" + valid_utf8(name) + "': " + e.what());
    }
  });
  return out;
}

void Store::write_totals(std::int64_t run, const std::map<std::string, RoutineStats>& totals,
                         const std::vector<std::string>& routines) {
  Stmt t(db_, "INSERT OR REPLACE INTO totals VALUES (?,?,?)");
  for (const auto& name : routines) {
    t.bind(1, run).bind(2, name).bind(3, totals.at(name).state_text());
    t.step();
    sqlite3_reset(t.s);
  }
}

// Within the caller's transaction: figures added to the run's totals, and
// the chunks they cover marked done.
void Store::add_done(std::int64_t run, std::vector<std::pair<std::string, RoutineStats>>&& states,
                     const std::vector<std::uint64_t>& chunks) {
  auto& totals = totals_for(run);
  std::vector<std::string> names;
  for (auto& [routine, st] : states) {
    totals[routine].merge(std::move(st));
    names.push_back(routine);
  }
  write_totals(run, totals, names);
  Stmt d(db_, "INSERT INTO done VALUES (?,?)");
  for (std::uint64_t ch : chunks) {
    d.bind(1, run).bind(2, static_cast<std::int64_t>(ch));
    d.step();
    sqlite3_reset(d.s);
  }
  cache_[run].done += chunks.size();
}

void Store::write_chunk(std::int64_t run, std::uint64_t chunk, std::vector<std::pair<std::string, RoutineStats>>&& states,
                        const std::vector<Finding>& fs) {
  Stmt have(db_, "SELECT count(*) FROM done WHERE run=? AND chunk=?");
  have.bind(1, run).bind(2, static_cast<std::int64_t>(chunk));
  have.step();
  if (have.i64(0) == 0)  // another process may have done this chunk since: counted once
    add_done(run, std::move(states), {chunk});
  insert_findings(run, fs);
}

void Store::commit_chunk(std::int64_t run, std::uint64_t chunk, std::vector<std::pair<std::string, RoutineStats>>&& states,
                         const std::vector<Finding>& fs) {
  exec("BEGIN IMMEDIATE;");
  try {
    write_chunk(run, chunk, std::move(states), fs);
    exec("COMMIT;");
  } catch (...) {
    cache_.erase(run);  // what it holds was not committed
    exec("ROLLBACK;");
    throw;
  }
}

// graze.db/2 and /1 → /3: every run's chunk states folded into its totals.
void Store::migrate() {
  exec("BEGIN IMMEDIATE;");
  try {
    exec("CREATE TABLE IF NOT EXISTS totals(run INTEGER, routine TEXT, state TEXT, PRIMARY KEY(run, routine));");
    has_totals_ = true;
    for (const auto& r : runs()) {
      const auto folded = totals(r.id);
      std::vector<std::string> names;
      for (const auto& [name, st] : folded) names.push_back(name);
      write_totals(r.id, folded, names);
    }
    exec("DELETE FROM chunks;");
    Stmt u(db_, "UPDATE meta SET value=? WHERE key='schema'");
    u.bind(1, std::string(kSchema));
    u.step();
    exec("COMMIT;");
  } catch (...) {
    exec("ROLLBACK;");
    throw;
  }
  cache_.clear();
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
    if (r.key.oracle == "fast") r.key.oracle = "integer";  // the integer method's name in stores before 2026-12-24
    v.push_back(r);
  }
  return v;
}

void Store::for_each_state(std::int64_t run, const std::function<void(const std::string&, nlohmann::json&)>& fn) {
  auto parse = [&](const std::string& text, const std::string& routine, const std::string& where) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
    }
    if (!j.is_object())
      throw StoreError(path_ + ": " + where + " (run " + std::to_string(run) + ", routine '" + valid_utf8(routine) +
                       "'): the state is not a JSON object");
    fn(routine, j);
  };
  if (has_totals_) {
    Stmt s(db_, "SELECT routine, state, rowid FROM totals WHERE run=? ORDER BY routine");
    s.bind(1, run);
    while (s.step()) parse(s.text(1), s.text(0), "table totals, row " + std::to_string(s.i64(2)));
  }
  // A graze.db/2 or /1 store read as it is: a state per chunk.
  Stmt s(db_, "SELECT routine, state, chunk, rowid FROM chunks WHERE run=? AND chunk IN (SELECT chunk FROM done WHERE run=?)"
              " ORDER BY chunk, routine");
  s.bind(1, run).bind(2, run);
  while (s.step())
    parse(s.text(1), s.text(0), "table chunks, row " + std::to_string(s.i64(3)) + ", chunk " + std::to_string(s.i64(2)));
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

std::map<std::string, StoredReproducer> Store::reproducers() {
  std::map<std::string, StoredReproducer> out;
  Stmt t(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='reproducers'");
  t.step();
  if (t.i64(0) == 0) return out;
  Stmt s(db_, "SELECT signature, case_json, shrunk, rowid FROM reproducers ORDER BY signature");
  while (s.step()) {
    StoredReproducer r;
    try {
      r.case_json = nlohmann::json::parse(s.text(1));
    } catch (const nlohmann::json::exception&) {
      throw StoreError(path_ + ": table reproducers, row " + std::to_string(s.i64(3)) + ": case_json is not JSON");
    }
    r.shrunk = s.i64(2) != 0;
    out[s.text(0)] = std::move(r);
  }
  return out;
}

void Store::put_reproducer(const std::string& signature, const StoredReproducer& r) {
  exec("BEGIN IMMEDIATE;");
  try {
    exec("CREATE TABLE IF NOT EXISTS reproducers(signature TEXT PRIMARY KEY, case_json TEXT, shrunk INTEGER);");
    Stmt s(db_, "INSERT OR REPLACE INTO reproducers VALUES (?,?,?)");
    s.bind(1, signature).bind(2, dump_json(r.case_json)).bind(3, static_cast<std::int64_t>(r.shrunk ? 1 : 0));
    s.step();
    exec("COMMIT;");
  } catch (...) {
    exec("ROLLBACK;");
    throw;
  }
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
  // One transaction over every input, run by run: a bad row anywhere rolls
  // back everything (a merge is all or nothing), and only one run's totals
  // are in memory at a time (100 shard stores merge in flat memory).
  exec("BEGIN IMMEDIATE;");
  try {
    for (const std::string& other_path : paths) {
      Store other(other_path, false);  // validates it
      for (const auto& r : other.runs()) {
        const auto theirs = other.done_chunks(r.id);
        std::int64_t id = find_run(r.key);
        if (id < 0) id = add_run(r.key);
        const auto mine = done_chunks(id);
        std::size_t shared = 0;
        for (std::uint64_t ch : theirs) shared += std::binary_search(mine.begin(), mine.end(), ch);
        // Totals cannot be taken apart: a run is added whole when none of
        // its chunks is here yet, skipped when all are, refused in between.
        if (shared > 0 && shared < theirs.size())
          throw StoreError(other_path + ": campaign " + r.key.generator + " (seed " + std::to_string(r.key.seed) + "): " +
                           std::to_string(shared) + " of its " + std::to_string(theirs.size()) +
                           " done chunks are already in " + path_ +
                           " and the others are not; its figures cannot be added twice or in part "
                           "(merge each shard's store once, into a store that does not hold part of it)");
        auto add = other.totals(r.id);  // read (and checked) even when skipped: a bad row is refused
        if (shared == 0 && !theirs.empty()) {
          std::vector<std::pair<std::string, RoutineStats>> states;
          for (auto& [name, st] : add) states.emplace_back(name, std::move(st));
          add_done(id, std::move(states), theirs);
        }
        Stmt f(other.db_, "SELECT routine, generator, reason, bits, case_json, case_index, rowid FROM findings WHERE run=?");
        f.bind(1, r.id);
        std::vector<Finding> batch;
        while (f.step()) {
          try {
            batch.push_back(read_finding(f));
          } catch (const nlohmann::json::exception&) {
            throw StoreError(other_path + ": table findings, row " + std::to_string(f.i64(6)) + ": case_json is not JSON");
          }
          if (batch.size() == 1000) {
            insert_findings(id, batch);
            batch.clear();
          }
        }
        insert_findings(id, batch);
        cache_.erase(id);  // not kept: memory flat in the number of runs merged
      }
    }
    exec("COMMIT;");
  } catch (...) {
    cache_.clear();
    exec("ROLLBACK;");
    throw;
  }
}

}  // namespace graze
