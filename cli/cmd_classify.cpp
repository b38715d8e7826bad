// cli/cmd_classify.cpp — graze classify: exact verdicts of cases (JSON Lines) as JSON Lines
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>

#include "src/case.hpp"
#include "src/evaluate.hpp"
#include "src/family.hpp"
#include "src/reasons.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

json classify_json(const Case& c, exact::Method method) {
  const ExactAnswer e = oracle(c, exact::kF64 | exact::kNormal, method);
  json j;
  if (!c.id.empty()) j["id"] = c.id;
  if (!e.valid) {
    j["error"] = e.error;
    return j;
  }
  j["kind"] = std::string(c.family->name());
  j["verdict"] = e.verdict;
  c.family->classify(e, j);
  j["cancellation_bits"] = std::isnan(e.cancellation_bits) ? json(nullptr)
                           : std::isinf(e.cancellation_bits) ? json("inf")
                                                             : json(e.cancellation_bits);
  if (e.cancellation_capped) j["cancellation_capped"] = true;  // cancellation_bits is a lower bound
  j["grazing"] = std::isnan(e.grazing) ? json(nullptr) : json(e.grazing);
  return j;
}

int cmd_classify(const std::string& file, exact::Method method) {
  bool errors = false;
  const bool opened = each_case_line(
      file,
      [&](long n, const Case& c) {
        json out;
        try {
          out = classify_json(c, method);
          if (out.contains("error")) {
            out["error"] = "line " + std::to_string(n) + ": " + out["error"].get<std::string>();
            errors = true;
          }
        } catch (const std::exception& e) {
          // The oracle never guesses; if it could not decide, that is a bug.
          out = json::object();
          if (!c.id.empty()) out["id"] = c.id;
          out["error"] = "line " + std::to_string(n) + ": internal error in the exact oracle (a bug): " + e.what();
          errors = true;
        }
        std::cout << dump_json(out) << '\n' << std::flush;  // a line is out before the next is read
        return true;
      },
      [&](long, const ParsedLine& p) {
        json out;
        if (!p.id.empty()) out["id"] = p.id;
        out["error"] = p.error;
        errors = true;
        std::cout << dump_json(out) << '\n' << std::flush;  // a line is out before the next is read
        return true;
      });
  if (!opened) {
    std::cerr << "graze classify: cannot open '" << file << "'\n";
    return kUsage;
  }
  std::cout.flush();
  return errors ? kSomeErrors : kOk;
}

class Classify : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* classify = app.add_subcommand("classify", "exact verdicts of cases (JSON Lines) as JSON Lines");
    classify->add_option("cases", classify_file, "a JSON Lines file of cases, or - for standard input")->required();
    add_oracle_option(classify, classify_oracle);
    return classify;
  }
  int run() override {
    return cmd_classify(classify_file, method_of(classify_oracle));
  }

 private:
  std::string classify_file, classify_oracle = "filtered";
};

}  // namespace

std::unique_ptr<Command> classify_command() { return std::make_unique<Classify>(); }

}  // namespace graze::cli
