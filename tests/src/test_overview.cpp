// The report a reader understands in one minute: the first screen (every
// routine of a family ranked, campaigns hardest first, failure modes), the
// tidy CSV, the comparison with a baseline, the routines' own timing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <sqlite3.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gen/generators.hpp"
#include "reports/overview.hpp"
#include "reports/report.hpp"
#include "src/routines.hpp"
#include "campaign/reproducers.hpp"
#include "campaign/runner.hpp"
#include "campaign/store.hpp"
#include "tests/src/test_util.hpp"

namespace {

using namespace graze;
using nlohmann::json;

// A report of one store holding these campaigns (generator, routines, count).
json report_of(const std::string& db, const std::vector<std::tuple<std::string, std::string, std::uint64_t>>& runs) {
  for (const auto& [gen, routines, count] : runs) {
    RunOptions o;
    o.routines = select_routines(routines);
    o.routine_patterns = routines;
    o.generator = gen::find_generator(gen);
    o.count = count;
    o.seed = 4;
    o.threads = 2;
    o.chunk = 1000;
    o.db = db;
    std::ostringstream log;
    run(o, log);
  }
  Store s(db, false);
  return report_json(s);
}

// RFC 4180 fields of one line (no newlines inside fields here).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') f.back() += '"', ++i;
      else if (ch == '"') quoted = false;
      else f.back() += ch;
    } else if (ch == '"') quoted = true;
    else if (ch == ',') f.emplace_back();
    else if (ch != '\r') f.back() += ch;
  }
  return f;
}

TEST(ReportCsv, IsOneTidyTableWithARowPerRoutineAndBucket) {
  test::TempDir d;
  const json rep = report_of(d / "c.db", {{"sphere/grazing", "sphere/textbook/*", 3000}});
  std::istringstream in(report_csv(rep));
  std::string line;
  std::getline(in, line);
  const auto header = csv_fields(line);
  ASSERT_EQ(header.size(), 25u);
  EXPECT_EQ(header[0], "generator");
  EXPECT_EQ(header[6], "scope");
  std::size_t all = 0, grazing = 0, expected_grazing = 0;
  for (const auto& r : rep["campaigns"][0]["summary"]["routines"]) expected_grazing += r["by_grazing"].size();
  while (std::getline(in, line)) {
    const auto f = csv_fields(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    EXPECT_EQ(f[0], "sphere/grazing");
    if (f[6] == "all") {
      ++all;
      EXPECT_FALSE(f[24].empty()) << "a built-in routine's time per case: " << line;
      EXPECT_GT(std::stod(f[24]), 0) << line;
    } else if (f[6] == "grazing") {
      ++grazing;
      EXPECT_TRUE(f[7] == "hit" || f[7] == "miss" || f[7] == "tangent") << line;
    }
  }
  EXPECT_EQ(all, 3u);  // f32, f64, f80
  EXPECT_EQ(grazing, expected_grazing);
}

// The CSV read as a typed table: every count column an integer, every rate,
// bits and time column a number (or empty), loaded into SQLite with those
// types, and its figures the JSON's.
TEST(ReportCsv, LoadsWithItsColumnTypesAndAgreesWithTheJson) {
  test::TempDir d;
  const json rep = report_of(d / "t.db", {{"polygon/near-degenerate", "polygon/lecture/*,polygon/winding/*", 3000}});
  std::istringstream in(report_csv(rep));
  std::string line;
  std::getline(in, line);
  const auto header = csv_fields(line);
  const std::set<std::string> integers = {"seed", "cases", "strict", "boundary", "misclassified", "false_hit",
                                          "false_miss", "wrong_root", "log2_grazing"};
  const std::set<std::string> reals = {"sweep_value", "misclassified_rate", "misclassified_lo", "misclassified_hi",
                                       "bits_mean", "bits_p99", "bits_max", "ns_per_case"};
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(":memory:", &db), SQLITE_OK);
  std::string create = "CREATE TABLE csv(", insert = "INSERT INTO csv VALUES(";
  for (std::size_t i = 0; i < header.size(); ++i) {
    create += (i ? ", " : "") + header[i] + (integers.count(header[i]) ? " INTEGER" : reals.count(header[i]) ? " REAL" : " TEXT");
    insert += i ? ",?" : "?";
  }
  ASSERT_EQ(sqlite3_exec(db, (create + ")").c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, (insert + ")").c_str(), -1, &st, nullptr), SQLITE_OK);
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const auto f = csv_fields(line);
    ASSERT_EQ(f.size(), header.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      const int col = static_cast<int>(i) + 1;
      if (f[i].empty() && (integers.count(header[i]) || reals.count(header[i]))) {
        sqlite3_bind_null(st, col);
      } else if (integers.count(header[i])) {
        std::size_t used = 0;
        const long long v = std::stoll(f[i], &used);
        ASSERT_EQ(used, f[i].size()) << header[i] << " '" << f[i] << "' is not an integer";
        sqlite3_bind_int64(st, col, v);
      } else if (reals.count(header[i])) {
        std::size_t used = 0;
        const double v = std::stod(f[i], &used);
        ASSERT_EQ(used, f[i].size()) << header[i] << " '" << f[i] << "' is not a number";
        sqlite3_bind_double(st, col, v);
      } else {
        sqlite3_bind_text(st, col, f[i].c_str(), -1, SQLITE_TRANSIENT);
      }
    }
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_reset(st);
    ++rows;
  }
  sqlite3_finalize(st);
  EXPECT_GT(rows, 6u);
  auto one = [&](const std::string& q) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, q.c_str(), -1, &s, nullptr), SQLITE_OK) << q;
    double v = NAN;
    if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_double(s, 0);
    sqlite3_finalize(s);
    return v;
  };
  for (const auto& r : rep["campaigns"][0]["summary"]["routines"]) {
    const std::string name = r["routine"];
    const std::string where = " FROM csv WHERE routine='" + name + "'";
    EXPECT_EQ(one("SELECT misclassified" + where + " AND scope='all'"), r["misclassified"].get<double>()) << name;
    EXPECT_EQ(one("SELECT strict" + where + " AND scope='all'"), r["strict"].get<double>()) << name;
    EXPECT_EQ(one("SELECT bits_max" + where + " AND scope='all'"), r["bits"]["max"].get<double>()) << name;
    // The grazing buckets add up to the campaign's figures.
    double bucket_mis = 0;
    for (const auto& b : r["by_grazing"]) bucket_mis += b["misclassified"].get<double>();
    EXPECT_EQ(one("SELECT total(misclassified)" + where + " AND scope='grazing'"), bucket_mis) << name;
  }
  sqlite3_close(db);
}

TEST(ReportCsv, ATextCellThatASpreadsheetWouldRunIsNeutralised) {
  json c = {{"generator", "=HYPERLINK(\"http://x\")"}, {"seed", 1}};
  c["summary"]["routines"] = json::array({json{{"routine", "@SUM(1+1)"}, {"family", "sphere"}, {"cases", 1}}});
  json rep = {{"campaigns", json::array({c})}, {"findings", json::array()}};
  const std::string csv = report_csv(rep);
  EXPECT_NE(csv.find("\"'=HYPERLINK(\"\"http://x\"\")\""), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"'@SUM(1+1)\""), std::string::npos) << csv;
}

// Wilson's score interval at 95%, written out here from its formula.
std::pair<double, double> wilson95(double k, double n) {
  const double z = 1.959963984540054, p = k / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {centre - half, centre + half};
}

json campaign(const std::string& gen, const std::string& routine, std::uint64_t mis, std::uint64_t strict,
              double bits_max) {
  json r = {{"routine", routine}, {"family", "sphere"}, {"cases", strict}, {"strict", strict}, {"misclassified", mis}};
  r["bits"] = {{"mean", bits_max / 2}, {"max", bits_max}};
  json c = {{"generator", gen}, {"seed", 1}};
  c["summary"]["routines"] = json::array({r});
  return c;
}

TEST(Baseline, ARegressionIsSignificantByNewcombesIntervalAndListedFirst) {
  const json now = {{"campaigns",
                     {campaign("sphere/far", "sphere/a/f64", 30, 1000, 10), campaign("sphere/uniform", "sphere/a/f64", 11, 1000, 10),
                      campaign("sphere/grazing", "sphere/a/f64", 2, 1000, 10)}},
                    {"findings", json::array()}};
  const json before = {{"campaigns",
                        {campaign("sphere/far", "sphere/a/f64", 10, 1000, 10), campaign("sphere/uniform", "sphere/a/f64", 10, 1000, 10),
                         campaign("sphere/grazing", "sphere/a/f64", 20, 1000, 12)}},
                       {"findings", json::array()}};
  const json cmp = compare_reports(now, before);
  ASSERT_EQ(cmp["rows"].size(), 3u);
  const json& first = cmp["rows"][0];
  EXPECT_EQ(first["generator"], "sphere/far");
  EXPECT_EQ(first["verdict"], "regression");
  // Newcombe's hybrid score interval for 30/1000 − 10/1000, by hand.
  const auto [l1, u1] = wilson95(30, 1000);
  const auto [l2, u2] = wilson95(10, 1000);
  const double d = 0.03 - 0.01;
  const double lo = d - std::sqrt((0.03 - l1) * (0.03 - l1) + (u2 - 0.01) * (u2 - 0.01));
  const double hi = d + std::sqrt((u1 - 0.03) * (u1 - 0.03) + (0.01 - l2) * (0.01 - l2));
  EXPECT_NEAR(first["misclassified_rate"]["lo"].get<double>(), lo, 1e-12);
  EXPECT_NEAR(first["misclassified_rate"]["hi"].get<double>(), hi, 1e-12);
  EXPECT_GT(lo, 0);
  // 2/1000 after 20/1000 is an improvement (and two bits fewer at most);
  // 11 after 10 is no significant change.
  std::map<std::string, std::string> verdict;
  for (const auto& r : cmp["rows"]) verdict[r["generator"]] = r["verdict"];
  EXPECT_EQ(verdict["sphere/grazing"], "improvement");
  EXPECT_EQ(verdict["sphere/uniform"], "no significant change");
  EXPECT_EQ(cmp["rows"][1]["generator"], "sphere/grazing");  // an improvement before no change
  EXPECT_EQ(cmp["rows"][1]["bits_verdict"], "fewer bits lost");
}

TEST(Glance, RanksEachFamilysRoutinesAndOrdersItsCampaignsHardestFirst) {
  test::TempDir d;
  const json rep = report_of(d / "g.db", {{"sphere/uniform", "sphere/textbook/*,sphere/geometric/*", 3000},
                                          {"sphere/far", "sphere/textbook/*,sphere/geometric/*", 3000}});
  const auto ov = overview(rep);
  ASSERT_EQ(ov.size(), 1u);
  EXPECT_EQ(ov[0].family, "sphere");
  ASSERT_EQ(ov[0].campaigns.size(), 2u);
  EXPECT_EQ(rep["campaigns"][ov[0].campaigns[0]]["generator"], "sphere/far");  // the harder one first
  ASSERT_EQ(ov[0].routines.size(), 6u);
  double last = -1;
  for (const auto& r : ov[0].routines) {
    const double rate = r.strict ? double(r.misclassified) / r.strict : 0;
    EXPECT_GE(rate, last) << r.routine;  // the lowest misclassification rate first
    last = rate;
    EXPECT_EQ(r.cases, 6000u);
    EXPECT_GT(r.ns_per_case, 0) << r.routine;
    if (r.misclassified) {
      EXPECT_FALSE(r.worst_generator.empty());
    }
  }
  const std::string md = report_markdown(rep);
  const auto glance = md.find("## At a glance"), far = md.find("## sphere/far"), uniform = md.find("## sphere/uniform");
  ASSERT_NE(glance, std::string::npos);
  EXPECT_LT(glance, far);
  EXPECT_LT(far, uniform);  // sections follow the reading order
}

TEST(Glance, AFailureModeIsOneVariantFailingOneWayWithAShrunkReproducer) {
  test::TempDir d;
  const json rep = report_of(d / "m.db", {{"sphere/far", "sphere/textbook/f32,sphere/textbook/f64", 4000}});
  const auto modes = failure_modes(rep);
  ASSERT_FALSE(modes.empty());
  for (const auto& m : modes) {
    EXPECT_NE(m.reason, "error");
    EXPECT_EQ(m.variant, "textbook");
  }
  // The same reason for f32 and f64 is one mode with both routines.
  bool both = false;
  for (const auto& m : modes) both = both || m.routines.size() == 2;
  EXPECT_TRUE(both);
  const std::string md = report_markdown(rep);
  EXPECT_NE(md.find("## Failure modes"), std::string::npos);
  // The reproducers are made when the store is written, not by the report.
  EXPECT_EQ(md.find("; shrunk:"), std::string::npos);
  {
    Store s(d / "m.db", true);
    std::ostringstream log;
    shrink_reproducers(s, log);
  }
  Store s(d / "m.db", false);
  const std::string shrunk = report_markdown(report_json(s));
  EXPECT_NE(shrunk.find("; shrunk:"), std::string::npos) << shrunk.substr(shrunk.find("## Failure modes"), 2000);
}

// A routine that judged no case of a generator its family ran (the slab
// test on polyhedra that are not boxes) is "not run" there, not 0%, and is
// ranked after the routines that ran every generator.
TEST(Glance, ARoutineThatSkippedAGeneratorIsNotRunThereAndRankedAfter) {
  test::TempDir d;
  const json rep = report_of(d / "n.db", {{"polyhedron/boxes", "polyhedron/slabs/f64,polyhedron/lecture/f64", 500},
                                         {"polyhedron/uniform", "polyhedron/slabs/f64,polyhedron/lecture/f64", 500}});
  const auto ov = overview(rep);
  ASSERT_EQ(ov.size(), 1u);
  ASSERT_EQ(ov[0].routines.size(), 2u);
  EXPECT_EQ(ov[0].routines[0].routine, "polyhedron/lecture/f64");
  EXPECT_TRUE(ov[0].routines[0].not_run.empty());
  EXPECT_EQ(ov[0].routines[1].routine, "polyhedron/slabs/f64");
  EXPECT_EQ(ov[0].routines[1].not_run, std::vector<std::string>{"polyhedron/uniform"});
  const std::string md = report_markdown(rep);
  EXPECT_NE(md.find("not run on polyhedron/uniform"), std::string::npos);
}

// The contents line gives the hardest routine's counts with its rate, and
// marks a sample of fewer than 30 cases.
TEST(Glance, ARateIsGivenWithItsCountsAndSmallSamplesAreMarked) {
  EXPECT_EQ(counted_rate(1, 2), "50% (1 of 2, few cases)");
  EXPECT_EQ(counted_rate(3, 1000), "0.3% (3 of 1000)");
  EXPECT_EQ(counted_rate(0, 0), "no case judged");
}

TEST(Timing, BuiltInRoutinesAreTimedOutsideTheFigures) {
  RunOptions o;
  o.routines = select_routines("plane/*");
  o.generator = gen::find_generator("plane/uniform");
  o.count = 2000;
  o.chunk = 500;
  std::ostringstream log;
  const json j = run(o, log);
  ASSERT_TRUE(j.contains("timing"));
  for (const auto& r : j["routines"]) {
    const json& t = j["timing"]["routines"][r["routine"].get<std::string>()];
    EXPECT_GT(t["ns_per_case"].get<double>(), 0) << r["routine"];
    EXPECT_EQ(t["chunks"], 4);
    EXPECT_FALSE(r.contains("ns_per_case"));  // not a figure: summaries compare without it
  }
}

TEST(Baseline, TheCommandLineComparesTwoStores) {
  test::TempDir d;
  const std::string a = d / "a.db", b = d / "b.db";
  for (const auto& [db, count] : {std::pair{a, 2000}, std::pair{b, 3000}})
    ASSERT_EQ(test::graze_command("run --generator sphere/far --count " + std::to_string(count) +
                                  " --routines 'sphere/textbook/*' --quiet --db " + db)
                  .status,
              0);
  const auto r = test::graze_command("report " + b + " --baseline " + a + " --md " + (d / "r.md") + " --html " +
                                     (d / "r.html") + " --json " + (d / "r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(d / "r.json");
  const json j = json::parse(in);
  ASSERT_TRUE(j.contains("comparison"));
  EXPECT_EQ(j["comparison"]["rows"].size(), 3u);
  EXPECT_EQ(j["comparison"]["baseline"], a);
  std::ifstream h(d / "r.html");
  std::stringstream ss;
  ss << h.rdbuf();
  EXPECT_NE(ss.str().find("id='comparison'"), std::string::npos);
}

}  // namespace

namespace {

// Plots a reader can read: a panel per variant, at most one curve per type,
// a type's colour the same everywhere, a curve broken across empty buckets.
TEST(Plots, SmallMultiplesHaveAPanelPerVariantAndBreakAtEmptyBuckets) {
  json summary;
  auto bucket = [](int e, std::uint64_t mis, std::uint64_t strict, double bits) {
    json b = {{"side", "hit"}, {"log2_grazing", e}, {"misclassified", mis}, {"strict", strict}};
    b["bits"] = {{"mean", bits}};
    return b;
  };
  auto routine = [&](const std::string& variant, const std::string& type, std::vector<json> buckets) {
    json r = {{"routine", "sphere/" + variant + "/" + type}, {"variant", variant}, {"type", type}};
    r["by_grazing"] = buckets;
    return r;
  };
  summary["routines"] = json::array(
      {routine("textbook", "f32", {bucket(-10, 1, 4, 3), bucket(-9, 2, 4, 2), bucket(-5, 1, 4, 1)}),
       routine("textbook", "f64", {bucket(-10, 0, 4, 1), bucket(-9, 1, 4, 1)}),
       routine("geometric", "f32", {bucket(-10, 1, 4, 5)})});
  const auto mis = grazing_panels(summary, true);
  ASSERT_EQ(mis.size(), 2u);
  EXPECT_EQ(mis[0].title, "textbook");
  ASSERT_EQ(mis[0].curves.size(), 2u);
  const Curve& f32 = mis[0].curves[0];
  EXPECT_EQ(f32.colour, type_colour("f32"));
  EXPECT_EQ(mis[1].curves[0].colour, f32.colour);  // the same type, the same colour in another panel
  ASSERT_EQ(f32.pts.size(), 3u);
  EXPECT_EQ(f32.pts[0].first, std::ldexp(1.0, -10));
  EXPECT_DOUBLE_EQ(f32.pts[1].second, 0.5);
  EXPECT_FALSE(f32.gap_before[1]);  // -10 then -9: adjacent
  EXPECT_TRUE(f32.gap_before[2]);   // -9 then -5: no line across -8 … -6
  // f64 has no misclassification at -10: that point is left out (a log axis).
  ASSERT_EQ(mis[0].curves[1].pts.size(), 1u);
  const auto bits = grazing_panels(summary, false);
  EXPECT_EQ(bits[0].curves[1].pts.size(), 2u);
  EXPECT_NE(type_colour("f32"), type_colour("f64"));
  EXPECT_NE(type_colour("f64"), type_colour("f80"));
}

}  // namespace
