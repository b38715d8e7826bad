// Plugins (include/graze/plugin.h): refused with a reason when malformed;
// out of process, a routine's crash, hang or floating-point environment
// change is a finding on its case, counted, replayable, and the campaign
// goes on with no case lost.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "gen/generators.hpp"
#include "gen/geometry.hpp"
#include "src/families/sphere.hpp"
#include "host/plugin.hpp"
#include "campaign/runner.hpp"
#include "campaign/store.hpp"
#include "tests/src/test_util.hpp"

namespace {

using namespace graze;
namespace fs = std::filesystem;

const std::string dir = GRAZE_PLUGIN_DIR;
std::string plugin(const std::string& name) { return dir + "/" + name + ".so"; }

using Result = test::CommandResult;
Result sh(const std::string& args) { return test::graze_command(args); }

using test::TempDir;

// faulty.c's choice of cases, computed here from the same inputs.
std::uint64_t faulty_hash(const SphereCase& s) {
  std::uint64_t h = 1469598103934665603ull, u;
  for (int i = 0; i < 3; ++i) {
    std::memcpy(&u, &s.ray.o[i], 8);
    h = (h ^ u) * 1099511628211ull;
    std::memcpy(&u, &s.ray.d[i], 8);
    h = (h ^ u) * 1099511628211ull;
  }
  return h ^ (h >> 29);
}
// The indices of sphere/uniform (seed 4) cases that faulty.c picks (hash % m == r).
std::set<std::uint64_t> picked(std::uint64_t count, std::uint64_t m, std::uint64_t r) {
  std::set<std::uint64_t> out;
  const auto* g = gen::find_generator("sphere/uniform");
  for (std::uint64_t i = 0; i < count; ++i)
    if (faulty_hash(gen::generate(*g, 4, i).as<SphereCase>()) % m == r) out.insert(i);
  return out;
}

nlohmann::json run_json(const std::string& args, TempDir& d) {
  const Result r = sh("run " + args + " --json " + d / "s.json" + " --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
  std::ifstream in(d / "s.json");
  return nlohmann::json::parse(in);
}

// ---------------------------------------------------------------- refused

struct Refused {
  const char* name;  // the test's name
  const char* file;
  const char* expect;
};
void PrintTo(const Refused& r, std::ostream* os) { *os << r.name; }
class RefusedPlugins : public ::testing::TestWithParam<Refused> {};

TEST_P(RefusedPlugins, SayWhy) {
  for (const char* mode : {"", "--in-process"}) {
    const Result r = sh(std::string("list ") + mode + " --plugin " + plugin(GetParam().file));
    EXPECT_EQ(r.status, 2) << mode;
    EXPECT_NE(r.err.find(GetParam().expect), std::string::npos) << mode << ": " << r.err;
  }
}
INSTANTIATE_TEST_SUITE_P(
    Plugins, RefusedPlugins,
    ::testing::Values(Refused{"AnotherAbi", "plugin_bad1", "built for plugin ABI version 999; this graze speaks version 1"},
                      Refused{"DuplicateName", "plugin_bad2", "routine 1 duplicates sphere/bad.a/f64"},
                      Refused{"UnknownFamily", "plugin_bad3", "unknown family 'torus'"},
                      Refused{"NoFunction", "plugin_bad4", "routine 1: no function"},
                      Refused{"BadName", "plugin_bad5", "the plugin's name 'Bad Name' is not [a-z0-9_-]+"},
                      Refused{"NoEntryPoint", "plugin_bad_none", "no entry point graze_plugin_entry"},
                      Refused{"NoSuchFile", "no_such_plugin", "cannot load"}),
    [](const ::testing::TestParamInfo<Refused>& i) { return std::string(i.param.name); });

// 'sphere/faulty/*' selects the plugin's routines by its name, as
// 'sphere/faulty.*' does; a built-in pattern still selects built-ins only.
TEST(Plugins, APluginsNameSelectsItsRoutines) {
  TempDir d;
  const auto s = run_json("--plugin " + plugin("plugin_faulty") +
                              " --routines 'sphere/faulty/f64,sphere/textbook' --generator sphere/uniform --count 50", d);
  std::set<std::string> names;
  for (const auto& r : s["routines"]) names.insert(r["routine"].get<std::string>());
  EXPECT_EQ(names, (std::set<std::string>{"sphere/faulty.crashy/f64", "sphere/faulty.hangs/f64", "sphere/faulty.ftz/f64",
                                          "sphere/faulty.chatty/f64", "sphere/faulty.exits/f64",
                                          "sphere/faulty.forks/f64", "sphere/faulty.own-handler/f64",
                                          "sphere/faulty.resets-handler/f64", "sphere/faulty.recovers/f64",
                                          "sphere/faulty.alarms/f64", "sphere/faulty.helper/f64",
                                          "sphere/faulty.writes-pipe/f64", "sphere/faulty.escapes/f64", "sphere/faulty.slow/f64",
                                          "sphere/textbook/f32", "sphere/textbook/f64", "sphere/textbook/f80"}));
}

TEST(Plugins, RoutinesAreListedUnderTheirPrefix) {
  const Result r = sh("list --plugin " + plugin("plugin_faulty"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sphere/faulty.crashy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sphere/textbook"), std::string::npos);  // the built-in ones still there
}

TEST(Plugins, AnImplicitRoutineSeesTheShapeAndDeclinesTheOthers) {
  TempDir d;
  // A head-on torus (first root t = 7) and a tanglecube, given as cases.
  {
    std::ofstream c(d / "c.jsonl");
    c << R"({"kind":"implicit","ray":{"o":[-10,0,0],"d":[1,0,0]},"torus":{"center":[0,0,0],"axis":"z","R":2,"r":1}})"
      << "\n"
      << R"({"kind":"implicit","ray":{"o":[-10,0.1,0.2],"d":[1,0,0]},"tanglecube":{"center":[0,0,0],"scale":1}})"
      << "\n";
  }
  const auto s = run_json("--plugin " + plugin("plugin_torus") + " --routines 'implicit/torus.march/f64' --cases " +
                              d / "c.jsonl",
                          d);
  ASSERT_EQ(s["routines"].size(), 1u);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["invalid"], 1);  // the tanglecube: not applicable
  EXPECT_EQ(r["strict"], 1);
  EXPECT_EQ(r["misclassified"], 0);
  EXPECT_LE(r["ulps"]["max"].get<double>(), 2.0);
}

TEST(Plugins, AnImplicitRoutineGivesTheSameFiguresInAndOutOfProcess) {
  TempDir d;
  auto figures = [](nlohmann::json j) {
    for (const char* k : {"seconds", "threads", "timing"}) j.erase(k);
    return j;
  };
  const std::string args = "--plugin " + plugin("plugin_torus") +
                           " --routines 'implicit/torus.march/f64' --generator implicit/torus-silhouette --count 500";
  const auto a = figures(run_json(args, d)), b = figures(run_json(args + " --in-process", d));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["routines"][0]["cases"], 500);
}

// ---------------------------------------------------------------- isolation

TEST(PluginIsolation, ACrashIsAFindingAndTheCampaignGoesOn) {
  TempDir d;
  const std::uint64_t n = 6000;
  const auto expected = picked(n, 1000, 7);
  ASSERT_GE(expected.size(), 2u);  // the test means something
  const auto s = run_json("--plugin " + plugin("plugin_faulty") +
                              " --routines 'sphere/faulty.crashy/f64,sphere/textbook/f64' --generator sphere/uniform"
                              " --count 6000 --seed 4 --chunk 1000 --db " + d / "c.db",
                          d);
  const auto& crashy = s["routines"][1];
  ASSERT_EQ(crashy["routine"], "sphere/faulty.crashy/f64");
  EXPECT_EQ(crashy["cases"], n);  // no case lost
  EXPECT_EQ(crashy["crashes"], expected.size());
  EXPECT_EQ(crashy["timeouts"], 0);
  // The other cases were answered as the built-in textbook answers them.
  EXPECT_EQ(crashy["strict"].get<std::uint64_t>() + crashy["boundary"].get<std::uint64_t>(), n - expected.size());
  EXPECT_EQ(crashy["false_hit"], s["routines"][0]["false_hit"]);
  // Every crash is a finding on its case.
  Store store(d / "c.db", false);
  std::set<std::uint64_t> found;
  for (const auto& f : store.findings())
    if (f.reason == "crash:SIGSEGV") found.insert(f.case_index);
  EXPECT_EQ(found, expected);
}

TEST(PluginIsolation, ReplayReproducesACrashFinding) {
  TempDir d;
  run_json("--plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty.crashy/f64' --generator sphere/uniform"
           " --count 3000 --seed 4 --chunk 1000 --db " + d / "c.db", d);
  Store store(d / "c.db", false);
  std::string id;
  for (const auto& f : store.findings())
    if (f.reason == "crash:SIGSEGV") id = finding_signature(f);
  ASSERT_FALSE(id.empty());
  const Result r = sh("replay --plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty.*' --db " + d / "c.db" +
                      " " + id + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["routines"].size(), 14u);  // faulty.c's routines
  EXPECT_EQ(j["routines"][0]["routine"], "sphere/faulty.crashy/f64");
  EXPECT_EQ(j["routines"][0]["answer"], "crash:SIGSEGV");
  EXPECT_EQ(j["routines"][0]["outcome"], "CRASH:SIGSEGV");
}

// Regression: audited code that calls exit() flushes none of the batch's
// answers; graze blamed the first unanswered case, restarted, and blamed
// the next (653 cases of 3000 "crashed" where 3 did). Now the rest of the
// batch runs a case at a time, and exactly the cases that exit are faults.
TEST(PluginIsolation, AnExitIsAFindingOnTheCaseThatExits) {
  TempDir d;
  const std::uint64_t n = 6000;
  const auto expected = picked(n, 1000, 7);
  const auto s = run_json("--plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty.exits/f64'"
                          " --generator sphere/uniform --count 6000 --seed 4 --chunk 3000 --db " + d / "e.db", d);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["crashes"], expected.size());
  EXPECT_EQ(r["strict"].get<std::uint64_t>() + r["boundary"].get<std::uint64_t>(), n - expected.size());
  Store store(d / "e.db", false);
  std::set<std::uint64_t> found;
  for (const auto& f : store.findings())
    if (f.reason == "crash:exit 3") found.insert(f.case_index);
  EXPECT_EQ(found, expected);
}

TEST(PluginIsolation, AHangIsATimeoutAndTheCampaignGoesOn) {
  TempDir d;
  const auto expected = picked(1500, 500, 3);
  ASSERT_GE(expected.size(), 1u);
  const auto s = run_json("--plugin " + plugin("plugin_faulty") + " --case-timeout 0.2 --routines 'sphere/faulty.hangs/f64'"
                          " --generator sphere/uniform --count 1500 --seed 4 --chunk 500 --db " + d / "h.db", d);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["cases"], 1500);
  EXPECT_EQ(r["timeouts"], expected.size());
  EXPECT_EQ(r["crashes"], 0);
  Store store(d / "h.db", false);
  std::set<std::uint64_t> found;
  for (const auto& f : store.findings())
    if (f.reason == "timeout") found.insert(f.case_index);
  EXPECT_EQ(found, expected);
}

// Audited code that prints (100 KB, more than a pipe holds) neither hangs
// the worker nor garbles its answers: its stdout is not the protocol's.
TEST(PluginIsolation, APluginThatPrintsToStdoutIsNoFault) {
  TempDir d;
  const auto chatty = picked(2000, 100, 5);
  ASSERT_GE(chatty.size(), 5u);  // it did print, on these cases
  const auto s = run_json("--plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty.chatty/f64,sphere/textbook/f64'"
                          " --generator sphere/uniform --count 2000 --seed 4", d);
  ASSERT_EQ(s["routines"].size(), 2u);
  const bool first = s["routines"][0]["routine"] == "sphere/faulty.chatty/f64";
  const auto& chat = s["routines"][first ? 0 : 1];
  const auto& textbook = s["routines"][first ? 1 : 0];
  EXPECT_EQ(chat["cases"], 2000);
  EXPECT_EQ(chat["crashes"], 0);
  EXPECT_EQ(chat["timeouts"], 0);
  EXPECT_EQ(chat["bad_returns"], 0);
  // The plugin's formula is the built-in textbook's: the same figures.
  for (const char* k : {"misclassified", "false_hit", "false_miss", "wrong_root", "errors_measured"})
    EXPECT_EQ(chat[k], textbook[k]) << k;
}

// The count is exact, so the environment was restored after each case that
// changed it (otherwise every later case would count too).
TEST(PluginIsolation, AChangedFpEnvironmentIsCountedPerCaseAndRestored) {
  TempDir d;
  const auto expected = picked(2000, 10, 0);
  for (const char* mode : {"", " --in-process"}) {
    const auto s = run_json(std::string("--plugin ") + plugin("plugin_faulty") + mode +
                                " --routines 'sphere/faulty.ftz/f64' --generator sphere/uniform --count 2000 --seed 4",
                            d);
    const auto& r = s["routines"][0];
    EXPECT_EQ(r["fpenv"], expected.size()) << mode;
    EXPECT_EQ(r["crashes"], 0) << mode;
    bool named = false;
    for (const auto& w : r["worst"]) named = named || w["graze"]["reason"] == "fpenv:ftz,daz";
    EXPECT_TRUE(named) << mode;
  }
}

TEST(PluginIsolation, InProcessAndOutOfProcessGiveTheSameFigures) {
  TempDir d;
  auto figures = [](nlohmann::json j) {
    for (const char* k : {"seconds", "threads", "timing"}) j.erase(k);
    return j;
  };
  const std::string args = "--plugin " + plugin("plugin_faulty") +
                           " --routines 'sphere/faulty.ftz/f64' --generator sphere/grazing --count 3000 --seed 2";
  const auto a = figures(run_json(args, d)), b = figures(run_json(args + " --in-process", d));
  EXPECT_EQ(a, b);
}

TEST(PluginIsolation, ResumeKeepsPluginFigures) {
  TempDir d;
  const std::string base = "--plugin " + plugin("plugin_faulty") +
                           " --routines 'sphere/faulty.crashy/f64' --generator sphere/uniform --count 4000 --seed 4"
                           " --chunk 1000 --db " + d / "r.db";
  const auto first = run_json(base + " --time-budget 0.000001", d);  // stops after the chunks in flight
  const auto done = run_json(base + " --resume", d);
  EXPECT_EQ(done["routines"][0]["cases"], 4000);
  EXPECT_EQ(done["routines"][0]["crashes"], picked(4000, 1000, 7).size());
  EXPECT_TRUE(done["complete"].get<bool>());
  // A report without --plugin still shows the plugin's routine.
  const Result rep = sh("report " + d / "r.db" + " --json " + d / "rep.json");
  ASSERT_EQ(rep.status, 0) << rep.err;
  std::ifstream in(d / "rep.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["campaigns"][0]["summary"]["routines"][0]["routine"], "sphere/faulty.crashy/f64");
}

// ---------------------------------------------------------------- audited code that behaves like real code

// The findings of a campaign's store with a reason that starts with `prefix`, by case.
std::set<std::uint64_t> findings_of(const fs::path& db, const std::string& prefix) {
  Store store(db, false);
  std::set<std::uint64_t> found;
  for (const auto& f : store.findings())
    if (f.reason.rfind(prefix, 0) == 0) found.insert(f.case_index);
  return found;
}

// A routine that kills its process in a way graze's worker did not arrange
// (its own handler, the default one, a helper holding the pipes, an alarm,
// bytes on the answer channel) is blamed for exactly the cases it dies on,
// with one chunk (every case in one request) and with four.
struct Culprit {
  const char* routine;
  const char* reason;  // the findings' reason (a prefix)
};
void PrintTo(const Culprit& c, std::ostream* os) { *os << c.routine; }
class Culprits : public ::testing::TestWithParam<std::tuple<Culprit, int>> {};
TEST_P(Culprits, AreExactlyTheCasesThatFail) {
  const auto [c, chunk] = GetParam();
  TempDir d;
  const std::uint64_t n = 6000;
  const auto expected = picked(n, 1000, 7);
  ASSERT_GE(expected.size(), 2u);
  const auto s = run_json("--plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty." + c.routine +
                              "/f64,sphere/textbook/f64' --generator sphere/uniform --count 6000 --seed 4 --chunk " +
                              std::to_string(chunk) + " --db " + d / "c.db",
                          d);
  ASSERT_EQ(s["routines"].size(), 2u);
  const bool first = s["routines"][0]["routine"] != "sphere/textbook/f64";
  const auto& r = s["routines"][first ? 0 : 1];
  const auto& textbook = s["routines"][first ? 1 : 0];
  EXPECT_EQ(r["cases"], n);
  EXPECT_EQ(r["crashes"].get<std::uint64_t>() + r["timeouts"].get<std::uint64_t>(), expected.size());
  EXPECT_EQ(findings_of(d / "c.db", c.reason), expected);
  // Every other case answered as the textbook routine answers it.
  EXPECT_EQ(r["strict"].get<std::uint64_t>() + r["boundary"].get<std::uint64_t>(), n - expected.size());
  EXPECT_LE(r["false_hit"].get<std::uint64_t>(), textbook["false_hit"].get<std::uint64_t>());
}
INSTANTIATE_TEST_SUITE_P(
    PluginIsolation, Culprits,
    ::testing::Combine(::testing::Values(Culprit{"own-handler", "crash:SIGSEGV"}, Culprit{"resets-handler", "crash:SIGSEGV"},
                                         Culprit{"helper", "crash:SIGSEGV"}, Culprit{"alarms", "crash:SIGALRM"},
                                         Culprit{"writes-pipe", "crash:garbled answer"}),
                       ::testing::Values(6000, 1500)),
    [](const auto& info) {
      std::string name = std::get<0>(info.param).routine;
      for (auto& ch : name)
        if (ch == '-') ch = '_';
      return name + "_chunk" + std::to_string(std::get<1>(info.param));
    });

// A routine that forks a child which falls through into graze's loop, or
// that handles its own SIGSEGV, is a textbook routine: its figures are the
// built-in textbook's, with no fault, with one chunk and with four.
class Innocents : public ::testing::TestWithParam<std::tuple<const char*, int>> {};
TEST_P(Innocents, GiveTheTextbookFigures) {
  const auto [routine, chunk] = GetParam();
  TempDir d;
  const auto s = run_json("--plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty." + routine +
                              "/f64,sphere/textbook/f64' --generator sphere/uniform --count 4000 --seed 4 --chunk " +
                              std::to_string(chunk),
                          d);
  ASSERT_EQ(s["routines"].size(), 2u);
  const bool first = s["routines"][0]["routine"] != "sphere/textbook/f64";
  const auto& r = s["routines"][first ? 0 : 1];
  const auto& textbook = s["routines"][first ? 1 : 0];
  EXPECT_EQ(r["cases"], 4000);
  EXPECT_EQ(r["crashes"], 0);
  EXPECT_EQ(r["timeouts"], 0);
  for (const char* k : {"misclassified", "false_hit", "false_miss", "wrong_root", "errors_measured", "strict", "boundary"})
    EXPECT_EQ(r[k], textbook[k]) << k;
}
INSTANTIATE_TEST_SUITE_P(PluginIsolation, Innocents,
                         ::testing::Combine(::testing::Values("forks", "recovers"), ::testing::Values(4000, 1000)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param)) + "_chunk" + std::to_string(std::get<1>(info.param));
                         });

// Regression: --case-timeout 1e10 (meant as "never") overflowed the
// worker's nanoseconds, turning correct cases into timeouts; NaN did too.
TEST(PluginIsolation, ACaseTimeoutOutsideItsRangeIsRefused) {
  for (const char* v : {"1e10", "nan", "inf", "0", "-1", "86401", "1s"}) {
    const Result r = sh("run --plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty.crashy/f64' "
                        "--generator sphere/uniform --count 10 --case-timeout " + v);
    EXPECT_NE(r.status, 0) << v;
    EXPECT_NE(r.err.find("--case-timeout"), std::string::npos) << v << ": " << r.err;
  }
  const Result ok = sh("run --plugin " + plugin("plugin_faulty") + " --routines 'sphere/faulty.crashy/f64' "
                       "--generator sphere/uniform --count 10 --quiet --case-timeout 86400");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// Regression: graze list printed a plugin's description raw, terminal
// escapes and a forged line of its own included.
TEST(PluginIsolation, ADescriptionIsPrintedWithItsControlsEscaped) {
  const Result r = sh("list --plugin " + plugin("plugin_faulty"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos);
  EXPECT_EQ(r.out.find('\r'), std::string::npos);
  EXPECT_EQ(r.out.find("\xc2\x9b"), std::string::npos);
  EXPECT_EQ(r.out.find('\x9b'), std::string::npos);
  EXPECT_EQ(r.out.find("\nsphere/forged"), std::string::npos);
  EXPECT_NE(r.out.find("\\x1b[31mred\\x1b[0m\\x0asphere/forged.line/f64"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("caf\xc3\xa9"), std::string::npos);  // UTF-8 text kept as it is
}

// Regression: kill -9 of graze while a plugin's case spins left its worker
// running at full speed until the case timeout (here an hour).
TEST(PluginIsolation, AWorkerEndsWithTheGrazeThatStartedIt) {
  TempDir d;
  const pid_t graze = fork();
  ASSERT_GE(graze, 0);
  if (graze == 0) {
    const std::string lib = plugin("plugin_faulty");
    execl(GRAZE_BINARY, GRAZE_BINARY, "run", "--plugin", lib.c_str(), "--routines", "sphere/faulty.hangs/f64",
          "--generator", "sphere/uniform", "--count", "1500", "--seed", "4", "--threads", "1", "--case-timeout",
          "3600", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  // The worker: a process whose parent is this graze.
  auto workers = [graze] {
    std::vector<pid_t> out;
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string name = e.path().filename();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream st(e.path() / "stat");
      std::string line;
      std::getline(st, line);
      const auto close = line.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream rest(line.substr(close + 2));
      char state = 0;
      long ppid = 0;
      rest >> state >> ppid;
      if (ppid == graze && state != 'Z') out.push_back(std::stoi(name));
    }
    return out;
  };
  std::vector<pid_t> w;
  for (int i = 0; i < 400 && w.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    w = workers();
  }
  ASSERT_FALSE(w.empty()) << "no worker started";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // into the spinning case
  kill(graze, SIGKILL);
  waitpid(graze, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 400 && !gone; ++i) {
    gone = true;
    for (pid_t p : w) gone = gone && (kill(p, 0) != 0 || [&] {
                                 std::ifstream st("/proc/" + std::to_string(p) + "/stat");
                                 std::string line;
                                 std::getline(st, line);
                                 const auto close = line.rfind(')');
                                 return close != std::string::npos && line.size() > close + 2 && line[close + 2] == 'Z';
                               }());
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  EXPECT_TRUE(gone) << "a worker outlived graze by 10 s";
  for (pid_t p : w) kill(p, SIGKILL);
}

// ---------------------------------------------------------------- stated contracts

std::string cases_file(TempDir& d, const std::string& name, const std::string& text) {
  const std::string f = d / name;
  std::ofstream(f) << text;
  return f;
}

// A library that by design answers nothing from inside a solid (Bullet's
// rayTest) and says so (GRAZE_NO_INSIDE) has those cases counted apart, as
// outside its contract, not as false misses; unstated, they are false misses.
TEST(Contracts, AnInsideOriginIsOutsideANoInsideContract) {
  TempDir d;
  const std::string f = cases_file(
      d, "inside.jsonl",
      R"({"kind":"sphere","ray":{"o":[0,0,0.5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"
      "\n"
      R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"
      "\n");
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'sphere/contracts.outside-*' --cases " + f, d);
  ASSERT_EQ(s["routines"].size(), 2u);
  for (const auto& r : s["routines"]) {
    const bool stated = r["routine"] == "sphere/contracts.outside-only/f64";
    EXPECT_EQ(r["outside_contract"], stated ? 1 : 0) << r["routine"];
    EXPECT_EQ(r["false_miss"], stated ? 0 : 1) << r["routine"];
    EXPECT_EQ(r["strict"], stated ? 1 : 2) << r["routine"];
  }
}

// A routine that answers GRAZE_OUTSIDE_RANGE (the input is beyond the
// working range its library states or asserts, as Embree's ray.valid())
// has that case counted outside its contract, not judged and not a crash;
// its cases inside the range are judged as usual.
TEST(Contracts, AnInputBeyondAStatedRangeIsOutsideTheContract) {
  TempDir d;
  const std::string f = cases_file(
      d, "far.jsonl",
      R"({"kind":"sphere","ray":{"o":["0x1.8p+20",0,0],"d":[-1,0,0]},"center":[0,0,0],"radius":1})"
      "\n"
      R"({"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1})"
      "\n");
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'sphere/contracts.bounded/*' --cases " + f, d);
  ASSERT_EQ(s["routines"].size(), 1u);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["outside_contract"], 1);
  EXPECT_EQ(r["strict"], 1);
  EXPECT_EQ(r["false_miss"], 0);
  EXPECT_EQ(r["crashes"], 0);
}

// A ray exactly through the shared edge of two triangles (the edge from
// (1,0,0) to (0,1,0), met at (1/2, 1/2, 0)): an enumeration reports both,
// rightly for an all-hits API (double_reports, no failure), and a routine
// that promises parity (GRAZE_PARITY) is charged a double hit.
TEST(Contracts, ADoubleHitIsAFailureOnlyUnderTheParityContract) {
  TempDir d;
  const std::string f = cases_file(
      d, "edge.jsonl",
      R"({"kind":"mesh","ray":{"o":[0.5,0.5,1],"d":[0,0,-1]},"vertices":[[0,0,0],[1,0,0],[0,1,0],[1,1,0]],)"
      R"("triangles":[[0,1,2],[1,3,2]]})"
      "\n");
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'mesh/contracts.all-hits*' --cases " + f, d);
  ASSERT_EQ(s["routines"].size(), 2u);
  for (const auto& r : s["routines"]) {
    const bool parity = r["routine"] == "mesh/contracts.all-hits-parity/f64";
    EXPECT_EQ(r["double_hits"], parity ? 1 : 0) << r["routine"];
    EXPECT_EQ(r["double_reports"], parity ? 0 : 1) << r["routine"];
    bool charged = false;
    for (const auto& w : r["worst"]) charged = charged || w["graze"]["reason"] == "double_hit";
    EXPECT_EQ(charged, parity) << r["routine"];
  }
}

// A routine that culls back faces (three.js's intersectTriangle with
// backfaceCulling) and says so (GRAZE_CULL_BACK) is not judged where the
// exact first hit is on a back face; a front hit and a miss are judged.
// Unstated, the back face's case is a false miss. The triangle's normal
// (1,0,0) × (0,1,0) is +z: a ray going down meets its front.
const char* kFacingCases =
    R"({"kind":"mesh","ray":{"o":[0.25,0.25,1],"d":[0,0,-1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]],"triangles":[[0,1,2]]})"
    "\n"
    R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]],"triangles":[[0,1,2]]})"
    "\n"
    R"({"kind":"mesh","ray":{"o":[2,2,1],"d":[0,0,-1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]],"triangles":[[0,1,2]]})"
    "\n";

TEST(Contracts, ABackFaceFirstHitIsOutsideACullBackContract) {
  TempDir d;
  const std::string f = cases_file(d, "facing.jsonl", kFacingCases);
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'mesh/contracts.front-*' --cases " + f, d);
  ASSERT_EQ(s["routines"].size(), 2u);
  for (const auto& r : s["routines"]) {
    const bool stated = r["routine"] == "mesh/contracts.front-hits/f64";
    EXPECT_EQ(r["outside_contract"], stated ? 1 : 0) << r["routine"];
    EXPECT_EQ(r["false_miss"], stated ? 0 : 1) << r["routine"];
    EXPECT_EQ(r["strict"], stated ? 2 : 3) << r["routine"];
  }
}

// Behind the back face, a front face: the exact first hit is the back
// face's, so a culling routine (which rightly answers the front face
// further on) is not judged there; the mirrored mesh (the ray from the
// other side) is judged, its first hit a front face.
TEST(Contracts, ACullingRoutineIsJudgedOnlyWhereTheFirstHitIsAFrontFace) {
  TempDir d;
  // Two parallel triangles at z = 0 (normal +z) and z = 1 (normal −z, wound the other way).
  const std::string mesh = R"("vertices":[[0,0,0],[1,0,0],[0,1,0],[0,0,1],[1,0,1],[0,1,1]],"triangles":[[0,1,2],[3,5,4]]})";
  const std::string f = cases_file(d, "two.jsonl",
                                   R"({"kind":"mesh","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},)" + mesh + "\n" +
                                       R"({"kind":"mesh","ray":{"o":[0.25,0.25,0.5],"d":[0,0,1]},)" + mesh + "\n");
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'mesh/contracts.front-hits/*' --cases " + f, d);
  ASSERT_EQ(s["routines"].size(), 1u);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["outside_contract"], 1);
  EXPECT_EQ(r["strict"], 1);
  EXPECT_EQ(r["misclassified"], 0);
}

// The polygon family under the same contract: a triangle met from behind
// is outside it.
TEST(Contracts, APolygonMetFromBehindIsOutsideACullBackContract) {
  TempDir d;
  const std::string f = cases_file(
      d, "poly.jsonl",
      R"({"kind":"polygon","ray":{"o":[0.25,0.25,1],"d":[0,0,-1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]]})"
      "\n"
      R"({"kind":"polygon","ray":{"o":[0.25,0.25,-1],"d":[0,0,1]},"vertices":[[0,0,0],[1,0,0],[0,1,0]]})"
      "\n");
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'polygon/contracts.front-triangle/*' --cases " + f, d);
  ASSERT_EQ(s["routines"].size(), 1u);
  EXPECT_EQ(s["routines"][0]["outside_contract"], 1);
  EXPECT_EQ(s["routines"][0]["strict"], 1);
  EXPECT_EQ(s["routines"][0]["false_miss"], 0);
}

// ---------------------------------------------------------------- transforms

// A plugin routine on a transformed case runs under each strategy, given
// the model-space ray or the world-space object as a built-in routine is:
// the example plugin's textbook sphere and Moller-Trumbore mesh (the same
// formulas as the built-ins) give the built-ins' figures under every
// strategy, f32 and f64. The normal matrix changes only a normal, which a
// plugin routine does not answer: no such variant.
TEST(PluginStrategies, APluginRoutineUnderEachStrategyMatchesTheBuiltInOne) {
  TempDir d;
  const std::pair<const char*, const char*> runs[] = {{"sphere/far@translate", "sphere"}, {"mesh/seams@chain", "mesh"}};
  for (const auto& [gen, fam] : runs) {
    const std::string mine = std::string(fam) == "sphere" ? "example_c.textbook" : "example_c.mt";
    const std::string builtin = std::string(fam) == "sphere" ? "textbook" : "moller-trumbore";
    const auto s = run_json("--plugin " + plugin("plugin_example_c") + " --routines '" + fam + "/" + mine + "/*," + fam +
                                "/" + mine + "@*," + fam + "/" + builtin + "/*," + fam + "/" + builtin + "@*' --generator " +
                                gen + " --count 1500 --seed 1",
                            d);
    std::map<std::string, nlohmann::json> by;
    for (const auto& r : s["routines"]) by[r["routine"].get<std::string>()] = r;
    int compared = 0;
    for (const char* st : {"", "@model-inverse", "@model-normalized", "@model-normalized-bug", "@world"})
      for (const char* t : {"f32", "f64"}) {
        const std::string p = std::string(fam) + "/" + mine + st + "/" + t, b = std::string(fam) + "/" + builtin + st + "/" + t;
        if (!by.count(b)) continue;  // no @world for spheres
        ASSERT_TRUE(by.count(p)) << p;
        for (const char* k : {"strict", "false_hit", "false_miss", "misclassified", "cracks"})
          if (by[b].contains(k)) {
            EXPECT_EQ(by[p][k], by[b][k]) << p << " " << k;
          }
        EXPECT_EQ(by[p]["bits"]["max"], by[b]["bits"]["max"]) << p;
        ++compared;
      }
    EXPECT_GE(compared, 8) << gen;
    EXPECT_EQ(by.count(std::string(fam) + "/" + mine + "@normal-matrix/f64"), 0u);
  }
}

// ---------------------------------------------------------------- graze audit

// graze audit on the example C plugin (sphere and mesh routines): every
// generator of those families, the plugin's routines beside the built-ins,
// one campaign, one report, the summaries and a gate, and the worst findings
// with a replay command that works as printed.
TEST(Audit, RunsEveryGeneratorOfThePluginsFamiliesIntoOneReport) {
  TempDir d;
  const std::string out = d / "audit";
  const Result r = sh("audit --plugin " + plugin("plugin_example_c") + " --out " + out + " --count 200 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("graze run:"), std::string::npos) << r.err;  // --quiet: no run's line either
  for (const char* f : {"campaign.db", "report.html", "report.md", "report.json", "gate.txt", "sphere-grazing.json",
                        "sphere-far.json", "mesh-seams.json"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  std::ifstream in(fs::path(out) / "sphere-grazing.json");
  const auto s = nlohmann::json::parse(in);
  std::set<std::string> names;
  for (const auto& x : s["routines"]) names.insert(x["routine"].get<std::string>());
  EXPECT_TRUE(names.count("sphere/example_c.textbook/f64")) << r.out;
  EXPECT_TRUE(names.count("sphere/textbook/f64"));  // the built-in beside it
  // The worst finding's replay command, as printed, replays it.
  const auto at = r.out.find("graze replay ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string cmd = r.out.substr(at + std::string("graze replay ").size(), r.out.find('\n', at) - at - 13);
  const Result again = sh("replay " + cmd);
  EXPECT_EQ(again.status, 0) << cmd << ": " << again.err;
}

// A user's own cases enter the audit: a campaign named by the file, the
// plugin's routine beside the built-ins, in the report and with a summary.
TEST(Audit, TakesTheUsersCaseFilesAsCampaignsOfTheirOwn) {
  TempDir d;
  const std::string out = d / "audit", cases = d / "far-spheres.jsonl";
  ASSERT_EQ(sh("cases sphere/far --count 40 --seed 5 > " + cases).status, 0);
  const Result r = sh("audit --plugin " + plugin("plugin_example_c") + " --routines 'sphere/example_c.textbook/*' --out " +
                      out + " --count 50 --cases " + cases + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(fs::path(out) / "cases-far-spheres.json");
  ASSERT_TRUE(in) << r.err;
  const auto s = nlohmann::json::parse(in);
  std::set<std::string> names;
  for (const auto& x : s["routines"]) {
    names.insert(x["routine"].get<std::string>());
    EXPECT_EQ(x["cases"], 40) << x["routine"];
  }
  EXPECT_TRUE(names.count("sphere/example_c.textbook/f64"));
  EXPECT_TRUE(names.count("sphere/textbook/f64"));
  std::ifstream md(fs::path(out) / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("## file:" + cases + "#"), std::string::npos);  // named by the path given
}

// --budget: each generator stops at its share of the time; a generator cut
// short is an incomplete campaign, not a failed audit.
TEST(Audit, ABudgetSharesTheTimeAmongTheGenerators) {
  TempDir d;
  const std::string out = d / "audit";
  const Result r = sh("audit --plugin " + plugin("plugin_example_c") + " --routines 'sphere/example_c.textbook/*' --out " +
                      out + " --count 10000000 --budget 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(fs::path(out) / "sphere-grazing.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["complete"], false);
  EXPECT_LT(s["routines"][0]["cases"].get<std::uint64_t>(), 10000000u);
  EXPECT_GT(s["routines"][0]["cases"].get<std::uint64_t>(), 0u);
}

// The report sets a user's plugin apart from the library adapters graze
// ships: the example plugin's routines are "Your routines", not "Libraries".
TEST(Audit, TheReportListsTheUsersPluginAsYourRoutines) {
  TempDir d;
  const std::string out = d / "audit";
  ASSERT_EQ(sh("audit --plugin " + plugin("plugin_example_c") + " --out " + out + " --count 100 --quiet").status, 0);
  std::ifstream in(fs::path(out) / "report.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto yours = md.find("## Your routines");
  ASSERT_NE(yours, std::string::npos);
  EXPECT_EQ(md.find("## Libraries"), std::string::npos);
  EXPECT_NE(md.find("sphere/example_c.textbook/f64", yours), std::string::npos);
}

// The transformed generators of the plugin's ray families run its routines
// under every strategy, beside the built-ins': none is left with "no valid
// case", and the report ranks them.
TEST(Audit, RunsThePluginsRoutinesOnTheTransformedGeneratorsToo) {
  TempDir d;
  const std::string out = d / "audit";
  const Result r = sh("audit --plugin " + plugin("plugin_example_c") + " --out " + out + " --count 200");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("no valid case"), std::string::npos) << r.err;
  for (const char* f : {"sphere-far-translate.json", "mesh-seams-chain.json"}) {
    std::ifstream in(fs::path(out) / f);
    ASSERT_TRUE(in) << f;
    const auto s = nlohmann::json::parse(in);
    std::set<std::string> judged;
    for (const auto& x : s["routines"])
      if (x["strict"].get<int>() > 0) judged.insert(x["routine"].get<std::string>());
    const std::string mine = std::string(f).rfind("sphere", 0) == 0 ? "sphere/example_c.textbook" : "mesh/example_c.mt";
    for (const char* st : {"", "@model-inverse", "@model-normalized", "@model-normalized-bug"})
      EXPECT_TRUE(judged.count(mine + st + "/f64")) << f << " " << st;
  }
}

// ---------------------------------------------------------------- workers in other languages

const std::string worker_dir = GRAZE_WORKER_TEST_DIR;

// A worker in another language (docs/protocol.md) whose textbook routine
// gives the built-in textbook's figures, and whose faulty routines are
// blamed for exactly the cases they fail on: a signal, an exit, a hang past
// the case timeout, garbage on the answer channel, an exception. `file` is
// the worker (tests/workers/), `name` the name it gives itself.
void expect_textbook_figures(const std::string& file, const std::string& name) {
  TempDir d;
  const auto s = run_json("--plugin " + worker_dir + "/" + file + " --routines 'sphere/" + name +
                              ".textbook/f64,sphere/textbook/f64' --generator sphere/uniform --count 3000 --seed 4",
                          d);
  ASSERT_EQ(s["routines"].size(), 2u);
  const auto& a = s["routines"][0];
  const auto& b = s["routines"][1];
  for (const char* k : {"strict", "boundary", "misclassified", "false_hit", "false_miss", "wrong_root", "crashes"})
    EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_EQ(a["bits"], b["bits"]);
}
// The polyhedron family through a worker: the lecture's clipping written in
// the worker's language gives the built-in polyhedron/lecture's figures.
void expect_lecture_figures(const std::string& file, const std::string& name) {
  TempDir d;
  const auto s = run_json("--plugin " + worker_dir + "/" + file + " --routines 'polyhedron/" + name +
                              ".lecture/f64,polyhedron/lecture/f64' --generator polyhedron/uniform --count 2000 --seed 4",
                          d);
  ASSERT_EQ(s["routines"].size(), 2u);
  const auto& a = s["routines"][0];
  const auto& b = s["routines"][1];
  for (const char* k : {"strict", "boundary", "misclassified", "false_hit", "false_miss", "crashes"}) EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_EQ(a["bits"], b["bits"]);
  EXPECT_GT(a["strict"].get<std::uint64_t>(), 1000u);
}
// The point-in-polygon family through a worker: Sunday's winding number
// written in the worker's language gives the built-in point-in-polygon/winding's
// figures on rings with holes and on points at edges and vertices; and a
// three-valued routine's BOUNDARY answer reaches graze (every case judged).
// On the coastline (one ring of 196 608 vertices) the cases after a
// request's first are sent as their point alone (the ring is the previous
// record's): the worker must read each case's own point.
void expect_winding_figures(const std::string& file, const std::string& name) {
  for (const auto& [g, count] : {std::pair{"holes", 2000}, {"edges", 2000}, {"coastline", 60}}) {
    TempDir d;
    const auto s = run_json("--plugin " + worker_dir + "/" + file + " --routines 'point-in-polygon/" + name +
                                ".winding/f64,point-in-polygon/winding/f64' --generator point-in-polygon/" + g +
                                " --count " + std::to_string(count) + " --seed 4",
                            d);
    ASSERT_EQ(s["routines"].size(), 2u);
    const auto& a = s["routines"][0];
    const auto& b = s["routines"][1];
    for (const char* k : {"strict", "boundary", "misclassified", "false_hit", "false_miss", "crashes"}) EXPECT_EQ(a[k], b[k]) << g << " " << k;
    EXPECT_GT(a["strict"].get<std::uint64_t>(), static_cast<std::uint64_t>(count / 4)) << g;
  }
}
void expect_boundary_answer(const std::string& file, const std::string& name) {
  const Result out = sh("replay --json --plugin " + worker_dir + "/" + file + " --routines 'point-in-polygon/" + name +
                        R"(.winding-vertices/f64' '{"kind":"point-in-polygon","point":[4,0],"polygon":[[0,0],[4,0],[4,4],[0,4]]}')");
  ASSERT_EQ(out.status, 0) << out.err;
  const auto r = nlohmann::json::parse(out.out);
  ASSERT_EQ(r["routines"].size(), 1u) << r.dump();
  EXPECT_EQ(r["routines"][0]["answer"], "boundary");
  EXPECT_EQ(r["routines"][0]["outcome"], "ok");
}
void expect_culprits(const std::string& file, const std::string& name, const Culprit& c) {
  TempDir d;
  const std::uint64_t n = 3000;
  const auto expected = picked(n, 1000, 7);
  ASSERT_GE(expected.size(), 2u);
  const auto s = run_json("--plugin " + worker_dir + "/" + file + " --case-timeout 0.5 --routines 'sphere/" + name +
                              "." + c.routine + "/f64' --generator sphere/uniform --count 3000 --seed 4 --chunk 1500 --db " +
                              d / "c.db",
                          d);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["cases"], n);
  EXPECT_EQ(findings_of(d / "c.db", c.reason), expected);
  EXPECT_EQ(r["strict"].get<std::uint64_t>() + r["boundary"].get<std::uint64_t>(), n - expected.size());
}
bool have_node() { return std::system("node --version >/dev/null 2>&1") == 0; }

// Python (workers/python/graze_worker.py).
TEST(PythonWorker, ATextbookRoutineGivesTheBuiltInsFigures) { expect_textbook_figures("faulty.py", "faultypy"); }
class PythonCulprits : public ::testing::TestWithParam<Culprit> {};
TEST(PythonWorker, APolyhedronRoutineGivesTheBuiltInsFigures) { expect_lecture_figures("faulty.py", "faultypy"); }
TEST_P(PythonCulprits, AreExactlyTheCasesThatFail) { expect_culprits("faulty.py", "faultypy", GetParam()); }
TEST(PythonWorker, APointInPolygonRoutineGivesTheBuiltInsFigures) { expect_winding_figures("faulty.py", "faultypy"); }
TEST(PythonWorker, ABoundaryAnswerReachesGraze) { expect_boundary_answer("faulty.py", "faultypy"); }
INSTANTIATE_TEST_SUITE_P(PluginIsolation, PythonCulprits,
                         ::testing::Values(Culprit{"segfaults", "crash:SIGSEGV"}, Culprit{"exits", "crash:exit 3"},
                                           Culprit{"hangs", "timeout"}, Culprit{"garbles", "crash:garbled answer"},
                                           Culprit{"raises", "crash:exception ValueError"}),
                         [](const auto& info) { return std::string(info.param.routine); });

// JavaScript (workers/js/graze-worker.mjs, Node).
TEST(JsWorker, ATextbookRoutineGivesTheBuiltInsFigures) {
  if (!have_node()) GTEST_SKIP() << "no node";
  expect_textbook_figures("faulty.mjs", "faultyjs");
}
TEST(JsWorker, APolyhedronRoutineGivesTheBuiltInsFigures) {
  if (!have_node()) GTEST_SKIP() << "no node";
  expect_lecture_figures("faulty.mjs", "faultyjs");
}
TEST(JsWorker, APointInPolygonRoutineGivesTheBuiltInsFigures) {
  if (!have_node()) GTEST_SKIP() << "no node";
  expect_winding_figures("faulty.mjs", "faultyjs");
}
TEST(JsWorker, ABoundaryAnswerReachesGraze) {
  if (!have_node()) GTEST_SKIP() << "no node";
  expect_boundary_answer("faulty.mjs", "faultyjs");
}
class JsCulprits : public ::testing::TestWithParam<Culprit> {};
TEST_P(JsCulprits, AreExactlyTheCasesThatFail) {
  if (!have_node()) GTEST_SKIP() << "no node";
  expect_culprits("faulty.mjs", "faultyjs", GetParam());
}
INSTANTIATE_TEST_SUITE_P(PluginIsolation, JsCulprits,
                         ::testing::Values(Culprit{"segfaults", "crash:SIGSEGV"}, Culprit{"exits", "crash:exit 3"},
                                           Culprit{"hangs", "timeout"}, Culprit{"garbles", "crash:garbled answer"},
                                           Culprit{"throws", "crash:exception RangeError"}),
                         [](const auto& info) { return std::string(info.param.routine); });

// ---------------------------------------------------------------- boxes through the ABI

// A box routine in C (contracts.c's slab: box/slab-naive's operations in the
// same order) gives the built-in's figures on every box generator, bit for
// bit; as a first-surface ray cast it is judged on the first surface point
// and gives the same verdict counts.
TEST(Plugins, ABoxRoutineThroughTheAbiGivesTheBuiltInSlabsFigures) {
  for (const char* gen : {"box/uniform", "box/edges", "box/axis-parallel", "box/origin-on", "box/flat"}) {
    TempDir d;
    const auto s = run_json("--plugin " + plugin("plugin_contracts") +
                                " --routines 'box/contracts.slab/f64,box/slab-naive/f64' --generator " + gen +
                                " --count 3000 --seed 3",
                            d);
    ASSERT_EQ(s["routines"].size(), 2u) << gen;
    const auto& a = s["routines"][0];
    const auto& b = s["routines"][1];
    for (const char* k : {"strict", "boundary", "misclassified", "false_hit", "false_miss", "wrong_root", "crashes"})
      EXPECT_EQ(a[k], b[k]) << gen << " " << k;
    EXPECT_EQ(a["bits"], b["bits"]) << gen;
  }
}
// Head on (t = 1/2), from inside (the exit, t = 1/8) and a miss, each t exact
// in binary: a first-surface box routine answers them all without error.
std::string first_surface_box_cases(TempDir& d) {
  const std::string f = d / "c.jsonl";
  std::ofstream(f) << R"({"kind":"box","ray":{"o":[-1,0.5,0.5],"d":[2,0,0]},"min":[0,0,0],"max":[1,1,1]})" "\n"
                      R"({"kind":"box","ray":{"o":[0.5,0.5,0.5],"d":[0,0,4]},"min":[0,0,0],"max":[1,1,1]})" "\n"
                      R"({"kind":"box","ray":{"o":[2,2,2],"d":[1,0,0]},"min":[0,0,0],"max":[1,1,1]})" "\n";
  return f;
}
TEST(Plugins, AFirstSurfaceBoxRoutineIsJudgedOnTheFirstSurfacePoint) {
  TempDir d;
  const std::string f = first_surface_box_cases(d);
  const auto s = run_json("--plugin " + plugin("plugin_contracts") + " --routines 'box/contracts.slab-first/f64' --cases " + f, d);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["strict"], 3);         // head on (t = 1/2), from inside (the exit, t = 1/8), a miss
  EXPECT_EQ(r["misclassified"], 0);
  EXPECT_EQ(r["bits"]["max"], 0.0);  // both t exact in binary
}

// ---------------------------------------------------------------- numpy batches

// The Python that has numpy: GRAZE_PYTHON if it is set, else Debian's
// /usr/bin/python3 (bootstrap installs python3-numpy for it), else python3.
std::string numpy_python() {
  for (std::string p : {std::string(std::getenv("GRAZE_PYTHON") ? std::getenv("GRAZE_PYTHON") : ""),
                        std::string("/usr/bin/python3"), std::string("python3")})
    if (!p.empty() && std::system((p + " -c 'import numpy' >/dev/null 2>&1").c_str()) == 0) return p;
  return {};
}
struct WithPython {
  explicit WithPython(const std::string& p) { setenv("GRAZE_PYTHON", p.c_str(), 1); }
  ~WithPython() { unsetenv("GRAZE_PYTHON"); }
};
TEST(NumpyWorker, ABatchTextbookGivesTheBuiltInsFiguresBitForBit) {
  const std::string py = numpy_python();
  if (py.empty()) GTEST_SKIP() << "no python3 with numpy (apt-get install python3-numpy)";
  WithPython with(py);
  expect_textbook_figures("numpy_sphere.py", "numpy");
}
TEST(NumpyWorker, ABatchsExceptionIsAFindingOnExactlyItsCases) {
  const std::string py = numpy_python();
  if (py.empty()) GTEST_SKIP() << "no python3 with numpy (apt-get install python3-numpy)";
  WithPython with(py);
  expect_culprits("numpy_sphere.py", "numpy", Culprit{"raises", "crash:exception ValueError"});
}
TEST(NumpyWorker, ABoxBatchAnswersTheFirstSurfacePoint) {
  const std::string py = numpy_python();
  if (py.empty()) GTEST_SKIP() << "no python3 with numpy (apt-get install python3-numpy)";
  WithPython with(py);
  TempDir d;
  const std::string f = first_surface_box_cases(d);
  const auto s = run_json("--plugin " + worker_dir + "/numpy_sphere.py --routines 'box/numpy.slab/f64' --cases " + f, d);
  const auto& r = s["routines"][0];
  EXPECT_EQ(r["strict"], 3);
  EXPECT_EQ(r["misclassified"], 0);
  EXPECT_EQ(r["bits"]["max"], 0.0);
}

// ---------------------------------------------------------------- the routine's cost

// A plugin routine's cost is timed inside its worker, over its calls: a
// routine that spins 20 µs a call costs at least that (less the clock's own
// cost, which is far less), in each kind of worker. (No upper bound: these
// machines are shared; the figures are on the performance page.)
void expect_timed_above(const std::string& plugin_file, const std::string& routine, double at_least_ns) {
  TempDir d;
  const auto s = run_json("--plugin " + plugin_file + " --routines '" + routine +
                              "' --generator sphere/uniform --count 400 --chunk 100 --threads 1",
                          d);
  ASSERT_TRUE(s.contains("timing")) << s.dump();
  const auto& t = s["timing"]["routines"][routine];
  EXPECT_EQ(t["chunks"], 4);
  EXPECT_GE(t["ns_per_case"].get<double>(), at_least_ns);
}
TEST(PluginCost, TheCWorkerTimesEachCall) { expect_timed_above(plugin("plugin_faulty"), "sphere/faulty.slow/f64", 19000); }
TEST(PluginCost, APythonWorkerTimesEachCall) {
  expect_timed_above(worker_dir + "/faulty.py", "sphere/faultypy.slow/f64", 19000);
}
TEST(PluginCost, AJsWorkerTimesEachCall) {
  if (!have_node()) GTEST_SKIP() << "no node";
  expect_timed_above(worker_dir + "/faulty.mjs", "sphere/faultyjs.slow/f64", 19000);
}
// A version 1.0 worker (no time in its end records) is judged as any other
// and has no cost figure: nothing is made up for it.
TEST(PluginCost, AVersion10WorkerIsJudgedAndHasNoCostFigure) {
  TempDir d;
  const auto s = run_json("--plugin " + worker_dir +
                              "/version10.py --routines 'sphere/version10.textbook/f64,sphere/textbook/f64' "
                              "--generator sphere/uniform --count 3000 --seed 4",
                          d);
  ASSERT_EQ(s["routines"].size(), 2u);
  for (const char* k : {"strict", "boundary", "misclassified", "false_hit", "false_miss", "wrong_root", "crashes"})
    EXPECT_EQ(s["routines"][0][k], s["routines"][1][k]) << k;
  EXPECT_EQ(s["routines"][0]["bits"], s["routines"][1]["bits"]);
  EXPECT_FALSE(s["timing"]["routines"].contains("sphere/version10.textbook/f64"));
  EXPECT_TRUE(s["timing"]["routines"].contains("sphere/textbook/f64"));
}

}  // namespace

namespace {

// --plugin takes one path an occurrence: a case given after it is the
// case, not a second plugin (it was read as one, and the command then said
// no case was given).
TEST(PluginArgs, ACaseAfterAPluginIsTheCaseNotASecondPlugin) {
  const auto r = graze::test::graze_command(
      "replay --plugin " + std::string(GRAZE_PLUGIN_DIR) +
      R"(/plugin_faulty.so '{"kind":"sphere","ray":{"o":[0,0,-5],"d":[0,0,1]},"center":[0,0,0],"radius":1}')");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sphere/faulty.crashy/f64"), std::string::npos) << r.out;
}

// A mesh file's cases go to a worker as one whole record and then their rays
// alone, keyed by the file (Family::plugin_body_key), without encoding or
// comparing the mesh again, and the worker's routine is not given the mesh
// to compare either (PluginCase::same_body): its figures are those of the
// same routine run in graze's process, where every case is encoded whole.
TEST(PluginMesh, AFilesRaysAloneGiveTheFiguresOfWholeCases) {
  TempDir d;
  std::vector<std::array<double, 3>> vs;
  std::vector<std::array<long long, 3>> ts;
  gen::geom::sphere_mesh(2, 1.0, {0.5, 0.25, -0.125}, vs, ts);  // 66 vertices: sent ray-only
  std::ofstream(d / "sphere.off") << test::off_text(vs, ts);
  const std::string args = "--plugin " + plugin("plugin_contracts") + " --routines 'mesh/contracts.all-hits/f64' " +
                           "--generator mesh/file:" + (d / "sphere.off") + " --count 600 --seed 3";
  const auto worker = run_json(args, d);
  const auto in_process = run_json(args + " --in-process", d);
  ASSERT_EQ(worker["routines"].size(), 1u);
  EXPECT_EQ(worker["routines"], in_process["routines"]);
  EXPECT_GT(worker["routines"][0]["strict"].get<long long>(), 300);  // judged, not skipped
}

}  // namespace
