// cli/cmd_merge.cpp — graze merge: campaign files (e.g. shards) combined into one
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

#include "campaign/store.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

int cmd_merge(const std::vector<std::string>& inputs, const std::string& into) {
  try {
    Store out(into, true);
    out.merge_from(inputs);  // all or nothing
    std::cout << "graze merge: " << inputs.size() << " campaign files into " << into << ", " << out.runs().size()
              << " runs, " << out.finding_count() << " findings\n";
  } catch (const StoreError& e) {
    std::cerr << "graze merge: " << e.what() << '\n';
    return kUsage;
  }
  return kOk;
}

class Merge : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* merge = app.add_subcommand("merge", "combine campaign files (e.g. shards) into one");
    merge->add_option("inputs", merge_inputs, "campaign files")->required();
    merge->add_option("--into", merge_into, "the combined file (created if absent)")->required();
    return merge;
  }
  int run() override {
    return cmd_merge(merge_inputs, merge_into);
  }

 private:
  std::vector<std::string> merge_inputs;
  std::string merge_into;
};

}  // namespace

std::unique_ptr<Command> merge_command() { return std::make_unique<Merge>(); }

}  // namespace graze::cli
