// cli/cmd_shrink.cpp — graze shrink: a failing case reduced to a simpler one that fails the same way; with --db, every failure mode's example in a store
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "campaign/reproducers.hpp"
#include "campaign/store.hpp"
#include "gen/search.hpp"
#include "src/case.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

int cmd_shrink(const std::string& routine, const std::string& arg, long line_no, double min_bits) {
  const Routine* r = find_routine(routine);
  if (!r) {
    std::cerr << "graze shrink: unknown routine '" << routine << "'\n";
    return kUsage;
  }
  Case c;
  std::string error;
  if (!read_case_arg(arg, line_no, c, error)) {
    std::cerr << "graze shrink: " << error << '\n';
    return kSomeErrors;
  }
  const auto s = gen::shrink(c, *r, min_bits);
  if (!s.failed_initially) {
    std::cerr << "graze shrink: the case does not fail for " << routine << " (nothing to shrink)\n";
    return kSomeErrors;
  }
  std::printf("failure %s; complexity %.0f -> %.0f (%llu evaluations)\n", s.failure.c_str(), s.before, s.after,
              static_cast<unsigned long long>(s.evaluations));
  std::cout << to_json_line(s.shrunk) << '\n';
  return kOk;
}

class Shrink : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* shrinkc = app.add_subcommand("shrink", "reduce a failing case to a simpler one that fails the same way; with "
                                                 "--db, every failure mode's example in a store (for its report)");
    shrinkc->add_option("--routine", shrink_routine, "the routine it fails for");
    shrinkc->add_option("--db", shrink_db, "a campaign store: shrink each failure mode's example into it");
    shrinkc->add_option("case", shrink_case, "a case as JSON, or a JSON Lines file (its first case, or --line)");
    shrinkc->add_option("--line", shrink_line, "the line of the file");
    shrinkc->add_option("--min-bits", shrink_min_bits, "for an error (not a misclassification): keep at least this "
                                                       "many bits of error (default: half of the case's)")
        ->check(finite_in(0, 128, false));
    plugins_.add_to(shrinkc);
    return shrinkc;
  }
  int run() override {
    if (!plugins_.load("shrink")) return kUsage;
    if (!shrink_db.empty()) {
      if (!shrink_routine.empty() || !shrink_case.empty()) {
        std::cerr << "graze shrink: --db shrinks a store's findings; it takes no --routine or case\n";
        return kUsage;
      }
      return shrink_store(shrink_db);
    }
    if (shrink_routine.empty() || shrink_case.empty()) {
      std::cerr << "graze shrink: give --routine and a case, or --db STORE\n";
      return kUsage;
    }
    return cmd_shrink(shrink_routine, shrink_case, shrink_line, shrink_min_bits);
  }

 private:
  std::string shrink_routine, shrink_case;
  long shrink_line = 0;
  double shrink_min_bits = -1;
  std::string shrink_db;
  PluginArgs plugins_;
};

}  // namespace

// graze shrink --db: every failure mode's reproducer the store lacks
// (campaign/reproducers.hpp), written into it for the reports.
int shrink_store(const std::string& db) {
  try {
    std::error_code ec;
    if (!std::filesystem::exists(db, ec)) throw StoreError(db + ": no such store");
    Store store(db, true);  // written: its reproducers
    const auto t = shrink_reproducers(store, std::cerr);
    std::fprintf(stderr,
                 "graze shrink: %zu failure modes in %s: %zu shrunk, %zu kept as found, %zu made before, %zu not "
                 "loaded here (a plugin's routine: give --plugin)\n",
                 t.modes, db.c_str(), t.shrunk, t.as_found, t.kept, t.skipped);
    return kOk;
  } catch (const StoreError& e) {
    std::cerr << "graze shrink: " << e.what() << '\n';
    return kSomeErrors;
  }
}

std::unique_ptr<Command> shrink_command() { return std::make_unique<Shrink>(); }

}  // namespace graze::cli
