// Input nobody planned for: each class of hostile or careless input, as a
// user would give it, answered with a clear error (exit 2) or handled —
// never a crash, a hang, a silent pass or lost output.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct Result {
  int status = -1;
  std::string out, err;
};

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("graze-hostile-" + std::to_string(::getpid()) + "-" + name);
}

Result sh(const std::string& args) {
  Result r;
  const auto err = temp("stderr");
  const std::string cmd = std::string(GRAZE_BINARY) + " " + args + " 2>" + err.string();
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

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

}  // namespace
