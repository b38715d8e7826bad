// The graze binary as a user runs it: output, errors and exit statuses.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <algorithm>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "tests/src/test_util.hpp"

namespace {

struct Result {
  int status = -1;
  std::string out;
};

Result sh(const std::string& args) {
  Result r;
  std::string cmd = std::string(GRAZE_BINARY) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::vector<nlohmann::json> lines(const std::string& s) {
  std::vector<nlohmann::json> v;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) v.push_back(nlohmann::json::parse(l));
  return v;
}

const std::string data = GRAZE_TEST_DATA;

TEST(Cli, ClassifyMixedFile) {
  auto r = sh("classify " + data + "/mixed.jsonl");
  EXPECT_EQ(r.status, 0);
  auto v = lines(r.out);
  ASSERT_EQ(v.size(), 7u);  // the blank line is skipped
  EXPECT_EQ(v[0]["verdict"], "hit");
  EXPECT_EQ(v[0]["t"], "0x1p+2");
  EXPECT_EQ(v[1]["verdict"], "tangent");
  EXPECT_EQ(v[2]["verdict"], "miss");
  EXPECT_TRUE(v[2]["t"].is_null());
  EXPECT_EQ(v[3]["verdict"], "on-surface");
  EXPECT_EQ(v[4]["t"], "0x1p+0");  // 1 + 2^-53 ties to even
  EXPECT_EQ(v[5]["verdict"], "two");
  EXPECT_EQ(v[5]["roots"][1], "0x1.6a09e667f3bcdp+0");
  EXPECT_EQ(v[6]["verdict"], "linear");
  EXPECT_EQ(v[6]["id"], "linear");
}

TEST(Cli, BadLinesGetErrorsAndTheRestGoesOn) {
  auto r = sh("classify " + data + "/bad.jsonl");
  EXPECT_EQ(r.status, 1);
  auto v = lines(r.out);
  ASSERT_EQ(v.size(), 7u);
  EXPECT_EQ(v[0]["verdict"], "two");
  EXPECT_NE(v[1]["error"].get<std::string>().find("line 2: invalid JSON"), std::string::npos);
  EXPECT_EQ(v[2]["id"], "zero-d");
  EXPECT_NE(v[2]["error"].get<std::string>().find("line 3:"), std::string::npos);
  EXPECT_NE(v[3]["error"].get<std::string>().find("radius"), std::string::npos);
  EXPECT_NE(v[4]["error"].get<std::string>().find("not finite"), std::string::npos);
  EXPECT_NE(v[5]["error"].get<std::string>().find("line 6: field \"center\""), std::string::npos);
  EXPECT_EQ(v[6]["verdict"], "degenerate");
}

TEST(Cli, ClassifyReadsStandardInput) {
  auto r = sh("classify - < " + data + "/mixed.jsonl");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(lines(r.out).size(), 7u);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(sh("").status, 2);
  EXPECT_EQ(sh("frobnicate").status, 2);
  EXPECT_EQ(sh("classify /nonexistent/file").status, 2);
  EXPECT_EQ(sh("run --generator nope/nope").status, 2);
  EXPECT_EQ(sh("run --generator sphere/uniform --routines 'zzz/*'").status, 2);
  EXPECT_EQ(sh("run --generator sphere/uniform --count abc").status, 2);
}

// Beyond 10^12 cases --count is refused, and the message says the range
// (the README once promised 2^64 − 1; the error said only "≥ 1").
TEST(Cli, CountBeyondItsRangeIsRefusedNamingTheRange) {
  int status = -1;
  const std::string text = graze::test::shell(std::string(GRAZE_BINARY) +
                                           " run --generator sphere/uniform --routines sphere/textbook/f64 --count 1e13",
                                       status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(text.find("--count must be a whole number from 1 to 10^12"), std::string::npos) << text;
}

TEST(Cli, HelpExitsZero) { EXPECT_EQ(sh("run --help").status, 0); }

TEST(Cli, RunOnGivenCases) {
  auto r = sh("run --cases " + data + "/mixed.jsonl --routines 'sphere/*' --json /dev/stdout --quiet");
  EXPECT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["count"], 7);
  EXPECT_EQ(j["routines"].size(), 21u);  // 7 sphere variants × 3 types
  EXPECT_EQ(j["routines"][0]["cases"], 3);
}

TEST(Cli, RunAcceptsCountInExponentForm) {
  auto r = sh("run --generator quadratic/uniform --count 1e2 --routines quadratic/stable/f64 --json /dev/stdout --quiet");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["count"], 100);
}

TEST(Cli, ListNamesRoutinesAndGenerators) {
  auto r = sh("list");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("sphere/geometric-stable"), std::string::npos);
  EXPECT_NE(r.out.find("quadratic/bitpattern"), std::string::npos);
}

}  // namespace

namespace {
TEST(Cli, BothOraclesClassifyAlike) {
  auto f = sh("classify --oracle integer " + data + "/mixed.jsonl");
  auto r = sh("classify --oracle reference " + data + "/mixed.jsonl");
  EXPECT_EQ(f.status, 0);
  EXPECT_EQ(f.out, r.out);
  EXPECT_EQ(sh("classify --oracle guess " + data + "/mixed.jsonl").status, 2);
}

// The integer method's old name stays accepted: users' scripts say it.
TEST(Cli, TheIntegerOracleIsStillAcceptedAsFast) {
  auto f = sh("classify --oracle fast " + data + "/mixed.jsonl");
  auto i = sh("classify --oracle integer " + data + "/mixed.jsonl");
  EXPECT_EQ(f.status, 0);
  EXPECT_EQ(f.out, i.out);
}
}  // namespace

namespace {
TEST(Cli, ClassifyPolyhedra) {
  auto r = sh("classify " + data + "/polyhedra.jsonl");
  EXPECT_EQ(r.status, 1);
  auto v = lines(r.out);
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0]["verdict"], "hit");
  EXPECT_EQ(v[0]["t"], "0x1p+1");
  EXPECT_EQ(v[0]["t1"], "0x1.8p+1");
  EXPECT_EQ(v[0]["enter_on"], "face");
  EXPECT_EQ(v[1]["verdict"], "inside");
  EXPECT_EQ(v[1]["t"], "0x1.5555555555555p-3");  // 1/6, correctly rounded
  EXPECT_EQ(v[1]["t1"], v[1]["t"]);
  EXPECT_EQ(v[2]["verdict"], "touch");
  EXPECT_EQ(v[2]["enter_on"], "edge");
  EXPECT_EQ(v[3]["verdict"], "inside-unbounded");
  EXPECT_EQ(v[3]["t1"], "inf");
  EXPECT_NE(v[4]["error"].get<std::string>().find("at least one halfspace"), std::string::npos);
  EXPECT_NE(v[5]["error"].get<std::string>().find("zero normal"), std::string::npos);
}
}  // namespace

namespace {
TEST(Cli, ClassifyPolygonsAndMeshes) {
  auto r = sh("classify " + data + "/polygons.jsonl");
  EXPECT_EQ(r.status, 1);
  auto v = lines(r.out);
  ASSERT_EQ(v.size(), 8u);
  EXPECT_EQ(v[0]["verdict"], "hit");
  EXPECT_EQ(v[0]["t"], "0x1p+0");
  EXPECT_EQ(v[1]["verdict"], "edge");
  EXPECT_EQ(v[1]["edge"], 1);
  EXPECT_EQ(v[2]["verdict"], "vertex");
  EXPECT_EQ(v[2]["vertex"], 1);
  EXPECT_EQ(v[3]["verdict"], "in-plane");
  EXPECT_NE(v[4]["error"].get<std::string>().find("line 5: not planar"), std::string::npos);
  EXPECT_NE(v[5]["error"].get<std::string>().find("self-intersecting"), std::string::npos);
  EXPECT_EQ(v[6]["on"], "edge");
  EXPECT_EQ(v[6]["border"], false);
  EXPECT_EQ(v[6]["triangles_at_hit"].size(), 2u);
  EXPECT_EQ(v[7]["border"], true);
}
}  // namespace

namespace {
TEST(Cli, ReplayShowsEveryRoutineAndTheIntermediates) {
  const std::string c =
      R"('{"id":"far","kind":"sphere","ray":{"o":[0,0,0],"d":["0x1.3p+26","0x1p-2",0]},"center":["0x1.3p+26",0,0],"radius":1}')";
  auto r = sh("replay " + c + " --json");
  EXPECT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exact"]["verdict"], "hit");
  EXPECT_EQ(j["routines"].size(), 21u);
  bool has_disc = false;
  for (const auto& q : j["intermediates"])
    if (q["name"] == "discriminant") {
      has_disc = true;
      EXPECT_GT(q["cancellation_bits"].get<double>(), 50.0);
      EXPECT_TRUE(q.contains("f32") && q.contains("f64") && q.contains("f80"));
    }
  EXPECT_TRUE(has_disc);
  EXPECT_EQ(sh("replay " + data + "/polyhedra.jsonl --line 3").status, 0);
  EXPECT_EQ(sh("replay '{\"kind\":\"sphere\"}'").status, 1);
}
}  // namespace

namespace {
TEST(Cli, ReplayAFindingByItsId) {
  char t[] = "/tmp/graze-cli-XXXXXX";
  const std::string dir = mkdtemp(t);
  ASSERT_EQ(sh("run --generator sphere/grazing --routines sphere/textbook/f32 --count 2000 --db " + dir + "/c.db --quiet").status, 0);
  auto rep = sh("report " + dir + "/c.db --json /dev/stdout");
  auto j = nlohmann::json::parse(rep.out);
  ASSERT_FALSE(j["findings"].empty());
  const std::string id = j["findings"][0]["id"];
  auto r = sh("replay --db " + dir + "/c.db " + id.substr(0, 10) + " --json");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["case"]["kind"], "sphere");
  EXPECT_EQ(sh("replay --db " + dir + "/c.db ffffffffffffffff").status, 1);
  EXPECT_EQ(sh("run --generator sphere/grazing --routines sphere/textbook/f32 --count 2000 --db " + dir + "/c.db --quiet").status, 2);  // exists: needs --resume
  EXPECT_EQ(sh("merge " + dir + "/c.db --into " + dir + "/m.db").status, 0);
  std::system(("rm -rf " + dir).c_str());
}
// graze cases writes a generator's cases as JSON Lines that classify reads,
// the same cases a campaign makes (ids GENERATOR:SEED:INDEX).
TEST(Cli, CasesWritesLinesThatClassifyAccepts) {
  const auto r = graze::test::graze_command("cases sphere/grazing --count 3 --start 5 --seed 2");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["id"], "sphere/grazing:2:" + std::to_string(5 + n));
    ++n;
  }
  EXPECT_EQ(n, 3);
  const auto c = graze::test::graze_command("cases sphere/grazing --count 3 | " + std::string(GRAZE_BINARY) + " classify -");
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n'), 3);
  EXPECT_EQ(c.out.find("error"), std::string::npos) << c.out;
  EXPECT_EQ(graze::test::graze_command("cases no/such --count 1").status, 2);
}

// graze replay takes a generated case's id without a store.
TEST(Cli, ReplayTakesAGeneratedCasesId) {
  const auto r = graze::test::graze_command("replay mesh/seams:1:1267 --routines 'mesh/watertight/f64' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["case"]["id"], "mesh/seams:1:1267");
  EXPECT_EQ(j["exact"]["verdict"], "hit");
  const auto bad = graze::test::graze_command("replay no/such:1:2");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("no/such"), std::string::npos) << bad.err;
}

// A mesh replay names the triangles at the hit and shows, per triangle,
// Möller–Trumbore's determinant and barycentrics and the Plücker sides of its
// edges in each type. mesh/seams:1:1267 hits the edge 59–64 shared by
// triangles 117 and 119: that edge's side is exactly 0 in both (the line
// meets the edge), while f32 gives it ±0x1.8p-21, nonzero, of opposite signs
// in the two triangles (the edge runs the other way in each).
TEST(Cli, AMeshReplayNamesTheTrianglesAtTheHitAndTheirEdgeSides) {
  const auto r = graze::test::graze_command("replay mesh/seams:1:1267 --routines 'mesh/moller-trumbore/f32' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exact"]["on"], "edge");  // classify's contact fields
  EXPECT_EQ(j["exact"]["triangles_at_hit"], nlohmann::json::array({117, 119}));
  std::map<std::string, nlohmann::json> q;
  for (const auto& x : j["intermediates"]) q[x["name"].get<std::string>()] = x;
  ASSERT_TRUE(q.count("tri[117] side 64-59") && q.count("tri[119] side 59-64")) << j["intermediates"].dump();
  EXPECT_EQ(q["tri[117] side 64-59"]["exact_sign"], 0);
  EXPECT_EQ(q["tri[119] side 59-64"]["exact_sign"], 0);
  EXPECT_EQ(q["tri[117] side 64-59"]["f32"], "0x1.8p-21");
  EXPECT_EQ(q["tri[119] side 59-64"]["f32"], "-0x1.8p-21");
  EXPECT_TRUE(q.count("tri[117] det e1.(d x e2)") && q.count("tri[117] u") && q.count("tri[117] v"));
  const auto text = graze::test::graze_command("replay mesh/seams:1:1267 --routines 'mesh/moller-trumbore/f32'");
  EXPECT_NE(text.out.find("on an edge of triangles [117,119]"), std::string::npos) << text.out;
}

}  // namespace

namespace {
// run --baseline: --fail-if on the change from an earlier summary. A run of
// more cases of a routine that misclassifies some misclassifies more (+).
TEST(Cli, RunFailsAgainstItsBaselineWhenItMisclassifiesMore) {
  graze::test::TempDir d;
  const std::string base = (d.path / "base.json").string(), now = (d.path / "now.json").string();
  const std::string common = "run --generator sphere/far --routines sphere/textbook/f32 --quiet --seed 3 ";
  ASSERT_EQ(sh(common + "--count 200 --json " + base).status, 0);
  EXPECT_EQ(sh(common + "--count 200 --baseline " + base + " --fail-if 'misclassified>+0'").status, 0);  // the same
  const Result more = sh(common + "--count 4000 --baseline " + base + " --fail-if 'misclassified>+0' --json " + now);
  EXPECT_EQ(more.status, 1) << more.out;
  EXPECT_NE(more.out.find("FAIL"), std::string::npos) << more.out;
  // A baseline that is not a summary, or one without conditions to apply: usage errors.
  EXPECT_EQ(sh(common + "--count 10 --baseline " + std::string(GRAZE_TEST_DATA) + "/mixed.jsonl --fail-if 'crashes>0'").status, 2);
  EXPECT_EQ(sh(common + "--count 10 --baseline " + base).status, 2);
}
}  // namespace
