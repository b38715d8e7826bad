// cli/main.cpp — the graze command line: the subcommands (cli/cmd_*.cpp)
// registered, the one parsed run, and the errors every command shares.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>
#include <new>
#include <string>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "host/plugin.hpp"
#include "src/reasons.hpp"

namespace graze::cli {

std::vector<std::unique_ptr<Command>> all_commands() {
  std::vector<std::unique_ptr<Command>> v;
  for (auto make : {list_command, classify_command, run_command, audit_command, cases_command, replay_command,
                    render_command, ulpmap_command, search_command, shrink_command, diff_command, merge_command, report_command})
    v.push_back(make());
  return v;
}

}  // namespace graze::cli

int main(int argc, char** argv) {
  using namespace graze::cli;
  // A worker for out-of-process plugin routines (host/plugin.hpp), started by
  // graze itself: graze __worker PLUGIN TIMEOUT_MS PARENT_PID.
  if (argc == 5 && std::string(argv[1]) == "__worker")
    return graze::plugins::worker_main(argv[2], std::atof(argv[3]) / 1000.0, std::atol(argv[4]));
  // A failed allocation is std::bad_alloc, an error graze can name, never an
  // abort: mimalloc, the campaigns' allocator, aborts on a failed `new`
  // unless a new-handler is installed.
  std::set_new_handler([] { throw std::bad_alloc(); });
  CLI::App app{"graze: an exact-arithmetic robustness testbed for ray-intersection code"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "graze 0.1.0");

  auto commands = all_commands();
  std::vector<CLI::App*> subcommands;
  for (auto& c : commands) subcommands.push_back(c->add(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (argc >= 2 && argv[1][0] != '-') {  // "graze bogus": say so, not "A subcommand is required"
      std::string names;
      bool known = false;
      for (const CLI::App* sc : app.get_subcommands([](CLI::App*) { return true; })) {
        known = known || sc->get_name() == argv[1];
        names += (names.empty() ? "" : ", ") + sc->get_name();
      }
      if (!known) {
        std::cerr << "graze: unknown command '" << graze::valid_utf8(argv[1]) << "' (commands: " << names << ")\n";
        return kUsage;
      }
    }
    app.exit(e);
    return kUsage;
  }
  int status = kUsage;
  try {
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (*subcommands[i]) status = commands[i]->run();
  } catch (const std::bad_alloc&) {
    std::cerr << "graze: out of memory (a limit, or an input asking for more than the machine has)\n";
    return kUsage;
  } catch (const std::exception& e) {  // a bug: said, not std::terminate
    std::cerr << "graze: internal error (a bug): " << e.what() << '\n';
    return kUsage;
  }
  // Standard output that could not be written (a full disk, a closed pipe)
  // is an error too: `graze classify > /dev/full` must not exit 0.
  std::cout.flush();
  if (!std::cout.good()) {
    std::cerr << "graze: cannot write to standard output\n";
    return kUsage;
  }
  return status;
}
