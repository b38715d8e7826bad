// cli/cmd_run.cpp — graze run: routines beside the exact oracle on generated or given cases
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "campaign/diff.hpp"
#include "campaign/runner.hpp"
#include "campaign/shard.hpp"
#include "campaign/store.hpp"
#include "gen/generators.hpp"
#include "src/evaluate.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

class Run : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* run = app.add_subcommand("run", "routines beside the exact oracle on generated or given cases");
    run->add_option("--routines", ra.routines, "comma-separated names or glob patterns (default: all)");
    run->add_option("--generator", ra.generator, "a generator name (see 'graze list')");
    run->add_option("--cases", ra.cases, "a JSON Lines file of cases instead of a generator");
    run->add_option("--count", ra.count, "number of generated cases (e.g. 1e6)");
    run->add_option("--seed", ra.seed, "generator seed")->check(unsigned_64());
    run->add_option("--json", ra.json_out, "write the JSON summary here");
    run->add_option("--threads", ra.threads, "worker threads (default: all cores; at most 256)")->check(CLI::Range(1u, 256u));
    run->add_flag("--quiet", ra.quiet, "no table on standard output");
    add_oracle_option(run, ra.oracle);
    run->add_option("--db", ra.db, "commit figures and findings to this campaign file (SQLite) chunk by chunk");
    run->add_flag("--resume", ra.resume, "continue the campaign in --db, skipping its committed chunks");
    run->add_option("--shard", ra.shard,
                    "i/N: only the cases whose index is i mod N (shards merge into one run); auto: i and N from a Slurm "
                    "job array or a Kubernetes Indexed Job");
    run->add_option("--shards", ra.shards, "N, the shard count for --shard auto where the scheduler does not say it")
        ->check(CLI::Range(1u, 1000000u));
    run->add_option("--time-budget", ra.time_budget, "seconds; stop taking new chunks after it (resumable)")
        ->check(finite_in(0, 1e9, false));
    run->add_option("--case-budget", ra.case_budget,
                    "seconds the exact oracle may take on one case before it is given up as undecided within the "
                    "budget (counted as over_budget, a finding; never guessed); default 120")
        ->check(finite_in(0.001, 1e6, false));
    run->add_option("--finding-bits", ra.finding_bits, "an error of at least this many bits is a finding (default 20)")
        ->check(finite_in(0, 128, true));
    run->add_option("--chunk", ra.chunk, "cases per committed chunk (default 5000; 1 to 10^7)")
        ->check(unsigned_64())
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}));
    run->add_option("--fail-if", ra.fail_if, "exit 1 when a condition holds for a routine of this run, e.g. "
                                             "'crashes>0,misclassified>0' (graze diff's language). Names: a routine's "
                                             "numbers in the summary, dotted: misclassified, false_hit, false_miss, "
                                             "wrong_root, strict, crashes, timeouts, bad_returns, fpenv, nan_answers, over_budget, "
                                             "outside_contract, bits.mean, bits.p99, bits.max, misclassified_rate.rate, "
                                             "and a family's figures (meshes: cracks, crack_rate.rate, double_hits, "
                                             "double_reports; spawned rays: leaks, leak_rate.rate, self_hits); "
                                             "docs/reference.md lists every one");
    run->add_option("--baseline", ra.baseline,
                    "an earlier run summary (--json) that --fail-if compares with: +/- values are new − old, and a "
                    "routine it lacks is new (its relative conditions skipped), as graze diff does");
    plugins_.add_to(run);
    return run;
  }
  int run() override {
    return plugins_.load("run") ? run_campaign(ra) : kUsage;
  }

 private:
  RunArgs ra;
  PluginArgs plugins_;
};

}  // namespace

int run_campaign(const RunArgs& a) {
  RunOptions opt;
  // A gate on this run's own figures (graze diff's language; relative
  // values compare against 0): checked before any case runs.
  std::vector<Condition> gate;
  try {
    if (!a.fail_if.empty()) gate = parse_conditions(a.fail_if);
  } catch (const std::exception& e) {
    std::cerr << "graze run: --fail-if: " << e.what() << '\n';
    return kUsage;
  }
  json baseline = {{"schema", "graze.run/1"}, {"routines", json::array()}};
  if (!a.baseline.empty()) {
    std::string error;
    if (gate.empty()) {
      std::cerr << "graze run: --baseline needs --fail-if (the conditions to compare by)\n";
      return kUsage;
    }
    if (!read_run_summary(a.baseline, baseline, error)) {
      std::cerr << "graze run: --baseline: " << error << '\n';
      return kUsage;
    }
  }
  try {
    opt.routines = select_routines(a.routines);
  } catch (const std::exception& e) {
    std::cerr << "graze run: " << e.what() << '\n';
    return kUsage;
  }
  if (a.generator.empty() == a.cases.empty()) {
    std::cerr << "graze run: give exactly one of --generator NAME and --cases FILE\n";
    return kUsage;
  }
  bool input_errors = false;
  if (!a.generator.empty()) {
    opt.generator = gen::find_generator(a.generator);
    if (!opt.generator) {
      std::cerr << "graze run: " << gen::generator_error() << '\n';
      return kUsage;
    }
    double n = 0;
    try {
      std::size_t used = 0;
      n = std::stod(a.count, &used);
      if (used != a.count.size() || !(n >= 1) || n > 1e12 || n != std::floor(n)) throw std::invalid_argument("");
    } catch (...) {
      std::cerr << "graze run: --count must be a whole number from 1 to 10^12 (e.g. 10000 or 1e6), got '" << a.count
                << "'\n";
      return kUsage;
    }
    opt.count = static_cast<std::uint64_t>(n);
  } else {
    opt.cases_source = a.cases;
    const bool opened = each_case_line(
        a.cases,
        [&](long, const Case& c) {
          opt.cases.push_back(c);
          return true;
        },
        [&](long, const ParsedLine& p) {
          std::cerr << a.cases << ": " << p.error << '\n';
          input_errors = true;
          return true;
        });
    if (!opened) {
      std::cerr << "graze run: cannot open '" << a.cases << "'\n";
      return kUsage;
    }
  }
  opt.seed = a.seed;
  opt.method = method_of(a.oracle);
  opt.routine_patterns = a.routines;
  opt.db = a.db;
  opt.resume = a.resume;
  opt.time_budget = a.time_budget;
  set_case_budget(a.case_budget);
  opt.finding_bits = a.finding_bits;
  opt.chunk = std::max<std::uint64_t>(1, a.chunk);
  opt.progress = isatty(2) != 0;
  if (!a.shard.empty()) {
    try {
      const auto c = choose_shard(a.shard, a.shards ? std::optional<unsigned>(a.shards) : std::nullopt,
                                         [](const char* name) -> const char* { return std::getenv(name); });
      opt.shard = c.index;
      opt.shards = c.count;
      if (a.shard == "auto")
        std::cerr << "graze run: shard " << c.index << "/" << c.count << " (from the " << c.source << ")\n";
    } catch (const std::invalid_argument& e) {
      std::cerr << "graze run: " << e.what() << '\n';
      return kUsage;
    }
  } else if (a.shards) {
    std::cerr << "graze run: --shards needs --shard auto (or give --shard i/N)\n";
    return kUsage;
  }
  if (opt.shards > 1 && !opt.generator) {
    std::cerr << "graze run: --shard needs --generator\n";
    return kUsage;
  }
  if (opt.resume && !opt.generator && opt.db.empty()) {
    std::cerr << "graze run: --resume needs --db\n";
    return kUsage;
  }
  opt.threads = a.threads ? a.threads : std::max(1u, std::thread::hardware_concurrency());
  OutputFile json_file(a.json_out);
  if (!json_file.opened()) {
    std::cerr << "graze run: cannot write '" << a.json_out << "' (" << std::strerror(errno) << ")\n";
    return kUsage;
  }
  json summary;
  try {
    std::ostringstream unheard;  // an audit's --quiet: its own lines say what runs
    summary = run(opt, a.silent ? static_cast<std::ostream&>(unheard) : std::cerr);
  } catch (const StoreError& e) {
    std::cerr << "graze run: " << e.what() << '\n';
    return kUsage;
  }
  if (const std::string e = json_file.write_and_close(dump_json(summary, 1) + "\n"); !e.empty()) {
    std::cerr << "graze run: " << e << '\n';
    return kUsage;
  }
  if (!a.quiet) print_table(summary, std::cout);
  if (!gate.empty()) {
    std::ostringstream ignored;
    const auto r = diff(baseline, summary, gate, ignored);
    for (const auto& e : r.errors) std::cerr << "graze run: " << e << '\n';
    if (!r.errors.empty()) return kUsage;
    for (const auto& v : r.violations) std::cout << "FAIL " << v << '\n';
    if (!r.violations.empty()) return kSomeErrors;
  }
  return input_errors ? kSomeErrors : kOk;
}

std::unique_ptr<Command> run_command() { return std::make_unique<Run>(); }

}  // namespace graze::cli
