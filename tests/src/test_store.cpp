// The campaign store: merged shards equal one run, resume loses nothing,
// foreign files get clear errors, the report validates.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "reports/overview.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <thread>

#include "gen/generators.hpp"
#include "reports/report.hpp"
#include "campaign/reproducers.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "campaign/store.hpp"
#include "src/reasons.hpp"
#include "tests/src/test_util.hpp"


namespace {

using namespace graze;
namespace fs = std::filesystem;

using test::TempDir;

RunOptions options(const std::string& gen, const std::string& routines, std::uint64_t count) {
  RunOptions o;
  o.routines = select_routines(routines);
  o.routine_patterns = routines;
  o.generator = gen::find_generator(gen);
  o.count = count;
  o.seed = 3;
  o.threads = 2;
  o.chunk = 250;
  return o;
}

// The figures only (no timing, threads, storage fields).
nlohmann::json figures(nlohmann::json j) {
  for (const char* k : {"seconds", "threads", "timing", "db", "complete", "findings", "shard", "cases_without_routine"}) j.erase(k);
  // The oracle's decision counts are this invocation's work, not a figure
  // of the campaign (a store's summary has the method alone).
  if (j.contains("oracle") && j["oracle"].is_object()) j["oracle"].erase("decisions");
  return j;
}

TEST(Store, MergedShardsEqualOneRun) {
  TempDir d;
  std::ostringstream log;
  auto one = options("sphere/grazing", "sphere/textbook/*,sphere/glm/f32", 3000);
  const auto whole = figures(run(one, log));
  for (unsigned s = 0; s < 3; ++s) {
    auto o = one;
    o.shard = s;
    o.shards = 3;
    o.db = d / std::string("s").append(std::to_string(s)).append(".db");
    run(o, log);
  }
  Store merged(d / "all.db", true);
  for (unsigned s = 0; s < 3; ++s) merged.merge_from(d / std::string("s").append(std::to_string(s)).append(".db"));
  const auto rep = report_json(merged);
  ASSERT_EQ(rep["campaigns"].size(), 1u);
  EXPECT_TRUE(rep["campaigns"][0]["complete"].get<bool>());
  std::vector<std::int64_t> ids;
  for (const auto& r : merged.runs()) ids.push_back(r.id);
  auto s = figures(summarize(merged, ids));  // the whole summary, its worst cases too
  s["seed"] = whole["seed"];
  s["count"] = whole["count"];
  EXPECT_EQ(s.dump(), whole.dump());
}

// A store holds one total per routine, not a state per chunk: its size
// does not grow with the number of chunks.
TEST(Store, GrowsWithFindingsNotChunks) {
  TempDir d;
  std::ostringstream log;
  auto few = options("sphere/uniform", "sphere/textbook/*", 2000);
  few.chunk = 1000;
  few.db = d / "few.db";
  run(few, log);
  auto many = few;
  many.chunk = 20;  // 100 chunks
  many.db = d / "many.db";
  const auto figs = figures(run(many, log));
  EXPECT_EQ(test::sql_count(d / "many.db", "SELECT count(*) FROM totals"), 3);  // f32, f64, f80
  EXPECT_EQ(test::sql_count(d / "many.db", "SELECT count(*) FROM chunks"), 0);
  EXPECT_EQ(test::sql_count(d / "many.db", "SELECT count(*) FROM done"), 100);
  const auto bytes = [&](const char* f) {
    return test::sql_count(d / f, "SELECT sum(length(state)) FROM totals");
  };
  // The totals are the same figures: at most their worst-case annotations differ in length.
  EXPECT_LT(bytes("many.db"), 2 * bytes("few.db"));
  auto fresh = few;
  fresh.db.clear();
  EXPECT_EQ(figs.dump(), figures(run(fresh, log)).dump());
}

// Two writers on one store and one campaign (two `--resume` at once, each
// with its own connection): each chunk is counted once, whichever committed
// it, and a chunk done twice adds nothing the second time.
TEST(Store, TwoWritersOfOneCampaignCountEachChunkOnce) {
  TempDir d;
  auto o = options("sphere/grazing", "sphere/textbook/f64", 6000);
  o.chunk = 200;
  o.threads = 1;
  std::ostringstream log;
  const auto whole = figures(run(o, log));
  o.db = d / "c.db";
  {
    Store s(o.db, true);
    s.add_run({o.generator->name, o.seed, o.count, 0, 1, o.routine_patterns,
               std::string(exact::to_string(o.method)), o.chunk});
  }
  o.resume = true;
  nlohmann::json ja, jb;
  std::thread ta([&] { std::ostringstream l; ja = run(o, l); });
  std::thread tb([&] { std::ostringstream l; jb = run(o, l); });
  ta.join();
  tb.join();
  EXPECT_EQ(figures(ja).dump(), whole.dump());
  EXPECT_EQ(figures(jb).dump(), whole.dump());
  EXPECT_EQ(test::sql_count(o.db, "SELECT count(*) FROM done"), 30);
}

// Totals cannot be taken apart: a store merged twice adds nothing the
// second time, and one that overlaps the target in part is refused.
TEST(Store, MergeAddsARunOnceAndRefusesAPartialOverlap) {
  TempDir d;
  std::ostringstream log;
  auto o = options("sphere/grazing", "sphere/textbook/f64", 2000);
  o.chunk = 500;
  const auto whole = figures(run(o, log));
  o.db = d / "full.db";
  run(o, log);
  // A store that holds the campaign's first chunk only, as a run stopped
  // after one chunk leaves it (its totals are not that chunk's: only the
  // done marks matter to what a merge adds).
  const std::string part = d / "part.db";
  fs::copy_file(o.db, part);
  ASSERT_TRUE(test::sql(part, "DELETE FROM done WHERE chunk > 0"));
  const long long part_done = 1;
  {
    Store into(d / "into.db", true);
    into.merge_from(o.db);
    into.merge_from(o.db);  // again: nothing added
    std::vector<std::int64_t> ids;
    for (const auto& r : into.runs()) ids.push_back(r.id);
    auto s = figures(summarize(into, ids));  // the whole summary, its worst cases too
    s["seed"] = whole["seed"];
    s["count"] = whole["count"];
    EXPECT_EQ(s.dump(), whole.dump());
    try {
      into.merge_from(part);  // a part of what is there: nothing to add, skipped
    } catch (const StoreError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  Store p2(d / "p2.db", true);
  p2.merge_from(part);
  try {
    p2.merge_from(o.db);  // shares part.db's chunks and has others: refused
    FAIL() << "a partly overlapping store was merged";
  } catch (const StoreError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(o.db), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(part_done) + " of its 4 done chunks"), std::string::npos) << m;
  }
  EXPECT_EQ(test::sql_count(d / "p2.db", "SELECT count(*) FROM done"), part_done);  // unchanged
}

TEST(Store, ResumeAfterKillLosesNothing) {
  TempDir d;
  const std::string db = d / "c.db";
  auto o = options("quadric/grazing", "quadric/*", 6000);
  o.db = db;
  // A child runs the campaign and is killed with SIGKILL part-way.
  const pid_t pid = fork();
  if (pid == 0) {
    std::ostringstream log;
    run(o, log);
    _exit(0);
  }
  for (int i = 0; i < 400; ++i) {  // wait until some chunks are committed
    usleep(10000);
    try {
      Store s(db, false);
      if (!s.runs().empty() && s.done_chunks(s.runs()[0].id).size() >= 3) break;
    } catch (const StoreError&) {
    }
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  std::uint64_t committed_findings = 0, done = 0;
  {
    Store s(db, false);
    committed_findings = s.finding_count();
    done = s.done_chunks(s.runs()[0].id).size();
  }
  EXPECT_GE(done, 1u);
  std::ostringstream log;
  EXPECT_THROW(run(o, log), StoreError);  // already there: needs --resume
  o.resume = true;
  const auto resumed = figures(run(o, log));
  {
    Store s(db, false);
    EXPECT_GE(s.finding_count(), committed_findings);  // nothing committed was lost
    EXPECT_EQ(s.done_chunks(s.runs()[0].id).size(), 24u);
  }
  auto fresh = options("quadric/grazing", "quadric/*", 6000);
  EXPECT_EQ(resumed.dump(), figures(run(fresh, log)).dump());  // and the figures are a whole run's
}

TEST(Store, ForeignAndCorruptFilesAreRefused) {
  TempDir d;
  {
    std::ofstream(d / "text.db") << "not a database at all\n";
  }
  EXPECT_THROW(Store(d / "text.db", false), StoreError);
  try {
    Store s(d / "text.db", false);
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a graze campaign database"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Store(d / "missing.db", false), StoreError);
}

// A store written by graze 0.1 (schema graze.db/1, routine states as
// positional lists), committed as a fixture with the report that graze 0.1
// wrote from it: read today, it gives the same report.
TEST(StoreVersions, AFormat1StoreReadsAsGraze01ReadIt) {
  TempDir d;
  fs::copy_file(std::string(GRAZE_TEST_DATA) + "/campaign-v1.db", d / "v1.db");
  std::ifstream in(std::string(GRAZE_TEST_DATA) + "/campaign-v1.report.json");
  auto expected = nlohmann::json::parse(in);
  // graze 0.1's one known difference: its Wilson interval gave 0 of n a
  // lower bound of ~1e-17 instead of 0, and n of n an upper bound of
  // 1 − 2^-53 (Metrics.WilsonIntervalHoldsTheRateAtTheEnds); and the
  // counters added since read as 0.
  std::function<void(nlohmann::json&)> fix_wilson = [&](nlohmann::json& j) {
    if (j.is_object()) {
      if (j.contains("rate") && j.contains("lo") && j["rate"] == 0.0) j["lo"] = 0.0;
      if (j.contains("rate") && j.contains("hi") && j["rate"] == 1.0) j["hi"] = 1.0;
      // Counters graze 0.1 did not have (audited code's faults) read as 0.
      if (j.contains("routine") && j.contains("misclassified"))
        for (const char* k : {"crashes", "timeouts", "bad_returns", "fpenv", "nan_answers", "over_budget", "outside_contract"})
          if (!j.contains(k)) j[k] = 0;
      // A mesh routine's double reports (both triangles at an edge without a
      // parity contract), split from double hits since: none in graze 0.1,
      // whose double hits were all under the rule that is now parity's.
      if (j.contains("routine") && j.contains("seams") && !j.contains("double_reports")) {
        j["double_reports"] = 0;
        const Interval w = wilson(0, j["seams"].get<std::uint64_t>());
        j["double_report_rate"] = {{"rate", w.rate}, {"lo", w.lo}, {"hi", w.hi}};
      }
      for (auto& [k, v] : j.items()) fix_wilson(v);
    } else if (j.is_array()) {
      for (auto& v : j) fix_wilson(v);
    }
  };
  fix_wilson(expected);
  // Fields added to a campaign since: which shards are missing or incomplete;
  // a summary's oracle, a method name then, an object now; and the integer
  // method, named "fast" then.
  auto renamed = [](const nlohmann::json& m) { return m == "fast" ? nlohmann::json("integer") : m; };
  for (auto& c : expected["campaigns"]) {
    c["shards_missing"] = nlohmann::json::array();
    c["shards_incomplete"] = nlohmann::json::array();
    c["oracle"] = renamed(c["oracle"]);
    if (c["summary"]["oracle"].is_string()) c["summary"]["oracle"] = {{"method", c["summary"]["oracle"]}};
    c["summary"]["oracle"]["method"] = renamed(c["summary"]["oracle"]["method"]);
  }
  // A report keeps no worst cases since 2026-12-24 (the store and each run
  // summary do), and of the findings those it shows, with the count of all.
  for (auto& c : expected["campaigns"])
    for (auto& r : c["summary"]["routines"]) r.erase("worst");
  Store s(d / "v1.db", false);
  const auto got = report_json(s);
  EXPECT_EQ(got["campaigns"], expected["campaigns"]);
  EXPECT_EQ(got["findings_total"], expected["findings"].size());
  std::map<std::string, nlohmann::json> by_id;
  for (const auto& f : expected["findings"]) by_id[f["id"].get<std::string>()] = f;
  ASSERT_FALSE(got["findings"].empty());
  for (const auto& f : got["findings"]) {
    ASSERT_TRUE(by_id.count(f["id"].get<std::string>())) << f["id"];
    EXPECT_EQ(f, by_id[f["id"].get<std::string>()]);
  }
}

TEST(StoreVersions, AFormat1StoreOpenedForWritingIsFoldedIntoTotals) {
  TempDir d;
  fs::copy_file(std::string(GRAZE_TEST_DATA) + "/campaign-v1.db", d / "v1.db");
  // Resume the fixture's sphere campaign to twice its count: its format-1
  // chunk states are folded into totals (graze.db/3) and the new chunks
  // added to them.
  auto o = options("sphere/grazing", "sphere/textbook/f64", 200);
  o.chunk = 100;
  o.db = d / "v1.db";
  o.resume = true;
  o.method = exact::Method::integer;  // the fixture's campaign was run with the integer oracle
  std::ostringstream log;
  const auto before = figures(run(o, log));
  EXPECT_EQ(before["routines"][0]["cases"], 200);
  {
    Store s(d / "v1.db", false);
    EXPECT_EQ(report_json(s)["campaigns"].size(), 2u);
  }
  EXPECT_EQ(test::sql_count(d / "v1.db", "SELECT count(*) FROM chunks"), 0);
  EXPECT_GT(test::sql_count(d / "v1.db", "SELECT count(*) FROM totals"), 0);
  EXPECT_EQ(test::sql_count(d / "v1.db", "SELECT count(*) FROM meta WHERE value='graze.db/3'"), 1);
  // The same figures as a fresh run.
  auto fresh = options("sphere/grazing", "sphere/textbook/f64", 200);
  fresh.chunk = 100;
  EXPECT_EQ(figures(run(fresh, log))["routines"], before["routines"]);
}

TEST(StoreVersions, AnotherSchemaIsRefusedNamingBoth) {
  TempDir d;
  fs::copy_file(std::string(GRAZE_TEST_DATA) + "/campaign-v1.db", d / "v9.db");
  {
    Store s(d / "v9.db", true);  // migrated to graze.db/3
  }
  // Rewrite the schema name as a later graze would.
  ASSERT_TRUE(test::sql(d / "v9.db", "UPDATE meta SET value='graze.db/9' WHERE key='schema'"));
  try {
    Store s(d / "v9.db", false);
    FAIL() << "a graze.db/9 store was opened";
  } catch (const StoreError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("graze.db/9"), std::string::npos) << m;
    EXPECT_NE(m.find("graze.db/3"), std::string::npos) << m;
  }
}

TEST(StoreVersions, AStateOfAnotherFormatIsAStoreErrorNamingBoth) {
  TempDir d;
  auto o = options("sphere/grazing", "sphere/textbook/f64", 100);
  o.chunk = 100;
  o.db = d / "s.db";
  std::ostringstream log;
  run(o, log);
  ASSERT_TRUE(test::sql(d / "s.db", "UPDATE totals SET state=json_set(state, '$.format', 7)"));
  Store s(d / "s.db", false);
  try {
    report_json(s);
    FAIL() << "a state of format 7 was read";
  } catch (const StoreError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("format 7"), std::string::npos) << m;
    EXPECT_NE(m.find("formats 1 and 2"), std::string::npos) << m;
    EXPECT_NE(m.find("sphere/textbook/f64"), std::string::npos) << m;  // the row
  }
}

TEST(StoreVersions, AFormat1StateWithMissingCountersIsRefused) {
  nlohmann::json st = RoutineStats().state();
  st.erase("format");
  st["c"] = {1, 2, 3};  // format 1 had 13 counters
  try {
    RoutineStats::from_state(st);
    FAIL() << "a short format-1 state was read";
  } catch (const StateError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 13"), std::string::npos) << e.what();
  }
}

TEST(StoreVersions, Format2SavesByName) {
  RoutineStats st;
  st.cases = 7;
  st.figures["crack"] = 2;
  const auto j = st.state();
  EXPECT_EQ(j["format"], 2);
  EXPECT_EQ(j["counts"]["cases"], 7);
  EXPECT_EQ(j["figures"]["crack"], 2);
  // A counter a later build adds is absent from this state: read as 0.
  auto k = j;
  k["counts"].erase("wrong_root");
  EXPECT_EQ(RoutineStats::from_state(k).wrong_root, 0u);
}

// Given cases go into a campaign too: the store's figures are those of the
// same cases generated; the campaign is named by the file and its content,
// so that --resume continues it and a changed file is another campaign;
// its findings keep their inputs (no generator can make them again).
TEST(Store, GivenCasesAreACampaignNamedByTheirFile) {
  TempDir d;
  std::ostringstream log;
  RunOptions g = options("sphere/grazing", "sphere/textbook/*", 500);
  const auto generated = run(g, log);
  RunOptions c = g;
  c.generator = nullptr;
  for (std::uint64_t i = 0; i < 500; ++i) c.cases.push_back(gen::generate(*g.generator, g.seed, i));
  c.cases_source = "mine.jsonl";
  c.db = d / "c.db";
  const auto stored = run(c, log);
  ASSERT_EQ(stored["routines"].size(), generated["routines"].size());
  for (std::size_t i = 0; i < stored["routines"].size(); ++i) {
    auto a = stored["routines"][i], b = generated["routines"][i];
    for (auto* j : {&a, &b}) j->erase("worst");
    EXPECT_EQ(a, b) << a["routine"];
  }
  Store s(c.db, false);
  ASSERT_EQ(s.runs().size(), 1u);
  EXPECT_EQ(s.runs()[0].key.generator.rfind("file:mine.jsonl#", 0), 0u) << s.runs()[0].key.generator;
  ASSERT_GT(s.finding_count(), 0u);
  for (const auto& f : s.findings()) EXPECT_TRUE(f.case_json.contains("kind")) << f.routine;
  // The same cases again: this campaign, which --resume continues.
  EXPECT_THROW(run(c, log), StoreError);
  c.resume = true;
  EXPECT_NO_THROW(run(c, log));
  // Other cases: another campaign.
  c.resume = false;
  c.cases.pop_back();
  EXPECT_NO_THROW(run(c, log));
}

// A store made before the integer method was renamed names it "fast": the
// same campaign, resumed with --oracle integer.
TEST(Store, AStoresFastOracleIsTheIntegerMethod) {
  TempDir d;
  Store s(d / "f.db", true);
  RunKey old{"sphere/far", 1, 10, 0, 1, "*", "fast", 5};
  const auto id = s.add_run(old);
  RunKey now = old;
  now.oracle = "integer";
  EXPECT_EQ(s.find_run(now), id);
  ASSERT_EQ(s.runs().size(), 1u);
  EXPECT_EQ(s.runs()[0].key.oracle, "integer");
}

TEST(Store, FindingsAreDeduplicated) {
  TempDir d;
  Store s(d / "f.db", true);
  RunKey k{"sphere/far", 1, 10, 0, 1, "*", "fast", 5};
  const auto id = s.add_run(k);
  Finding f{"sphere/textbook/f64", "sphere/far", "false_miss", 0, 3, {{"kind", "sphere"}, {"radius", "0x1p+0"}}};
  s.commit_chunk(id, 0, {}, {f, f});
  Finding g = f;
  g.case_json["id"] = "another id, same inputs";
  s.commit_chunk(id, 1, {}, {g});
  EXPECT_EQ(s.finding_count(), 1u);
}

// A validator for the subset of JSON Schema that reports/report.schema.json
// uses: type, enum, required, properties, items.
void validate_against(const nlohmann::json& v, const nlohmann::json& schema, const std::string& where,
                      std::vector<std::string>& errors) {
  if (schema.contains("type")) {
    const std::string t = schema["type"];
    const bool ok = (t == "object" && v.is_object()) || (t == "array" && v.is_array()) ||
                    (t == "string" && v.is_string()) || (t == "boolean" && v.is_boolean()) ||
                    (t == "integer" && v.is_number_integer()) || (t == "number" && v.is_number());
    if (!ok) {
      errors.push_back(where + ": expected " + t);
      return;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == v;
    if (!found) errors.push_back(where + ": " + v.dump() + " is not one of " + schema["enum"].dump());
  }
  if (schema.contains("required"))
    for (const auto& k : schema["required"])
      if (!v.contains(k.get<std::string>())) errors.push_back(where + ": missing " + k.get<std::string>());
  if (schema.contains("properties") && v.is_object())
    for (const auto& [k, sub] : schema["properties"].items())
      if (v.contains(k)) validate_against(v[k], sub, where + "." + k, errors);
  if (schema.contains("items") && v.is_array())
    for (std::size_t i = 0; i < v.size(); ++i) validate_against(v[i], schema["items"], where + "[" + std::to_string(i) + "]", errors);
}

TEST(Report, JsonValidatesAgainstItsSchema) {
  TempDir d;
  std::ostringstream log;
  for (const char* g : {"sphere/grazing", "polyhedron/uniform", "mesh/seams", "implicit/torus-silhouette"}) {
    auto o = options(g, std::string(g).substr(0, std::string(g).find('/')) + "/*", 600);
    o.db = d / "s.db";
    run(o, log);
  }
  {  // a transformed campaign under every strategy: the summaries' normal blocks
    auto o = options("polygon/uniform@scale", "polygon/winding,polygon/winding@*", 600);
    o.db = d / "s.db";
    run(o, log);
  }
  Store s(d / "s.db", false);
  const auto j = report_json(s);
  std::ifstream in(std::string(GRAZE_SOURCE_DIR) + "/reports/report.schema.json");
  const auto schema = nlohmann::json::parse(in);
  std::vector<std::string> errors;
  validate_against(j, schema, "report", errors);
  EXPECT_TRUE(errors.empty()) << errors.size() << " errors, first: " << (errors.empty() ? "" : errors[0]);
  EXPECT_EQ(j["campaigns"].size(), 5u);
  EXPECT_GT(j["findings"].size(), 0u);
  bool normals = false;
  for (const auto& c : j["campaigns"])
    for (const auto& r : c["summary"]["routines"]) normals = normals || r.contains("normal");
  EXPECT_TRUE(normals);
  // And a report that is not one fails it.
  auto bad = j;
  bad["findings"][0]["reason"] = "oops";
  bad.erase("schema");
  errors.clear();
  validate_against(bad, schema, "report", errors);
  EXPECT_EQ(errors.size(), 2u);
}

TEST(Report, JsonHasItsSchemaAndHtmlItsPlots) {
  TempDir d;
  auto o = options("sphere/grazing", "sphere/textbook/f32,sphere/geometric-stable/f32", 2000);
  o.db = d / "r.db";
  std::ostringstream log;
  run(o, log);
  Store s(o.db, false);
  const auto j = report_json(s);
  EXPECT_EQ(j["schema"], "graze.report/1");
  for (const char* k : {"generator", "seed", "count", "cases_done", "complete", "summary"})
    EXPECT_TRUE(j["campaigns"][0].contains(k)) << k;
  EXPECT_EQ(j["campaigns"][0]["summary"]["schema"], "graze.run/1");
  for (const auto& f : j["findings"])
    for (const char* k : {"routine", "generator", "reason", "bits", "case"}) EXPECT_TRUE(f.contains(k)) << k;
  const std::string html = report_html(j);
  EXPECT_NE(html.find("<svg"), std::string::npos);  // gnuplot is installed by bootstrap.sh
  EXPECT_NE(html.find("graze replay"), std::string::npos);
  const std::string md = report_markdown(j);
  EXPECT_NE(md.find("| `sphere/textbook/f32` |"), std::string::npos);
}

TEST(Report, ATransformedCampaignSetsTheStrategiesSideBySide) {
  TempDir d;
  auto o = options("plane/uniform@scale", "plane/textbook,plane/textbook@*", 2000);
  o.db = d / "r.db";
  std::ostringstream log;
  run(o, log);
  Store s(o.db, false);
  const auto j = report_json(s);
  const std::string html = report_html(j), md = report_markdown(j);
  EXPECT_NE(html.find("Strategies side by side"), std::string::npos);
  EXPECT_NE(html.find("per strategy"), std::string::npos);  // the plot against log2_scale
  EXPECT_NE(md.find("| routine | model (plain) | model-inverse | model-normalized | model-normalized-bug | normal-matrix | world |"),
            std::string::npos);
  EXPECT_NE(md.find("normal p99 / max, flipped"), std::string::npos);
  // The first screen ranks the routines, not their strategies (which
  // would crowd it five to one, on one generator each).
  for (const auto& fo : overview(j))
    for (const auto& r : fo.routines) EXPECT_EQ(r.routine.find('@'), std::string::npos) << r.routine;
  for (const auto& m : failure_modes(j)) EXPECT_EQ(m.variant.find('@'), std::string::npos) << m.variant;
  // A plot's title names the transformed generator as it is spelled: '@'
  // escaped for gnuplot's enhanced text, not replaced.
  EXPECT_NE(html.find("plane/uniform@scale"), std::string::npos);
  EXPECT_EQ(html.find("plane/uniform?scale"), std::string::npos);
}

}  // namespace

namespace {

using namespace graze;

// Regression: the Markdown report wrote the mesh family's table between the
// main table's header and its rows. Every table's header is followed by its
// separator and then by its rows.
TEST(Report, MarkdownTablesAreWhole) {
  TempDir d;
  auto o = options("mesh/seams", "mesh/moller-trumbore/f32,mesh/watertight/f32", 400);
  o.db = d / "m.db";
  std::ostringstream log;
  run(o, log);
  Store s(o.db, false);
  const std::string md = report_markdown(report_json(s));
  std::istringstream in(md);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  // Every table: its header, its separator, then rows (a table's rows
  // starting with the routine, or with its rank at a glance).
  int tables = 0;
  for (std::size_t i = 0; i + 2 < lines.size(); ++i) {
    if (lines[i].rfind("| ", 0) != 0 || lines[i + 1].rfind("|---|", 0) != 0) continue;
    ++tables;
    EXPECT_TRUE(lines[i + 2].rfind("| `mesh/", 0) == 0 || lines[i + 2].rfind("| 1 | `mesh/", 0) == 0)
        << "a table's header is not followed by its rows:\n" << md;
    if (lines[i].rfind("| routine |", 0) == 0) {  // the campaign's: the mesh family's own figures in it
      EXPECT_NE(lines[i].find("cracks (95% CI)"), std::string::npos) << lines[i];
    }
  }
  EXPECT_EQ(tables, 2);  // at a glance, and the campaign's figures with the family's own
  EXPECT_NE(md.find("cracks (95% CI)"), std::string::npos);
}

}  // namespace

namespace {

using namespace graze;

// Regression (issue 16): a store whose generator name closes gnuplot's
// quote made `graze report --html` run system(). Names from a store reach
// gnuplot only as sanitised literals, and HTML only escaped.
TEST(ReportSafety, ACraftedGeneratorNameRunsNothing) {
  TempDir d;
  auto o = options("sphere/grazing", "sphere/textbook/f64,sphere/geometric/f64", 600);
  o.db = d / "x.db";
  std::ostringstream log;
  run(o, log);
  const std::string pwned = d / "pwned";
  const std::string evil = "x' ; system(\"touch " + pwned + "\") ; a='<b>`touch " + pwned + "`</b>";
  ASSERT_TRUE(test::sql(o.db, "UPDATE runs SET generator=?", &evil));
  Store s(o.db, false);
  const auto j = report_json(s);
  const std::string html = report_html(j);
  EXPECT_FALSE(fs::exists(pwned)) << "gnuplot ran a command from the store";
  EXPECT_EQ(html.find("<b>`touch"), std::string::npos);  // escaped in HTML
  EXPECT_NE(html.find("&lt;b&gt;"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);  // the plots were still drawn
}

}  // namespace

// ---------------------------------------------------------------- reproducers

namespace {

using graze::test::TempDir;

// A store of real failures: the textbook sphere in f32 on grazing rays.
std::string failing_store(TempDir& d) {
  std::ostringstream log;
  auto o = options("sphere/grazing", "sphere/textbook/f32", 400);
  o.db = d / "r.db";
  run(o, log);
  return o.db;
}

// Each failure mode's example is shrunk once, into the store; a second pass
// finds it there and shrinks nothing; every reproducer kept is a case that
// still fails its routine the same way.
TEST(Reproducers, EachFailureModeIsShrunkOnceIntoTheStore) {
  TempDir d;
  Store s(failing_store(d), true);
  std::ostringstream log;
  const ShrinkTally first = shrink_reproducers(s, log);
  EXPECT_GT(first.modes, 0u) << log.str();
  EXPECT_GT(first.shrunk, 0u) << log.str();
  EXPECT_EQ(first.shrunk + first.as_found, first.modes);
  const ShrinkTally again = shrink_reproducers(s, log);
  EXPECT_EQ(again.kept, first.modes);
  EXPECT_EQ(again.shrunk + again.as_found, 0u);
  const Routine* r = find_routine("sphere/textbook/f32");
  ASSERT_NE(r, nullptr);
  std::map<std::string, std::string> reason_of;
  for (const auto& f : s.findings()) reason_of[finding_signature(f)] = f.reason;
  for (const auto& [id, rep] : s.reproducers()) {
    auto p = parse_case_json(rep.case_json);
    ASSERT_TRUE(p.c) << p.error;
    const CaseResult cr = evaluate_case(*p.c, {r});
    ASSERT_EQ(cr.per_routine.size(), 1u);
    EXPECT_EQ(failure_reason(*r->family, cr.per_routine[0].outcome), reason_of[id]) << rep.case_json.dump();
  }
}

// The report reads the reproducers and computes none: a store that was
// never shrunk shows each example as found; once shrunk, the report shows
// the stored case, marked shrunk.
TEST(Reproducers, TheReportShowsTheStoredReproducerOrTheCaseAsFound) {
  TempDir d;
  Store s(failing_store(d), true);
  const std::string before = report_markdown(report_json(s));
  EXPECT_EQ(before.find("shrunk:"), std::string::npos);
  std::ostringstream log;
  shrink_reproducers(s, log);
  const nlohmann::json report = report_json(s);
  const std::string after = report_markdown(report);
  EXPECT_NE(after.find("shrunk:"), std::string::npos);
  bool shown = false;
  for (const auto& [id, rep] : s.reproducers())
    if (rep.shrunk) shown = shown || after.find(shell_quote(dump_json(rep.case_json))) != std::string::npos;
  EXPECT_TRUE(shown);
}

// Stores are untrusted input: a reproducer row that is not JSON is a
// StoreError naming the table and the row; one that is JSON but no case is
// not shown (the finding's own case is).
TEST(Reproducers, ARowThatIsNotJsonIsAStoreErrorAndOneThatIsNoCaseIsNotShown) {
  TempDir d;
  const std::string db = failing_store(d);
  std::string id;
  {
    Store s(db, true);
    id = finding_signature(s.findings().at(0));
    s.put_reproducer(id, {nlohmann::json{{"kind", "sphere"}, {"radius", "not a number"}}, true});
    const std::string md = report_markdown(report_json(s));
    EXPECT_EQ(md.find("not a number"), std::string::npos);
  }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "UPDATE reproducers SET case_json='{oops'", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  Store s(db, false);
  try {
    s.reproducers();
    ADD_FAILURE() << "a corrupt row was read";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("table reproducers, row 1"), std::string::npos) << e.what();
  }
}

}  // namespace
