// campaign/reproducers.hpp — one reproducer per failure mode, made when the
// store is written and kept in it: the reports read them and never compute.
//
// A failure mode is a (family, variant, reason) of the findings (a routine's
// types and generators together); its example is its simplest finding (the
// case with the fewest characters, the first of them in the store's order),
// and its reproducer that case shrunk by graze's shrinker for the failing
// routine (gen/search.hpp). `graze shrink --db` makes them; `graze audit` and
// the flagship audit run it before their report.
#pragma once

#include <compare>
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace graze {

class Store;

struct FailureModeKey {
  std::string family, variant, reason;
  auto operator<=>(const FailureModeKey&) const = default;
};
// The mode of a finding of `routine` ("family/variant/type") for `reason`;
// nullopt for findings that are no failure mode: bits lost with the verdict
// right, and strategies under a transform (their campaign's table).
std::optional<FailureModeKey> failure_mode_of(const std::string& routine, const std::string& reason);
// Whether case a is a simpler example than case b: fewer characters.
bool simpler_example(const nlohmann::json& a, const nlohmann::json& b);

struct ShrinkTally {
  std::size_t modes = 0;     // failure modes in the store
  std::size_t shrunk = 0;    // reproducers made smaller than the example
  std::size_t as_found = 0;  // kept as found: no smaller case fails, a crash or hang, or too large to shrink
  std::size_t kept = 0;      // made by an earlier pass
  std::size_t skipped = 0;   // the routine is not loaded here (a plugin not given)
};
// Makes every failure mode's reproducer the store lacks; progress and
// problems (a case that no longer parses, a shrink that throws) on `log`,
// naming the finding.
ShrinkTally shrink_reproducers(Store& store, std::ostream& log);

}  // namespace graze
