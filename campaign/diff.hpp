// campaign/diff.hpp — graze diff: compare two run summaries, and a CI gate.
//
// --fail-if takes comma-separated conditions on a routine's figures:
//   misclassified>0      absolute, on the new summary
//   bits.p99>+2          relative: new − old > 2 (a leading + or − on the value)
//   cracks>=1, misclassified_rate.rate>0.01, false_miss!=0
// Paths are dotted keys of a routine's object in the summary (docs/reference.md,
// "Contract: metrics"). A condition on a routine missing from OLD, with a
// relative value, compares against 0.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace graze {

struct Condition {
  std::string path;  // "bits.p99"
  std::string op;    // > >= < <= == !=
  double value = 0;
  bool relative = false;
  std::string text;  // as written
};

// Parses "a>1,b.c<=+2"; throws std::invalid_argument naming the bad part.
std::vector<Condition> parse_conditions(const std::string& expr);

struct DiffResult {
  std::vector<std::string> errors;  // a condition whose path no routine has
  std::vector<std::string> violations;  // "sphere/textbook/f64: bits.p99 = 27.3 (was 24.1) violates bits.p99>+2"
};
DiffResult diff(const nlohmann::json& old_summary, const nlohmann::json& new_summary,
                const std::vector<Condition>& conditions, std::ostream& table);

}  // namespace graze
