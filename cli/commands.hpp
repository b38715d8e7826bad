// cli/commands.hpp — graze's subcommands. Each lives in its own file
// (cli/cmd_NAME.cpp): its options, registered on the command line, and its
// run. `audit` composes run, shrink and report, so those three say their
// runs here too.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace graze::cli {

class Command {
 public:
  virtual ~Command() = default;
  // Adds the subcommand and its options to app; returns it.
  virtual CLI::App* add(CLI::App& app) = 0;
  // Runs it once its options are parsed; an exit status (cli/common.hpp).
  virtual int run() = 0;
};

// In the order `graze --help` lists them.
std::vector<std::unique_ptr<Command>> all_commands();

std::unique_ptr<Command> list_command();
std::unique_ptr<Command> classify_command();
std::unique_ptr<Command> run_command();
std::unique_ptr<Command> audit_command();
std::unique_ptr<Command> cases_command();
std::unique_ptr<Command> replay_command();
std::unique_ptr<Command> render_command();
std::unique_ptr<Command> ulpmap_command();
std::unique_ptr<Command> search_command();
std::unique_ptr<Command> shrink_command();
std::unique_ptr<Command> diff_command();
std::unique_ptr<Command> merge_command();
std::unique_ptr<Command> report_command();

// graze run's options, as audit gives them to each generator's run.
struct RunArgs {
  std::string routines = "*";
  std::string generator;
  std::string cases;
  std::string count = "10000";
  std::uint64_t seed = 1;
  std::string json_out;
  unsigned threads = 0;
  bool quiet = false;
  bool silent = false;  // not even the run's lines on standard error (an audit's --quiet)
  std::string oracle = "filtered";
  std::string db, shard;
  unsigned shards = 0;  // --shards N, for --shard auto under a Kubernetes Indexed Job
  bool resume = false;
  double time_budget = 0, finding_bits = 20;
  double case_budget = 120;
  std::uint64_t chunk = 5000;
  std::string fail_if;
  std::string baseline;  // a run summary --fail-if compares with (relative values: new − old)
};
int run_campaign(const RunArgs& a);

// graze shrink --db STORE.
int shrink_store(const std::string& db);

// graze report's options.
struct ReportArgs {
  std::string db, html, md, json, csv, baseline, renders;
};
int write_report(const ReportArgs& a);

}  // namespace graze::cli
