// cli/cmd_search.cpp — graze search: error-maximising search from a generator's cases, for one routine
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "gen/generators.hpp"
#include "gen/search.hpp"
#include "src/case.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

json scored_json(const gen::Scored& s) {
  json j = {{"score", s.score}, {"case", to_json(s.c)}};
  if (s.outcome.has_error) j["bits"] = s.outcome.err.bits;
  if (s.outcome.misclassified()) j["misclassified"] = true;
  return j;
}

int cmd_search(const std::string& routine, const std::string& generator, std::uint64_t budget, std::uint64_t seed,
               const std::string& objective, bool compare, const std::string& json_out) {
  const Routine* r = find_routine(routine);
  const auto* g = gen::find_generator(generator);
  if (!g && !gen::generator_error().empty() &&
      gen::generator_error().find("unknown generator") == std::string::npos) {
    std::cerr << "graze search: " << gen::generator_error() << '\n';
    return kUsage;
  }
  if (!r || !g || r->family != g->family) {
    std::cerr << "graze search: need one routine and a generator of its family (see 'graze list')\n";
    return kUsage;
  }
  const auto obj = objective == "misclassify" ? gen::Objective::misclassify : gen::Objective::bits;
  const auto s = gen::search(*r, *g, seed, budget, obj);
  json j = {{"routine", routine}, {"generator", generator}, {"seed", seed}, {"budget", budget}, {"objective", objective}};
  j["search"] = scored_json(s.best);
  j["search"]["trace"] = s.trace;
  std::printf("search   (%llu evaluations): best score %.2f%s\n", static_cast<unsigned long long>(s.evaluations),
              s.best.score, s.best.outcome.misclassified() ? " (misclassified)" : "");
  if (compare) {
    const auto b = gen::sample(*r, *g, seed, budget, obj);
    j["sampling"] = scored_json(b.best);
    std::printf("sampling (%llu evaluations): best score %.2f%s\n", static_cast<unsigned long long>(b.evaluations),
                b.best.score, b.best.outcome.misclassified() ? " (misclassified)" : "");
  }
  std::cout << to_json_line(s.best.c) << '\n';
  if (!json_out.empty()) {
    OutputFile f(json_out);
    const std::string e = f.opened() ? f.write_and_close(dump_json(j, 1) + "\n") : "cannot write '" + json_out + "'";
    if (!e.empty()) {
      std::cerr << "graze search: " << e << '\n';
      return kUsage;
    }
  }
  return kOk;
}

class Search : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* search = app.add_subcommand("search", "error-maximising search from a generator's cases (mutations of "
                                                "their inputs), for one routine");
    search->add_option("--routine", search_routine, "one routine, e.g. sphere/textbook/f64")->required();
    search->add_option("--generator", search_generator, "a generator of the routine's family")->required();
    search->add_option("--budget", search_budget, "evaluations (default 2000; 1 to 10^9)")
        ->check(unsigned_64())
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000'000}));
    search->add_option("--seed", search_seed, "seed")->check(unsigned_64());
    search->add_option("--objective", search_objective, "bits (bits of error) or misclassify (closeness to a wrong "
                                                        "verdict)")
        ->check(CLI::IsMember({"bits", "misclassify"}));
    search->add_flag("--compare", search_compare, "also spend the same budget on sampling, and report both");
    search->add_option("--json", search_json, "write the result here");
    plugins_.add_to(search);
    return search;
  }
  int run() override {
    return !plugins_.load("search") ? kUsage : cmd_search(search_routine, search_generator, search_budget, search_seed, search_objective, search_compare, search_json);
  }

 private:
  std::string search_routine, search_generator, search_objective = "bits", search_json;
  std::uint64_t search_budget = 2000, search_seed = 1;
  bool search_compare = false;
  PluginArgs plugins_;
};

}  // namespace

std::unique_ptr<Command> search_command() { return std::make_unique<Search>(); }

}  // namespace graze::cli
