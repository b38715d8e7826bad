// Input nobody planned for: each class of hostile or careless input, as a
// user would give it, answered with a clear error (exit 2) or handled —
// never a crash, a hang, a silent pass or lost output.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "tests/src/test_util.hpp"

namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("graze-hostile-" + std::to_string(::getpid()) + "-" + name);
}

using Result = graze::test::CommandResult;
using graze::test::shell;
Result sh(const std::string& args) { return graze::test::graze_command(args); }

std::string write(const std::string& name, const std::string& text) {
  const auto p = temp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

const std::string sphere = R"({"id":"ok","kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})";

// Every line of output is JSON, one per input line, whatever bytes the bad
// lines held (a parse error quotes them).
TEST(Hostile, InvalidUtf8InALineGivesAValidJsonErrorAndTheRestIsKept) {
  const std::string bad1 = "{\"id\":\"v2\",\"kind\":\xc3}";          // a lead byte with no continuation
  const std::string bad2 = "{\"id\":\"\xff\xfe\",\"kind\":\"sphere\"}";  // invalid bytes inside a string
  const std::string f = write("utf8.jsonl", sphere + "\n" + bad1 + "\n" + bad2 + "\n" + sphere + "\n");
  const Result r = sh("classify " + f + " | cat");  // a pipe: output must not be lost
  std::istringstream in(r.out);
  std::string line;
  int n = 0, errors = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);  // throws (fails the test) on invalid JSON
    ++n;
    errors += j.contains("error");
  }
  EXPECT_EQ(n, 4);
  EXPECT_EQ(errors, 2);
}

TEST(Hostile, AnIdNestedDeepIsAnErrorNotAStackOverflow) {
  std::string deep = "{\"id\":" + std::string(100000, '[') + std::string(100000, ']') +
                     R"(,"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})";
  const std::string f = write("deep.jsonl", deep + "\n" + sphere + "\n");
  const Result r = sh("classify " + f);
  EXPECT_EQ(r.status, 1);  // some lines had errors
  std::istringstream in(r.out);
  std::string l1, l2;
  ASSERT_TRUE(std::getline(in, l1) && std::getline(in, l2)) << r.out;
  EXPECT_NE(nlohmann::json::parse(l1)["error"].get<std::string>().find("field \"id\""), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(l2)["verdict"], "hit");
}

// Meaningless arguments are refused with the argument's name, exit 2.
TEST(Hostile, MeaninglessRunArgumentsAreRefused) {
  const std::string run = "run --generator sphere/uniform --count 100 --quiet ";
  for (const char* a : {"--chunk -5", "--chunk 0", "--chunk 18446744073709551615", "--threads 1000", "--threads 0",
                        "--time-budget -1", "--time-budget nan", "--finding-bits nan", "--finding-bits -1",
                        "--seed 18446744073709551616", "--seed -1"}) {
    const Result r = sh(run + a);
    EXPECT_EQ(r.status, 2) << a;
    const std::string name = std::string(a).substr(0, std::string(a).find(' '));
    EXPECT_NE(r.err.find(name), std::string::npos) << a << ": " << r.err;
  }
  EXPECT_EQ(sh(run + "--routines ''").status, 2);  // no routine: nothing would be measured
  EXPECT_EQ(sh(run + "--chunk 7").status, 0);
}

TEST(Hostile, MeaninglessSearchAndShrinkArgumentsAreRefused) {
  EXPECT_EQ(sh("search --routine sphere/textbook/f64 --generator sphere/uniform --budget 0").status, 2);
  EXPECT_EQ(sh("search --routine sphere/textbook/f64 --generator sphere/uniform --budget -1").status, 2);
  const std::string f = write("one.jsonl", sphere + "\n");
  EXPECT_EQ(sh("shrink --routine sphere/textbook/f64 --min-bits nan " + f).status, 2);
  EXPECT_EQ(sh("shrink --routine sphere/textbook/f64 --min-bits 0 " + f).status, 2);
}

// A gate on a figure no routine has is an error, not a pass; so is a NaN.
TEST(Hostile, AGateOnAnUnknownFigureIsAnError) {
  const auto s = temp("gate.json").string();
  ASSERT_EQ(sh("run --generator sphere/uniform --count 200 --quiet --routines sphere/textbook/f64 --json " + s).status, 0);
  for (const char* c : {"misclassifed>0", "bits>0", "routine>0"}) {
    const Result r = sh("diff " + s + " " + s + " --fail-if '" + c + "'");
    EXPECT_EQ(r.status, 2) << c;
    EXPECT_NE(r.err.find("no routine has a number"), std::string::npos) << r.err;
  }
  EXPECT_EQ(sh("diff " + s + " " + s + " --fail-if 'misclassified>nan'").status, 2);
  EXPECT_EQ(sh("diff " + s + " " + s + " --fail-if 'misclassified>0'").status, 0);
  EXPECT_EQ(sh("run --generator sphere/uniform --count 50 --quiet --fail-if 'misclassifed>0'").status, 2);
}

TEST(Hostile, ASummaryWithOddRoutineEntriesIsRefused) {
  const std::string f = write("odd.json", R"({"schema":"graze.run/1","routines":[1,{"routine":7},{"x":1}]})");
  const Result r = sh("diff " + f + " " + f);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("routines[0]"), std::string::npos) << r.err;
}

// Writes that fail are errors: a full disk, a path that cannot be written
// (found before the work, not after it).
TEST(Hostile, WritesThatFailAreErrors) {
  EXPECT_EQ(sh("run --generator sphere/uniform --count 100 --quiet --json /dev/full").status, 2);
  const Result r = sh("run --generator sphere/uniform --count 100000000 --quiet --json /nonexistent/dir/s.json");
  EXPECT_EQ(r.status, 2);  // at once: 10^8 cases would take minutes
  EXPECT_NE(r.err.find("/nonexistent/dir/s.json"), std::string::npos) << r.err;
  const std::string f = write("w.jsonl", sphere + "\n");
  EXPECT_EQ(sh("classify " + f + " > /dev/full").status, 2);
  const auto db = temp("w.db").string();
  std::filesystem::remove(db);
  ASSERT_EQ(sh("run --generator sphere/uniform --count 100 --quiet --db " + db).status, 0);
  EXPECT_EQ(sh("report " + db + " --html /dev/full").status, 2);
  EXPECT_EQ(sh("report " + db + " --md /dev/full").status, 2);
  EXPECT_EQ(sh("search --routine sphere/textbook/f64 --generator sphere/uniform --budget 10 --json /dev/full").status, 2);
}

// --resume of a campaign that is not in the store would start another one
// quietly: refused, naming the argument that differs.
TEST(Hostile, ResumeWithOtherArgumentsIsRefusedNamingThem) {
  const auto db = temp("resume.db").string();
  std::filesystem::remove(db);
  ASSERT_EQ(sh("run --generator sphere/uniform --count 200 --seed 3 --quiet --db " + db).status, 0);
  const Result r = sh("run --generator sphere/uniform --count 200 --seed 4 --quiet --resume --db " + db);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--seed 3 (here 4)"), std::string::npos) << r.err;
  const Result c = sh("run --generator sphere/uniform --count 300 --seed 3 --quiet --resume --db " + db);
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("--count 200 (here 300)"), std::string::npos) << c.err;
  EXPECT_EQ(sh("run --generator sphere/uniform --count 200 --seed 3 --quiet --resume --db " + db).status, 0);
}

// Chunks are computed, not listed: 10^12 cases of one-case chunks under a
// one-second budget cost no memory and stop on time.
TEST(Hostile, AHugeCountUnderATimeBudgetStopsOnTime) {
  const Result r = sh("run --generator sphere/uniform --count 1e12 --chunk 1 --time-budget 1 --quiet --threads 1 "
                      "--routines sphere/textbook/f64");
  EXPECT_EQ(r.status, 0) << r.err;
}

void exec_sql(const std::string& db, const std::string& statement) {
  EXPECT_TRUE(graze::test::sql(db, statement.c_str())) << statement;
}
long long count_rows(const std::string& db, const std::string& table) {
  sqlite3* h = nullptr;
  sqlite3_open(db.c_str(), &h);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, ("SELECT count(*) FROM " + table).c_str(), -1, &s, nullptr);
  long long n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  sqlite3_close(h);
  return n;
}

// A corrupt row makes a merge fail whole, naming the store, the table and
// the row; the target is left as it was.
TEST(Hostile, AMergeWithACorruptRowIsAllOrNothing) {
  const auto a = temp("m-a.db").string(), b = temp("m-b.db").string(), into = temp("m-into.db").string();
  for (const auto& f : {a, b, into}) std::filesystem::remove(f);
  ASSERT_EQ(sh("run --generator sphere/grazing --count 2000 --chunk 500 --quiet --routines sphere/textbook/f32 --db " + a).status, 0);
  ASSERT_EQ(sh("run --generator sphere/far --count 2000 --chunk 500 --quiet --routines sphere/textbook/f32 --db " + b).status, 0);
  ASSERT_GT(count_rows(b, "findings"), 0);
  exec_sql(b, "UPDATE findings SET case_json='{not json' WHERE rowid=(SELECT min(rowid) FROM findings)");
  const Result r = sh("merge " + a + " " + b + " --into " + into);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(b), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("table findings, row"), std::string::npos) << r.err;
  EXPECT_EQ(count_rows(into, "totals"), 0);  // not even a's: all or nothing
  EXPECT_EQ(count_rows(into, "findings"), 0);
  exec_sql(a, "UPDATE totals SET state='[1' WHERE rowid=(SELECT min(rowid) FROM totals)");
  const auto into2 = temp("m-into2.db").string();
  std::filesystem::remove(into2);
  const Result r2 = sh("merge " + a + " --into " + into2);
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.err.find("table totals, row"), std::string::npos) << r2.err;
  EXPECT_EQ(count_rows(into2, "totals"), 0);
  EXPECT_EQ(count_rows(into2, "findings"), 0);
}

// Shards and the unsharded run of one campaign, in one store, would be
// summed twice: refused, by run and by merge.
TEST(Hostile, ShardsOfAnotherLayoutAreRefused) {
  const auto one = temp("l-one.db").string(), s0 = temp("l-s0.db").string(), into = temp("l-into.db").string();
  for (const auto& f : {one, s0, into}) std::filesystem::remove(f);
  const std::string c = "run --generator sphere/uniform --count 1000 --quiet --routines sphere/textbook/f64 ";
  ASSERT_EQ(sh(c + "--db " + one).status, 0);
  ASSERT_EQ(sh(c + "--shard 0/2 --db " + s0).status, 0);
  const Result r = sh("merge " + one + " " + s0 + " --into " + into);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("twice"), std::string::npos) << r.err;
  EXPECT_EQ(sh(c + "--shard 1/2 --db " + one).status, 2);
}

TEST(Hostile, AFindingIdMustBeHexDigits) {
  const auto db = temp("id.db").string();
  std::filesystem::remove(db);
  ASSERT_EQ(sh("run --generator sphere/grazing --count 500 --quiet --routines sphere/textbook/f32 --db " + db).status, 0);
  const Result r = sh("replay --db " + db + " '%'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a finding id"), std::string::npos) << r.err;
}

// Regression (issue 16): a ray in a polygon's plane far from it was
// `in-plane` (boundary: every answer excused) while the same triangle as a
// mesh said `miss`. An in-plane ray that does not meet the polygon is a
// miss; one that does is boundary; polygons and meshes agree.
TEST(Hostile, AnInPlaneRayThatMissesIsAMissForPolygonsAndMeshes) {
  const std::string tri = R"([["0x0p+0","0x0p+0","0x0p+0"],["0x1p+0","0x0p+0","0x0p+0"],["0x0p+0","0x1p+0","0x0p+0"]])";
  const std::string far = R"({"o":["-0x1p+0","0x1.e848p+19","0x0p+0"],"d":["0x1p+0","0x0p+0","0x0p+0"]})";
  const std::string through = R"({"o":["-0x1p+0","0x1p-2","0x0p+0"],"d":["0x1p+0","0x0p+0","0x0p+0"]})";
  const std::string f = write("inplane.jsonl",
                              R"({"id":"p-far","kind":"polygon","ray":)" + far + R"(,"vertices":)" + tri + "}\n" +
                                  R"({"id":"m-far","kind":"mesh","ray":)" + far + R"(,"vertices":)" + tri +
                                  R"(,"triangles":[[0,1,2]]})" + "\n" + R"({"id":"p-through","kind":"polygon","ray":)" +
                                  through + R"(,"vertices":)" + tri + "}\n");
  const Result r = sh("classify " + f);
  std::istringstream in(r.out);
  std::string l;
  std::vector<nlohmann::json> out;
  while (std::getline(in, l)) out.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(out.size(), 3u) << r.out;
  EXPECT_EQ(out[0]["verdict"], "miss") << out[0].dump();
  EXPECT_EQ(out[1]["verdict"], "miss") << out[1].dump();
  EXPECT_EQ(out[2]["verdict"], "in-plane") << out[2].dump();
}

// Trailing text after a hex float is an error, not ignored: "0x1p0\0junk"
// read as 1 (a NUL ended the text), "0x1@1" as 16 (MPFR's '@' exponent).
TEST(Hostile, TrailingTextAfterAHexFloatIsAnError) {
  const std::string f = write("hex.jsonl",
                              R"({"id":"nul","kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":"0x1p0\u0000junk"})"
                              "\n"
                              R"({"id":"at","kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":"0x1@1"})"
                              "\n");
  const Result r = sh("classify " + f);
  std::istringstream in(r.out);
  std::string l;
  int errors = 0, n = 0;
  while (std::getline(in, l)) {
    ++n;
    const auto j = nlohmann::json::parse(l);
    errors += j.contains("error") && j["error"].get<std::string>().find("radius") != std::string::npos;
  }
  EXPECT_EQ(n, 2);
  EXPECT_EQ(errors, 2) << r.out;
}

TEST(Hostile, ANumberBeyondDoubleStillEchoesTheLinesId) {
  const std::string f = write("big.jsonl",
                              R"({"id":"huge","kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1e999})"
                              "\n");
  const Result r = sh("classify " + f);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["id"], "huge");
  EXPECT_NE(j["error"].get<std::string>().find("beyond the range of double"), std::string::npos);
}

TEST(Hostile, AnUnknownCommandIsNamed) {
  const Result r = sh("bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown command 'bogus'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("classify"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// A store whose write lock another process holds (a client with an open
// transaction) is waited for, with one line saying so, then refused with
// exit 2 naming the store and the wait; the rest of the campaign is still
// there to resume.
TEST(Hostile, ALockedStoreIsWaitedForThenRefusedClearly) {
  const auto db = temp("locked.db").string();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
  const std::string c = "run --generator sphere/uniform --count 4000 --chunk 1000 --quiet --routines sphere/textbook/f64 --db " + db;
  ASSERT_EQ(sh(c + " --time-budget 0.000001").status, 0);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "BEGIN IMMEDIATE;", nullptr, nullptr, nullptr), SQLITE_OK);
  setenv("GRAZE_STORE_WAIT", "1.5", 1);
  const Result r = sh(c + " --resume");
  unsetenv("GRAZE_STORE_WAIT");
  sqlite3_exec(h, "ROLLBACK;", nullptr, nullptr, nullptr);
  sqlite3_close(h);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("waiting for the campaign store"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(db + ": the store stayed locked by another process for 1 s"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
  const Result again = sh(c + " --resume");  // free again: the campaign completes
  EXPECT_EQ(again.status, 0) << again.err;
}

// A store the user may only read, in a folder the user may not write (a
// colleague's campaign, read-only media), is reported: opened read-only.
TEST(Hostile, AReadOnlyStoreIsReported) {
  const auto dir = temp("ro-store");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directory(dir);
  const auto db = (dir / "c.db").string();
  ASSERT_EQ(sh("run --generator sphere/grazing --count 2000 --quiet --routines sphere/textbook/f32 --db " + db).status, 0);
  std::filesystem::permissions(db, std::filesystem::perms::owner_read | std::filesystem::perms::group_read |
                                       std::filesystem::perms::others_read);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
                                        std::filesystem::perms::group_read | std::filesystem::perms::group_exec |
                                        std::filesystem::perms::others_read | std::filesystem::perms::others_exec);
  // root may write anything: the report is made as nobody.
  const std::string as = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const auto out = temp("ro-report.json").string();
  std::filesystem::remove(out);
  int st = 0;
  const std::string text = shell(as + GRAZE_BINARY + " report " + db + " --json " + out + " 2>&1", st);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  EXPECT_EQ(st, 0) << text;
  EXPECT_EQ(text.find("not a graze campaign"), std::string::npos) << text;
  std::ifstream in(out);
  std::stringstream report;
  report << in.rdbuf();
  EXPECT_NE(report.str().find("sphere/textbook/f32"), std::string::npos) << text;
  std::filesystem::remove(out);
  std::filesystem::remove_all(dir);
}

// Two processes creating one store at once: both runs succeed (the second
// finds the tables the first made), neither says "table meta already exists".
// About one race in thirty failed with "the store stayed locked ... 60 s" at
// once: SQLite answers SQLITE_BUSY without calling the busy handler when two
// connections switching a new store to WAL could deadlock; the open is now
// tried again. Twenty rounds make a regression likely to show.
TEST(Hostile, TwoProcessesCreatingOneStoreBothWork) {
  for (int round = 0; round < 20; ++round) {
    const auto db = temp("race.db").string();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
    const std::string a = "run --generator sphere/uniform --count 500 --quiet --routines sphere/textbook/f64 --db " + db;
    const std::string b = "run --generator sphere/far --count 500 --quiet --routines sphere/textbook/f64 --db " + db;
    int st = 0;
    const std::string both = std::string(GRAZE_BINARY);
    const std::string text = shell("(" + both + " " + a + " & " + both + " " + b + "; wait) 2>&1", st);
    EXPECT_EQ(text.find("already exists"), std::string::npos) << text;
    EXPECT_EQ(text.find("graze run: " + db), std::string::npos) << text;
    EXPECT_EQ(graze::test::sql_count(db, "SELECT count(*) FROM runs"), 2) << text;
  }
}

// `replay` with f64 routines only says nothing of the inputs rounded to
// f32 (it printed "verdict )": an f32 answer never computed).
TEST(Hostile, AReplayWithoutF32RoutinesSaysNothingOfF32Inputs) {
  const auto f = write("replay64.jsonl",
                       R"({"id":"r","kind":"sphere","center":[0,0,0],"radius":1,"ray":{"o":[0,0,-5],"d":[0,0,1]}})" "\n");
  const Result r = sh("replay " + f + " --routines sphere/textbook/f64");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("exact: hit"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("rounded to f32"), std::string::npos) << r.out;
  const Result both = sh("replay " + f + " --routines sphere/textbook/*");
  EXPECT_EQ(both.out.find("verdict )"), std::string::npos) << both.out;
}

// A run of given cases keeps the worst cases by position and puts each
// case back once at the end; a case larger than 1 MiB as JSON (here a mesh
// of 33 800 triangles) is named, not copied into every routine's list (the
// summary of one 10^5-triangle mesh and 18 mesh routines was 62 MB, and the
// run peaked at 1.4 GB for three of them).
TEST(Hostile, ALargeGivenCaseIsNamedNotCopiedIntoEveryWorstList) {
  std::ostringstream big;
  const int n = 130;
  big << R"({"id":"big","kind":"mesh","ray":{"o":[0.05,0.06,1],"d":[0.001,0.002,-1]},"vertices":[)";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) big << (i || j ? "," : "") << "[" << i << "e-3," << j << "e-3,0]";
  big << R"(],"triangles":[)";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      big << (i || j ? "," : "") << "[" << a << "," << b << "," << d << "],[" << a << "," << d << "," << c << "]";
    }
  big << "]}\n";
  const auto f = write("bigmesh.jsonl",
                       big.str() + R"({"id":"small","kind":"mesh","ray":{"o":[0.2,0.2,1],"d":[0.001,0.002,-1]},)"
                                   R"("vertices":[[0,0,0.1],[1,0,0.3],[0,1,0.7]],"triangles":[[0,1,2]]})" "\n");
  const auto out = temp("bigmesh-summary.json").string();
  const Result r = sh("run --cases " + f + " --routines 'mesh/*' --quiet --json " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_LT(text.size(), 400000u);
  const auto j = nlohmann::json::parse(text);
  int named = 0, embedded = 0;
  for (const auto& rt : j["routines"])
    for (const auto& w : rt["worst"]) {
      if (w["id"] == "big") {
        ++named;
        EXPECT_FALSE(w.contains("triangles"));
        EXPECT_NE(w["case_omitted"].get<std::string>().find("case 1 of " + f), std::string::npos) << w.dump();
      } else {
        ++embedded;
        EXPECT_EQ(w["triangles"].size(), 1u) << w.dump();
      }
    }
  EXPECT_GT(named, 0);
  EXPECT_GT(embedded, 0);
}

// Two processes resuming one campaign in one store at once (the README's
// "several processes may write one store"): each chunk is counted once, and
// both end with the figures of one run of the campaign.
TEST(Hostile, TwoProcessesResumingOneCampaignCountEachChunkOnce) {
  const auto db = temp("two-resume.db").string();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
  const std::string c = "run --generator sphere/grazing --count 20000 --chunk 200 --seed 3 --routines "
                        "sphere/textbook/f64 --threads 1 --quiet";
  ASSERT_EQ(sh(c + " --db " + db + " --time-budget 0.000001").status, 0);
  const std::string bin = GRAZE_BINARY, a = temp("two-a.json").string(), b = temp("two-b.json").string();
  int st = 0;
  const std::string text = shell(bin + " " + c + " --db " + db + " --resume --json " + a + " & " + bin + " " + c +
                                     " --db " + db + " --resume --json " + b + "; wait",
                                 st);
  const auto f = temp("two-fresh.json").string();
  ASSERT_EQ(sh(c + " --json " + f).status, 0);
  auto routines_of = [](const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in)["routines"];
  };
  const auto fresh = routines_of(f);
  EXPECT_EQ(routines_of(a), fresh) << text;
  EXPECT_EQ(routines_of(b), fresh) << text;
  EXPECT_EQ(graze::test::sql_count(db, "SELECT count(*) FROM done"), 100);
}

// ---------------------------------------------------------------- counts a file cannot hold

// A 4 GB address-space limit for the command that follows, in the plain
// build (mimalloc's abort on a failed `new` is what it catches); ASan maps
// terabytes of shadow memory and cannot run under one.
std::string memory_limit() {
#ifdef __SANITIZE_ADDRESS__
  return "";
#else
  return "ulimit -v 4000000; ";
#endif
}

// Little-endian bytes of a value, for binary files written by hand.
template <class T> std::string bytes_of(T v) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  return s;
}

const std::string ply_head =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face FACES\nproperty list uint int vertex_indices\nend_header\n";
std::string ply_body(std::uint32_t list_length) {
  std::string b;
  for (float x : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) b += bytes_of(x);
  b += bytes_of(list_length);
  for (std::int32_t i : {0, 1, 2}) b += bytes_of(i);
  return b;
}
std::string with_faces(std::string head, const std::string& n) { return head.replace(head.find("FACES"), 5, n); }

struct BadMesh {
  const char* name;  // the test's name and the file's
  std::string text;
  const char* expect;  // in the message
};
void PrintTo(const BadMesh& b, std::ostream* os) { *os << b.name; }

// Regression: a 48-byte OFF whose face claims 2^40 vertices, or a binary
// PLY list of 0xffffffff items, aborted graze with no message under a
// memory limit (mimalloc aborts on a failed `new`) and took the machine's
// memory without one. Now every count is held against the bytes left and
// the file is named, in the plain build too (under a 4 GB limit here).
class CountsBeyondTheFile : public ::testing::TestWithParam<BadMesh> {};
TEST_P(CountsBeyondTheFile, AreAnErrorNamingTheFileUnderAMemoryLimit) {
  const BadMesh& b = GetParam();
  const std::string f = write(b.name, b.text);
  int status = 0;
  const std::string out = shell(memory_limit() + std::string(GRAZE_BINARY) + " run --generator mesh/file:" + f +
                                    " --routines 'mesh/watertight/f64' --count 10 --quiet",
                                status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find(f), std::string::npos) << out;
  EXPECT_NE(out.find(b.expect), std::string::npos) << out;
}
INSTANTIATE_TEST_SUITE_P(
    Hostile, CountsBeyondTheFile,
    ::testing::Values(
        BadMesh{"face_of_2e40.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1099511627776 0 1 2\n", "a face of 1099511627776"},
        BadMesh{"vertices_2e40.off", "OFF\n1099511627776 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "line 2: claims 1099511627776 vertices"},
        BadMesh{"list_ffffffff.ply", with_faces(ply_head, "1") + ply_body(0xffffffffu), "a list of 4294967295 items"},
        BadMesh{"faces_2e40.ply", with_faces(ply_head, "1099511627776") + ply_body(3), "claims 1099511627776 face records"},
        BadMesh{"triangles_ffffffff.stl", std::string(80, 'x') + bytes_of(std::uint32_t{0xffffffffu}) + std::string(50, '\0'),
                "claims 4294967295 triangles"},
        BadMesh{"mesh.vtp", "<VTKFile/>", "a mesh file is .off, .ply, .obj or .stl"}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (auto& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

// The same files, well formed, are read (the checks refuse no honest file).
TEST(Hostile, HonestMeshFilesOfEachFormatAreRead) {
  const std::string files[] = {write("ok.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                               write("ok.ply", with_faces(ply_head, "1") + ply_body(3)),
                               write("ok.stl", std::string(80, 'x') + bytes_of(std::uint32_t{1}) + [] {
                                 std::string t;
                                 for (float x : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) t += bytes_of(x);
                                 return t + std::string(2, '\0');
                               }()),
                               write("ok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")};
  for (const auto& f : files) {
    const Result r = sh("run --generator mesh/file:" + f + " --routines 'mesh/watertight/f64' --count 10 --quiet");
    EXPECT_EQ(r.status, 0) << f << ": " << r.err;
  }
}

// ---------------------------------------------------------------- report inputs that never end

// A campaign store for the report tests, and a report of it already written.
struct ReportFolder {
  std::filesystem::path dir = temp("report-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
  ReportFolder() {
    std::filesystem::create_directories(dir / "images");
    const Result r = sh("run --generator sphere/uniform --routines 'sphere/textbook/f64' --count 200 --quiet --db " +
                        (dir / "c.db").string());
    EXPECT_EQ(r.status, 0) << r.err;
    const Result h = sh("report " + (dir / "c.db").string() + " --html " + (dir / "report.html").string());
    EXPECT_EQ(h.status, 0) << h.err;
  }
  ~ReportFolder() { std::filesystem::remove_all(dir); }
  std::uintmax_t html_size() const { return std::filesystem::file_size(dir / "report.html"); }
};

// Regression: a render folder holding x.json -> /dev/zero was read until
// memory ran out (exit 134), and a FIFO named *.json blocked for ever. Now
// only regular files are read; the others are named and left out.
TEST(Hostile, ARenderFolderWithADeviceAndAFifoIsReadAndTheyAreLeftOut) {
  ReportFolder f;
  std::filesystem::create_symlink("/dev/zero", f.dir / "images" / "zero.json");
  ASSERT_EQ(mkfifo((f.dir / "images" / "fifo.json").c_str(), 0600), 0);
  int status = 0;
  const std::string out = shell(memory_limit() + "timeout 60 " + std::string(GRAZE_BINARY) + " report " +
                                    (f.dir / "c.db").string() + " --html " + (f.dir / "report.html").string() +
                                    " --render " + (f.dir / "images").string(),
                                status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("zero.json: not a render summary graze can read (not a regular file)"), std::string::npos) << out;
  EXPECT_NE(out.find("fifo.json: not a render summary graze can read (not a regular file)"), std::string::npos) << out;
  EXPECT_GT(f.html_size(), 1000u);
}

// Regression: a FIFO passed as --baseline blocked for ever.
TEST(Hostile, AFifoAsABaselineIsRefused) {
  ReportFolder f;
  ASSERT_EQ(mkfifo((f.dir / "old.db").c_str(), 0600), 0);
  int status = 0;
  const std::string out = shell("timeout 60 " + std::string(GRAZE_BINARY) + " report " + (f.dir / "c.db").string() +
                                    " --md " + (f.dir / "r.md").string() + " --baseline " + (f.dir / "old.db").string(),
                                status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("old.db: not a regular file"), std::string::npos) << out;
}

// Regression: a report that failed after its outputs were opened left an
// earlier report.html at 0 bytes. Now outputs are written beside and renamed.
TEST(Hostile, AReportThatFailsLeavesTheEarlierOutputWhole) {
  ReportFolder f;
  const auto before = f.html_size();
  const Result r = sh("report " + (f.dir / "c.db").string() + " --html " + (f.dir / "report.html").string() +
                      " --baseline " + (f.dir / "missing.db").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(f.html_size(), before);
  for (const auto& e : std::filesystem::directory_iterator(f.dir))  // no temporary file left beside it
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// Regression: one 56 KB summary naming one 16 MiB PNG 200 times took 3.5 GB
// and aborted. Now an image is inlined once, and the others are named.
TEST(Hostile, AnImageNamedTwiceIsInlinedOnce) {
  ReportFolder f;
  std::string png = "\x89PNG\r\n\x1a\n";
  png.resize(8u << 20, '\0');
  std::ofstream(f.dir / "images" / "big.png", std::ios::binary) << png;
  nlohmann::json j = {{"schema", "graze.render/1"}, {"scene", "x"}, {"width", 1}, {"height", 1}, {"routines", nlohmann::json::array()}};
  for (int i = 0; i < 200; ++i)
    j["routines"].push_back({{"routine", "scene/naive/f" + std::to_string(i)},
                             {"pixels", nlohmann::json::object()},
                             {"bits", {{"measured", 0}, {"mean", nullptr}, {"max", nullptr}}},
                             {"png", "big.png"}});
  std::ofstream(f.dir / "images" / "x.json") << j.dump();
  int status = 0;
  const std::string out = shell(memory_limit() + std::string(GRAZE_BINARY) + " report " + (f.dir / "c.db").string() +
                                    " --html " + (f.dir / "report.html").string() + " --render " +
                                    (f.dir / "images").string(),
                                status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("image 'big.png' is already shown (x, scene/naive/f0)"), std::string::npos) << out.substr(0, 2000);
}

// ---------------------------------------------------------------- cameras

std::string camera_scene(const std::string& right, int side) {
  return R"({"camera":{"eye":[0,0,0],"corner":[-0.5,-0.5,0],"right":)" + right + R"(,"up":[0,1,0],"width":)" +
         std::to_string(side) + R"(,"height":)" + std::to_string(side) +
         R"(},"objects":[{"kind":"sphere","center":[0,0,5],"radius":1}]})";
}

// Regression: a pixel centre on the eye was "internal error (a bug)", and
// right = 1e308 (a direction beyond the doubles) too: field errors now.
TEST(Hostile, ACameraWhosePixelRayHasNoDirectionIsAFieldError) {
  const auto png = temp("camera-png");
  const Result eye = sh("render " + write("eye.json", camera_scene("[1,0,0]", 1)) + " --png " + png.string());
  EXPECT_EQ(eye.status, 2) << eye.err;
  EXPECT_NE(eye.err.find("camera: pixel (0, 0): its centre is the eye"), std::string::npos) << eye.err;
  EXPECT_EQ(eye.err.find("internal error"), std::string::npos) << eye.err;
  const Result huge = sh("render " + write("huge.json", camera_scene("[1e308,0,0]", 4)) + " --png " + png.string());
  EXPECT_EQ(huge.status, 2) << huge.err;
  EXPECT_NE(huge.err.find("camera: pixel (2, 0): its ray's direction overflows"), std::string::npos) << huge.err;
  std::filesystem::remove_all(png);
}

// Regression: a camera one pixel wide crashed (SIGSEGV) drawing its heat
// scale bar (0/0 as a palette index).
TEST(Hostile, ACameraOnePixelWideIsDrawn) {
  const auto png = temp("camera1-png");
  const Result r = sh("render " + write("one.json", camera_scene("[1e200,0,0]", 1)) + " --png " + png.string());
  EXPECT_EQ(r.status, 0) << r.err;
  std::filesystem::remove_all(png);
}

// ---------------------------------------------------------------- baselines

// A store whose routines are renamed by SQL (as a store from another graze,
// or an edited one, would name them).
void rename_routine(const std::filesystem::path& db, const std::string& from, const std::string& to) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  for (const char* table : {"totals", "chunks"}) {
    const std::string sql = std::string("UPDATE ") + table + " SET routine='" + to + "' WHERE routine='" + from + "'";
    EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  }
  sqlite3_close(h);
}

// Regression: the Markdown comparison left out routines present in only one
// campaign (JSON and HTML listed them), and a store naming a family or type
// this graze does not know (f128) lost those routines in silence.
TEST(Hostile, ABaselineComparisonKeepsEveryRoutineItCannotCompare) {
  const auto dir = temp("baseline");
  std::filesystem::create_directories(dir);
  const std::string a = (dir / "a.db").string(), b = (dir / "b.db").string();
  ASSERT_EQ(sh("run --generator sphere/uniform --routines 'sphere/textbook/*' --count 300 --quiet --db " + a).status, 0);
  std::filesystem::copy_file(a, b);
  rename_routine(b, "sphere/textbook/f80", "sphere/textbook/f128");
  rename_routine(b, "sphere/textbook/f32", "torus/weird/f64");
  const Result r = sh("report " + b + " --md " + (dir / "r.md").string() + " --json " + (dir / "r.json").string() +
                      " --baseline " + a);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir / "r.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("Only in the baseline: `sphere/textbook/f32` on sphere/uniform, `sphere/textbook/f80` on sphere/uniform"),
            std::string::npos) << md;
  EXPECT_NE(md.find("`sphere/textbook/f128` on sphere/uniform (a type this graze does not know ('f128'), 300 cases)"),
            std::string::npos) << md;
  EXPECT_NE(md.find("`torus/weird/f64` on sphere/uniform (a family this graze does not know ('torus'), 300 cases)"),
            std::string::npos) << md;
  EXPECT_NE(r.err.find("routine 'sphere/textbook/f128' on sphere/uniform: a type this graze does not know"), std::string::npos)
      << r.err;
  std::ifstream jin(dir / "r.json");
  const auto j = nlohmann::json::parse(jin);
  EXPECT_EQ(j["campaigns"][0]["summary"]["unknown_routines"].size(), 2u);
  EXPECT_EQ(j["comparison"]["unknown"].size(), 2u);
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- the oracle's time

// Regression: one degree-6 implicit case (a superellipsoid of radii 2^-1000
// and 2^1000) cost the exact oracle some 25 s, in the signs of its normal at
// the root (thousands of exact bisections), and a campaign waited. Now a
// case the oracle cannot decide within --case-budget is given up as
// over-budget — counted, a finding, never guessed — and the run goes on.
TEST(Hostile, ACaseTheOracleCannotDecideInBudgetIsGivenUpAndCounted) {
  const std::string slow =
      R"({"kind":"implicit","ray":{"o":[-10,"0x1p-1000",0.2],"d":[1,"0x1p-900","0x1p-1070"]},)"
      R"("superellipsoid":{"center":[0,1,0],"radii":["0x1p-1000",2,"0x1p+1000"],"n":6}})";
  const std::string f = write("slow.jsonl", slow + "\n" + R"({"kind":"implicit","ray":{"o":[-10,0,0],"d":[1,0,0]},"torus":{"center":[0,0,0],"axis":"z","R":2,"r":1}})" "\n");
  const auto out = temp("slow.json");
  const Result r = sh("run --cases " + f + " --routines 'implicit/newton/f64' --case-budget 0.5 --quiet --json " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  const auto& rt = j["routines"][0];
  EXPECT_EQ(rt["cases"], 2);
  EXPECT_EQ(rt["over_budget"], 1);
  EXPECT_EQ(rt["strict"], 1);  // the torus, decided
  bool named = false;
  for (const auto& w : rt["worst"]) named = named || w["graze"]["reason"] == "over-budget";
  EXPECT_TRUE(named);
  EXPECT_EQ(sh("run --cases " + f + " --case-budget 0 --quiet").status, 2);  // a budget of nothing is refused
}

}  // namespace
