// cli/cmd_replay.cpp — graze replay: one case: every routine's answer beside the exact one, and the intermediate quantities in each type
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

#include "campaign/replay.hpp"
#include "campaign/store.hpp"
#include "src/case.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

int cmd_replay(const std::string& arg, long line_no, const std::string& routines, bool as_json,
               const std::string& db) {
  Case c;
  std::string error;
  if (!db.empty()) {  // arg is a finding's id in the campaign file
    try {
      Store store(db, false);
      auto f = store.finding(arg);
      if (!f) {
        std::cerr << "graze replay: no finding '" << arg << "' in " << db << '\n';
        return kSomeErrors;
      }
      auto p = parse_case_json(f->case_json);
      if (!p.c) {
        std::cerr << "graze replay: " << p.error << '\n';
        return kSomeErrors;
      }
      c = *p.c;
    } catch (const StoreError& e) {
      std::cerr << "graze replay: " << e.what() << '\n';
      return kUsage;
    }
  } else if (!read_case_arg(arg, line_no, c, error)) {
    std::cerr << "graze replay: " << error << '\n';
    return kSomeErrors;
  }
  std::vector<const Routine*> rs;
  try {
    rs = select_routines(routines);
  } catch (const std::exception& e) {
    std::cerr << "graze replay: " << e.what() << '\n';
    return kUsage;
  }
  const json r = replay(c, rs);
  if (as_json) std::cout << dump_json(r, 1) << '\n';
  else print_replay(r, std::cout);
  return kOk;
}

class Replay : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* replay = app.add_subcommand("replay", "one case: every routine's answer beside the exact one, and the "
                                                "intermediate quantities in each type");
    replay->add_option("case", replay_case, "a case as JSON, a JSON Lines file (its first case, or --line), a generated "
                                           "case's id (GENERATOR:SEED:INDEX, as campaigns name them), or with "
                                            "--db a finding's id")
        ->required();
    replay->add_option("--db", replay_db, "the campaign file whose finding `case` names");
    replay->add_option("--line", replay_line, "the line of the file to replay");
    replay->add_option("--routines", replay_routines, "routines to show (default: all of the case's family)");
    replay->add_flag("--json", replay_json, "JSON instead of the tables");
    plugins_.add_to(replay);
    return replay;
  }
  int run() override {
    return !plugins_.load("replay") ? kUsage : cmd_replay(replay_case, replay_line, replay_routines, replay_json, replay_db);
  }

 private:
  std::string replay_case, replay_routines = "*";
  long replay_line = 0;
  bool replay_json = false;
  std::string replay_db;
  PluginArgs plugins_;
};

}  // namespace

std::unique_ptr<Command> replay_command() { return std::make_unique<Replay>(); }

}  // namespace graze::cli
