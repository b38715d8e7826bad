// The package other projects build against: cmake --install, then each
// example under examples/ configured, built and tested as an out-of-tree
// project with find_package(graze CONFIG); and its plugin's figures equal
// the built-in routines' it reimplements, to the bit (the ABI carries every
// number exactly, in every type).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <string>

#include "tests/src/test_util.hpp"

namespace {

namespace fs = std::filesystem;

using graze::test::TempDir;

// A command line from its words, each quoted for the shell.
std::string command(std::initializer_list<std::string> words) {
  std::string c;
  for (const auto& w : words) {
    c += " '";
    c += w;
    c += "'";
  }
  return c;
}
int run(const std::string& cmd, const fs::path& log) {
  std::string c = cmd;
  c += " >> ";
  c += command({log.string()});
  c += " 2>&1";
  return std::system(c.c_str());
}
std::string tail(const fs::path& log) {
  std::ifstream in(log);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s.size() > 4000 ? s.substr(s.size() - 4000) : s;
}
nlohmann::json read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Installs graze, then configures, builds and tests the example; returns
// the example's build folder.
fs::path build_example(const TempDir& d, const std::string& example) {
  const fs::path log = d.path / "log.txt", prefix = d.path / "prefix", build = d.path / example;
  const std::string cmake = GRAZE_CMAKE, source = fs::path(GRAZE_SOURCE_DIR) / "examples" / example;
  EXPECT_EQ(run(command({cmake, "--install", GRAZE_BUILD_DIR, "--prefix", prefix.string()}), log), 0) << tail(log);
  EXPECT_EQ(run(command({cmake, "-S", source, "-B", build.string(), "-DCMAKE_BUILD_TYPE=Release",
                         "-DCMAKE_PREFIX_PATH=" + prefix.string()}),
                log),
            0)
      << tail(log);
  EXPECT_EQ(run(command({cmake, "--build", build.string()}), log), 0) << tail(log);
  EXPECT_EQ(run(command({GRAZE_CTEST, "--test-dir", build.string(), "--output-on-failure"}), log), 0) << tail(log);
  return build;
}

// The same figures, but for the names and the worst cases' annotations.
void expect_same_figures(const nlohmann::json& builtin, const nlohmann::json& plugin) {
  ASSERT_EQ(builtin["routines"].size(), plugin["routines"].size());
  for (std::size_t i = 0; i < builtin["routines"].size(); ++i) {
    nlohmann::json a = builtin["routines"][i], b = plugin["routines"][i];
    const std::string name = b["routine"];
    for (auto* j : {&a, &b})
      for (const char* k : {"routine", "variant", "worst"}) j->erase(k);
    EXPECT_EQ(a, b) << name;
  }
}

TEST(Package, TheCExampleBuildsAgainstTheInstalledPackageAndMatchesTheBuiltIns) {
  TempDir d;
  const fs::path build = build_example(d, "c-plugin");
  const fs::path log = d.path / "log.txt", graze = d.path / "prefix/bin/graze";
  ASSERT_EQ(run(command({graze.string(), "run", "--routines", "sphere/textbook/f32,sphere/textbook/f64", "--generator",
                         "sphere/grazing", "--count", "20000", "--seed", "1", "--quiet", "--json",
                         (d.path / "s.json").string()}),
                log),
            0);
  ASSERT_EQ(run(command({graze.string(), "run", "--routines", "mesh/moller-trumbore/f32,mesh/moller-trumbore/f64",
                         "--generator", "mesh/seams", "--count", "3000", "--seed", "1", "--quiet", "--json",
                         (d.path / "m.json").string()}),
                log),
            0);
  expect_same_figures(read(d.path / "s.json"), read(build / "example_c_sphere.json"));
  expect_same_figures(read(d.path / "m.json"), read(build / "example_c_mesh.json"));
  // A mesh routine that cracks: the plugin reports every triangle it hits.
  EXPECT_GT(read(build / "example_c_mesh.json")["routines"][0]["seams"].get<int>(), 100);
}

TEST(Package, TheCppExampleBuildsAgainstTheInstalledPackageAndMatchesTheBuiltIns) {
  TempDir d;
  const fs::path build = build_example(d, "cpp-plugin");
  const fs::path log = d.path / "log.txt", graze = d.path / "prefix/bin/graze";
  ASSERT_EQ(run(command({graze.string(), "run", "--routines", "plane/textbook/*", "--generator", "plane/near-parallel",
                         "--count", "20000", "--seed", "1", "--quiet", "--json", (d.path / "p.json").string()}),
                log),
            0);
  expect_same_figures(read(d.path / "p.json"), read(build / "example_cpp_plane.json"));  // f32, f64 and f80
  // The gate on the project's own cases: a campaign named by its file.
  const auto given = read(build / "example_cpp_given.json");
  EXPECT_EQ(given["routines"][0]["cases"], 12);
  // The gate against a baseline ran, and compared the same figures.
  EXPECT_EQ(read(build / "example_cpp_sphere_gate.json")["routines"][0]["misclassified"],
            read(build / "example_cpp_sphere.json")["routines"][0]["misclassified"]);
}

// The README's third section, end to end, as a newcomer walks it: install
// the package, build the C++ example against it, `graze audit --plugin` it,
// and read the report and the worst findings, whose replay commands work as
// printed.
TEST(Package, TheNewcomersPathInstallBuildAuditAndReplay) {
  TempDir d;
  const fs::path build = build_example(d, "cpp-plugin");
  const fs::path log = d.path / "audit.txt", graze = d.path / "prefix/bin/graze", out = d.path / "audit-mine";
  const fs::path plugin = build / "example_cpp.so";
  ASSERT_TRUE(fs::exists(plugin));
  ASSERT_EQ(run(command({graze.string(), "audit", "--plugin", plugin.string(), "--out", out.string(), "--count", "300",
                         "--quiet"}),
                log),
            0)
      << tail(log);
  for (const char* f : {"report.html", "report.md", "report.json", "campaign.db", "gate.txt", "plane-near-parallel.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream md(out / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("plane/example_cpp.textbook/f64"), std::string::npos);
  // Each "graze replay ..." line the audit printed runs as pasted.
  std::ifstream printed(log);
  std::string line;
  int replays = 0;
  while (std::getline(printed, line)) {
    const auto at = line.find("graze replay");
    if (at == std::string::npos) continue;
    ++replays;
    const std::string cmd = graze.string() + line.substr(at + 5) + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  EXPECT_GE(replays, 1) << tail(log);
}

}  // namespace
