// A campaign on a real Slurm: a single-node cluster started for the test
// (tests/slurm/cluster.sh: munged, slurmctld, slurmd as root, no systemd),
// the README's two sbatch lines with deploy/slurm/'s scripts — a 4-task
// array and its merge-and-report job afterok the array — and the merged
// campaign equal, figure for figure and finding for finding, to one process
// running the same campaign (and, finding for finding, to the same shards
// run and merged in one process).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/src/test_util.hpp"

namespace {

const std::string kSource = GRAZE_SOURCE_DIR;
using graze::test::read_json;
using graze::test::shell;

// The cluster for one test: started, and stopped whatever the test does.
struct Cluster {
  std::string dir, log;
  int status = -1;
  explicit Cluster(const std::string& d) : dir(d) { log = shell(kSource + "/tests/slurm/cluster.sh start " + dir, status); }
  ~Cluster() {
    int st;
    shell(kSource + "/tests/slurm/cluster.sh stop " + dir, st);
  }
};


// The figures of a report's one campaign, without what depends on how it
// was run (its layout in runs and shards, timings).
nlohmann::json figures(nlohmann::json summary) {
  for (const char* k : {"seconds", "threads", "timing", "db", "complete", "findings", "shard", "cases_without_routine"})
    summary.erase(k);
  return summary;
}

TEST(Slurm, AFourTaskArrayAndItsMergeJobEqualOneProcessCaseForCase) {
  if (geteuid() != 0) GTEST_SKIP() << "slurmd runs as root; the suite is not root here";
  int st = 0;
  shell("command -v slurmctld && command -v slurmd && command -v munged && command -v sbatch", st);
  if (st != 0) GTEST_SKIP() << "Slurm (slurmctld, slurmd, munge) is not installed; ./bootstrap.sh test installs it";
  graze::test::TempDir d;
  Cluster cluster(d / "cluster");
  ASSERT_EQ(cluster.status, 0) << cluster.log;
  const std::string conf = d / "cluster/slurm.conf", out = d / "campaign";
  // The campaign, as the README gives it; the environment is exported to
  // the jobs (sbatch's default --export=ALL).
  const std::string env = "export SLURM_CONF='" + conf + "' GRAZE='" + GRAZE_BINARY + "' GRAZE_OUT='" + out +
                          "' GRAZE_GENERATOR=polyhedron/edges GRAZE_COUNT=20000 GRAZE_SEED=7 "
                          "GRAZE_ROUTINES='polyhedron/*' GRAZE_CHUNK=1000; cd '" + d.path.string() + "'; ";
  const std::string submit = env + "array=$(sbatch --parsable --array=0-3 " + kSource +
                             "/deploy/slurm/campaign.sbatch) && sbatch --parsable --dependency=afterok:$array " +
                             kSource + "/deploy/slurm/merge.sbatch";
  std::string ids = shell(submit, st);
  ASSERT_EQ(st, 0) << ids;
  const std::string merge_job = ids.substr(0, ids.find_first_of("\n;"));
  ASSERT_FALSE(merge_job.empty()) << ids;
  // Wait for the merge job, with a bound (the dependent job starts on the
  // scheduler's next pass after the array ends).
  std::string state;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300)) {
    state = shell(env + "scontrol show job " + merge_job + " -o | grep -o 'JobState=[A-Z_]*'", st);
    if (state.find("COMPLETED") != std::string::npos || state.find("FAILED") != std::string::npos ||
        state.find("CANCELLED") != std::string::npos || state.find("TIMEOUT") != std::string::npos)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::string logs = shell("cat " + d.path.string() + "/graze-*.out", st);
  ASSERT_NE(state.find("COMPLETED"), std::string::npos) << "merge job " << merge_job << ": " << state << "\n" << logs;
  for (int i = 0; i < 4; ++i)
    EXPECT_NE(logs.find("shard " + std::to_string(i) + "/4 (from the Slurm job array)"), std::string::npos) << logs;
  const auto merged = read_json(out + "/report.json");
  ASSERT_EQ(merged["campaigns"].size(), 1u);
  const auto& c = merged["campaigns"][0];
  EXPECT_EQ(c["runs"], 4);
  EXPECT_EQ(c["shards"], 4);
  EXPECT_TRUE(c["complete"].get<bool>());
  EXPECT_TRUE(c["shards_missing"].empty());
  // The same campaign in one process.
  const std::string one = d / "one.db";
  const auto r = graze::test::graze_command("run --generator polyhedron/edges --count 20000 --seed 7 --routines "
                                            "'polyhedron/*' --chunk 1000 --quiet --db " + one);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rep = graze::test::graze_command("report " + one + " --json " + (d / "one.json"));
  ASSERT_EQ(rep.status, 0) << rep.err;
  const auto single = read_json(d / "one.json");
  EXPECT_EQ(figures(c["summary"]).dump(), figures(single["campaigns"][0]["summary"]).dump());
  // Findings are each chunk's worst cases, so they depend on how cases fall
  // into chunks: the same four shards run here, one after the other, and
  // merged here, give the same findings, case for case.
  std::string here;
  for (int i = 0; i < 4; ++i) {
    const std::string db = d / ("local-" + std::to_string(i) + ".db");
    const auto s = graze::test::graze_command("run --generator polyhedron/edges --count 20000 --seed 7 --routines "
                                              "'polyhedron/*' --chunk 1000 --quiet --shard " + std::to_string(i) +
                                              "/4 --db " + db);
    ASSERT_EQ(s.status, 0) << s.err;
    here += " " + db;
  }
  const auto m = graze::test::graze_command("merge" + here + " --into " + (d / "local.db"));
  ASSERT_EQ(m.status, 0) << m.err;
  ASSERT_EQ(graze::test::graze_command("report " + (d / "local.db") + " --json " + (d / "local.json")).status, 0);
  const auto local = read_json(d / "local.json");
  EXPECT_GT(local["findings"].size(), 0u);
  EXPECT_EQ(merged["findings"].dump(), local["findings"].dump());
  std::ifstream html(out + "/report.html");
  EXPECT_TRUE(html.good());
}

}  // namespace
