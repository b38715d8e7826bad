// tests/src/test_util.hpp — what the src/ tests share: a temporary folder,
// and an SQL statement run on a campaign file (to craft stores).
#pragma once

#include <sqlite3.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

namespace graze::test {

// A fresh folder under /tmp, removed with everything in it.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char t[] = "/tmp/graze-test-XXXXXX";
    path = mkdtemp(t);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& f) const { return (path / f).string(); }
};

// Runs one statement on an SQLite file, `text` bound to its first ?, if any;
// true when it ran.
inline bool sql(const std::string& file, const char* statement, const std::string* text = nullptr) {
  sqlite3* db = nullptr;
  bool ok = sqlite3_open(file.c_str(), &db) == SQLITE_OK;
  sqlite3_stmt* st = nullptr;
  ok = ok && sqlite3_prepare_v2(db, statement, -1, &st, nullptr) == SQLITE_OK;
  if (ok && text) sqlite3_bind_text(st, 1, text->c_str(), -1, SQLITE_TRANSIENT);
  ok = ok && sqlite3_step(st) == SQLITE_DONE;
  sqlite3_finalize(st);
  sqlite3_close(db);
  return ok;
}

}  // namespace graze::test
