// cli/cmd_diff.cpp — graze diff: two run summaries compared; with --fail-if, exit 1 when a condition holds (a CI gate)
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

#include "campaign/diff.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

int cmd_diff(const std::string& old_file, const std::string& new_file, const std::string& fail_if) {
  json s[2];
  const std::string files[2] = {old_file, new_file};
  for (int i = 0; i < 2; ++i) {
    std::string error;
    if (!read_run_summary(files[i], s[i], error)) {
      std::cerr << "graze diff: " << error << '\n';
      return kUsage;
    }
  }
  std::vector<Condition> conds;
  try {
    conds = parse_conditions(fail_if);
  } catch (const std::exception& e) {
    std::cerr << "graze diff: --fail-if: " << e.what() << '\n';
    return kUsage;
  }
  const auto r = diff(s[0], s[1], conds, std::cout);
  for (const auto& e : r.errors) std::cerr << "graze diff: " << e << '\n';
  if (!r.errors.empty()) return kUsage;
  for (const auto& v : r.violations) std::cout << "FAIL " << v << '\n';
  return r.violations.empty() ? kOk : kSomeErrors;
}

class Diff : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* diffc = app.add_subcommand("diff", "compare two run summaries; with --fail-if, exit 1 when a condition "
                                             "holds (a CI gate)");
    diffc->add_option("old", diff_old, "the earlier summary (graze run --json)")->required();
    diffc->add_option("new", diff_new, "the later summary")->required();
    diffc->add_option("--fail-if", diff_fail_if,
                      "comma-separated conditions, e.g. 'misclassified>0,bits.p99>+2' (+/- values: new − old); the "
                      "names are a routine's numbers in the summary, as graze run --fail-if lists them");
    return diffc;
  }
  int run() override {
    return cmd_diff(diff_old, diff_new, diff_fail_if);
  }

 private:
  std::string diff_old, diff_new, diff_fail_if;
};

}  // namespace

std::unique_ptr<Command> diff_command() { return std::make_unique<Diff>(); }

}  // namespace graze::cli
