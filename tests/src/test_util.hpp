// tests/src/test_util.hpp — what the src/ tests share: a temporary folder,
// an SQL statement run on a campaign file (to craft stores), and the graze
// binary run as a user runs it.
#pragma once

#include <sqlite3.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <filesystem>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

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

// The integer a one-row query gives (−1 when it fails).
inline long long sql_count(const std::string& file, const char* query) {
  sqlite3* db = nullptr;
  long long n = -1;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_open(file.c_str(), &db) == SQLITE_OK && sqlite3_prepare_v2(db, query, -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    n = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

// A shell command, its standard error with its standard output: the text,
// and its exit status in `status` (−1 when it did not exit).
inline std::string shell(const std::string& cmd, int& status) {
  std::FILE* p = popen(("(" + cmd + ") 2>&1").c_str(), "r");
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  const int st = pclose(p);
  status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return text;
}

// graze with these arguments (a shell command line: redirections allowed):
// its exit status, standard output and standard error.
struct CommandResult {
  int status = -1;
  std::string out, err;
};
inline CommandResult graze_command(const std::string& args) {
  CommandResult r;
  char errfile[] = "/tmp/graze-test-err-XXXXXX";
  const int fd = mkstemp(errfile);
  close(fd);
  const std::string cmd = std::string(GRAZE_BINARY) + " " + args + " 2>" + errfile;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(errfile);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  std::filesystem::remove(errfile);
  return r;
}

// The first n bytes of file f.
inline std::string head(const std::string& f, std::size_t n) {
  std::ifstream in(f, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}
// A PNG's width and height from its IHDR chunk (bytes 16-23, big endian).
inline std::pair<unsigned, unsigned> png_size(const std::string& f) {
  const std::string h = head(f, 24);
  auto be = [&](int at) {
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(h[at + i]);
    return v;
  };
  return {be(16), be(20)};
}

// The JSON document in file f (a summary a command wrote).
inline nlohmann::json read_json(const std::string& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

// A triangle mesh as an OFF file's text, each double in 17 significant
// digits (read back exactly).
template <class Vs, class Ts>
std::string off_text(const Vs& vs, const Ts& ts) {
  std::ostringstream f;
  f << "OFF\n" << vs.size() << ' ' << ts.size() << " 0\n";
  char line[200];
  for (const auto& v : vs) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", v[0], v[1], v[2]);
    f << line;
  }
  for (const auto& t : ts) f << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return f.str();
}

}  // namespace graze::test
