// cli/cmd_cases.cpp — graze cases: a generator's cases as JSON Lines (for classify, run --cases, replay)
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <limits>

#include "gen/generators.hpp"
#include "src/case.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

// graze cases: a generator's cases as JSON Lines (what `classify`, `run
// --cases` and `replay` read), the same as a campaign makes them.
int cmd_cases(const std::string& name, std::uint64_t count, std::uint64_t start, std::uint64_t seed) {
  const auto* g = gen::find_generator(name);
  if (!g) {
    std::cerr << "graze cases: " << gen::generator_error() << '\n';
    return kUsage;
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    if (start > std::numeric_limits<std::uint64_t>::max() - i) break;
    std::cout << dump_json(to_json(gen::generate(*g, seed, start + i))) << '\n';
    if (!std::cout) break;
  }
  return kOk;
}

class Cases : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* casesc = app.add_subcommand("cases", "a generator's cases as JSON Lines (for classify, run --cases, replay)");
    casesc->add_option("generator", cases_generator, "a generator name (see 'graze list')")->required();
    casesc->add_option("--count", cases_count, "how many (default 10)")->check(CLI::Range(std::uint64_t{0}, std::uint64_t{100'000'000}));
    casesc->add_option("--start", cases_start, "the first case's index (default 0)");
    casesc->add_option("--seed", cases_seed, "the seed (default 1)");
    return casesc;
  }
  int run() override {
    return cmd_cases(cases_generator, cases_count, cases_start, cases_seed);
  }

 private:
  std::string cases_generator;
  std::uint64_t cases_count = 10, cases_start = 0, cases_seed = 1;
};

}  // namespace

std::unique_ptr<Command> cases_command() { return std::make_unique<Cases>(); }

}  // namespace graze::cli
