// Input nobody planned for: each class of hostile or careless input, as a
// user would give it, answered with a clear error (exit 2) or handled —
// never a crash, a hang, a silent pass or lost output.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/src/test_util.hpp"

namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("graze-hostile-" + std::to_string(::getpid()) + "-" + name);
}

using Result = graze::test::CommandResult;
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
  EXPECT_EQ(count_rows(into, "chunks"), 0);  // not even a's: all or nothing
  EXPECT_EQ(count_rows(into, "findings"), 0);
  exec_sql(a, "UPDATE chunks SET state='[1' WHERE rowid=(SELECT min(rowid) FROM chunks)");
  const auto into2 = temp("m-into2.db").string();
  std::filesystem::remove(into2);
  const Result r2 = sh("merge " + a + " --into " + into2);
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.err.find("table chunks, row"), std::string::npos) << r2.err;
  EXPECT_EQ(count_rows(into2, "chunks"), 0);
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
