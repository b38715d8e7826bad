// --shard auto: the shard from a scheduler's environment (campaign/shard.hpp),
// and a run under each scheduler's variables equals the explicit --shard.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "campaign/shard.hpp"
#include "tests/src/test_util.hpp"

namespace {

using graze::choose_shard;
using Env = std::map<std::string, std::string>;

graze::ShardChoice choose(const std::string& spec, const Env& env, std::optional<unsigned> shards = std::nullopt) {
  return choose_shard(spec, shards, [&](const char* name) -> const char* {
    auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

std::string error_of(const std::string& spec, const Env& env, std::optional<unsigned> shards = std::nullopt) {
  try {
    choose(spec, env, shards);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const Env kSlurm = {{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_MIN", "5"}, {"SLURM_ARRAY_TASK_MAX", "8"},
                    {"SLURM_ARRAY_TASK_COUNT", "4"}};

TEST(ShardAuto, ASlurmArrayTaskIsItsOffsetFromTheArraysMinimum) {
  const auto c = choose("auto", kSlurm);
  EXPECT_EQ(c.index, 2u);
  EXPECT_EQ(c.count, 4u);
  EXPECT_EQ(c.source, "Slurm job array");
}

TEST(ShardAuto, ASlurmArrayWithAStepCountsInSteps) {
  // --array=10-40:10 → tasks 10, 20, 30, 40: task 30 is shard 2 of 4.
  const Env e = {{"SLURM_ARRAY_TASK_ID", "30"}, {"SLURM_ARRAY_TASK_MIN", "10"}, {"SLURM_ARRAY_TASK_MAX", "40"},
                 {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_STEP", "10"}};
  const auto c = choose("auto", e);
  EXPECT_EQ(c.index, 2u);
  EXPECT_EQ(c.count, 4u);
}

TEST(ShardAuto, ASlurmArrayThatIsNotARegularRangeIsRefusedNamingItsVariables) {
  Env e = kSlurm;  // --array=5,6,9,12: four tasks, but not 5-8
  e["SLURM_ARRAY_TASK_MAX"] = "12";
  const std::string m = error_of("auto", e);
  EXPECT_NE(m.find("not a regular range"), std::string::npos) << m;
  EXPECT_NE(m.find("SLURM_ARRAY_TASK_ID=7"), std::string::npos) << m;
  EXPECT_NE(m.find("_MAX=12"), std::string::npos) << m;
}

TEST(ShardAuto, ASlurmVariableThatIsNotANumberIsNamed) {
  Env e = kSlurm;
  e["SLURM_ARRAY_TASK_COUNT"] = "4; rm -rf /";
  const std::string m = error_of("auto", e);
  EXPECT_NE(m.find("SLURM_ARRAY_TASK_COUNT='4; rm -rf /' is not a number"), std::string::npos) << m;
  e.erase("SLURM_ARRAY_TASK_COUNT");
  EXPECT_NE(error_of("auto", e).find("SLURM_ARRAY_TASK_COUNT is not set"), std::string::npos);
}

TEST(ShardAuto, AKubernetesIndexedJobTakesItsCountFromShardsOrGrazeShards) {
  const Env e = {{"JOB_COMPLETION_INDEX", "3"}};
  const auto a = choose("auto", e, 5u);
  EXPECT_EQ(a.index, 3u);
  EXPECT_EQ(a.count, 5u);
  EXPECT_EQ(a.source, "Kubernetes Indexed Job");
  Env f = e;
  f["GRAZE_SHARDS"] = "8";
  EXPECT_EQ(choose("auto", f).count, 8u);
  const std::string m = error_of("auto", e);
  EXPECT_NE(m.find("GRAZE_SHARDS"), std::string::npos) << m;
  EXPECT_NE(m.find("--shards N"), std::string::npos) << m;
  EXPECT_NE(error_of("auto", f, 5u).find("disagrees with GRAZE_SHARDS=8"), std::string::npos);
}

TEST(ShardAuto, AnIndexOutsideTheCountIsRefused) {
  const std::string m = error_of("auto", {{"JOB_COMPLETION_INDEX", "5"}}, 5u);
  EXPECT_NE(m.find("JOB_COMPLETION_INDEX=5 is outside the count 5"), std::string::npos) << m;
  Env e = kSlurm;
  e["SLURM_ARRAY_TASK_ID"] = "9";
  EXPECT_NE(error_of("auto", e).find("outside its array"), std::string::npos);
}

TEST(ShardAuto, NoSchedulerOrTwoAreRefusedNamingTheVariables) {
  const std::string none = error_of("auto", {});
  EXPECT_NE(none.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << none;
  EXPECT_NE(none.find("JOB_COMPLETION_INDEX"), std::string::npos) << none;
  Env both = kSlurm;
  both["JOB_COMPLETION_INDEX"] = "1";
  EXPECT_NE(error_of("auto", both).find("both"), std::string::npos);
}

TEST(ShardAuto, ShardsThatDisagreeWithTheSchedulerAreRefused) {
  EXPECT_NE(error_of("auto", kSlurm, 3u).find("disagrees with the Slurm job array's 4 tasks"), std::string::npos);
  EXPECT_NE(error_of("1/4", {}, 3u).find("disagrees with --shard 1/4"), std::string::npos);
}

TEST(ShardAuto, AnExplicitShardIsReadAsBefore) {
  const auto c = choose("2/5", kSlurm);  // the environment does not matter
  EXPECT_EQ(c.index, 2u);
  EXPECT_EQ(c.count, 5u);
  EXPECT_NE(error_of("5/5", {}).find("0 <= i < N, or auto"), std::string::npos);
}

// The summary `graze ARGS` writes with these variables set, without what
// differs between processes.
nlohmann::json summary_of(const std::string& args, const std::string& out, const Env& env = {}) {
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  const auto r = graze::test::graze_command(args + " --quiet --json " + out);
  for (const auto& [k, v] : env) unsetenv(k.c_str());
  EXPECT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"seconds", "threads", "timing"}) j.erase(k);
  return j;
}

TEST(ShardAuto, ARunUnderEachSchedulersVariablesEqualsTheExplicitShard) {
  graze::test::TempDir d;
  const std::string run = "run --generator polygon/edges --count 3000 --seed 5 --routines 'polygon/*' ";
  const auto explicit_shard = summary_of(run + "--shard 1/3", d / "explicit.json");
  const auto slurm = summary_of(run + "--shard auto", d / "slurm.json",
                                {{"SLURM_ARRAY_TASK_ID", "11"}, {"SLURM_ARRAY_TASK_MIN", "10"},
                                 {"SLURM_ARRAY_TASK_MAX", "12"}, {"SLURM_ARRAY_TASK_COUNT", "3"}});
  const auto k8s = summary_of(run + "--shard auto", d / "k8s.json", {{"JOB_COMPLETION_INDEX", "1"}, {"GRAZE_SHARDS", "3"}});
  EXPECT_EQ(explicit_shard["shard"], "1/3");
  EXPECT_EQ(slurm.dump(), explicit_shard.dump());
  EXPECT_EQ(k8s.dump(), explicit_shard.dump());
}

}  // namespace

namespace {

// A campaign merged from some of its shards says which are missing and
// which stopped part-way, in JSON, Markdown and HTML.
TEST(ShardStatus, AMissingOrIncompleteShardIsNamedInTheReport) {
  graze::test::TempDir d;
  const std::string run = "run --generator sphere/grazing --count 4000 --chunk 250 --seed 2 --routines "
                          "sphere/textbook/f64 --quiet ";
  std::string stores;
  for (int i : {0, 1, 3}) {
    const std::string db = d / ("s" + std::to_string(i) + ".db");
    ASSERT_EQ(graze::test::graze_command(run + "--shard " + std::to_string(i) + "/4 --db " + db).status, 0);
    stores += " " + db;
  }
  // Shard 1 loses its last two chunks (as a task killed part-way would).
  ASSERT_TRUE(graze::test::sql(d / "s1.db", "DELETE FROM done WHERE chunk >= 2"));
  ASSERT_EQ(graze::test::graze_command("merge" + stores + " --into " + (d / "all.db")).status, 0);
  const auto r = graze::test::graze_command("report " + (d / "all.db") + " --json " + (d / "r.json") + " --md " +
                                            (d / "r.md") + " --html " + (d / "r.html"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(d / "r.json");
  const auto j = nlohmann::json::parse(in);
  const auto& c = j["campaigns"][0];
  EXPECT_FALSE(c["complete"].get<bool>());
  EXPECT_EQ(c["shards_missing"].dump(), "[2]");
  ASSERT_EQ(c["shards_incomplete"].size(), 1u);
  EXPECT_EQ(c["shards_incomplete"][0]["shard"], 1);
  EXPECT_EQ(c["shards_incomplete"][0]["chunks_done"], 2);
  EXPECT_EQ(c["shards_incomplete"][0]["chunks"], 4);  // 1000 cases in chunks of 250
  const std::string said = "1 of 4 shards missing (2); 1 of 4 shards incomplete (1: 2 of 4 chunks)";
  for (const char* f : {"r.md", "r.html"}) {
    std::ifstream t(d / f);
    std::stringstream ss;
    ss << t.rdbuf();
    EXPECT_NE(ss.str().find(said), std::string::npos) << f;
  }
}

}  // namespace
