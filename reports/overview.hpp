// reports/overview.hpp — what a reader needs first, computed from a report's
// JSON (graze.report/1): every routine of a family ranked on one line, the
// campaigns ordered hardest first, the distinct failure modes; the figures
// as one tidy CSV table; and the comparison of two campaigns.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace graze {

// One routine over every campaign of its family.
struct RoutineOverview {
  std::string routine, family;
  std::uint64_t cases = 0, strict = 0, misclassified = 0;
  std::uint64_t crashes = 0, timeouts = 0;
  std::string worst_generator;  // the highest misclassification rate ("" when none)
  double worst_rate = 0;
  std::vector<std::string> failing_generators;  // misclassified on these
  double max_bits = 0;
  std::string max_bits_generator;
  double ns_per_case = std::numeric_limits<double>::quiet_NaN();  // median over chunks, when measured
  std::string finding;  // the id of its most telling finding ("" when none)
  // The family's generators on which it judged no case while another of the
  // family's routines judged some (a slab test on non-boxes, a plugin routine
  // on a transformed generator): its rate is not over the same cases.
  std::vector<std::string> not_run;
};

struct FamilyOverview {
  std::string family;
  std::vector<RoutineOverview> routines;  // ranked: fewest misclassified, then fewest bits lost
  std::vector<std::size_t> campaigns;     // indices into report["campaigns"], hardest first
};

// A routine's time per case in a summary's "timing" (NaN when not measured).
double ns_per_case(const nlohmann::json& summary, const std::string& routine);

// Families in the registry's order (unknown ones last, by name).
std::vector<FamilyOverview> overview(const nlohmann::json& report);

// How hard a campaign was: the highest misclassification rate of its
// routines, then the largest mean bits of error.
std::pair<double, double> hardness(const nlohmann::json& campaign);
// That rate as counts: the hardest routine's misclassified and strict cases.
std::pair<std::uint64_t, std::uint64_t> hardness_counts(const nlohmann::json& campaign);
// "12.5% (1 of 8, few cases)": a rate with its counts, marked under 30 cases.
std::string counted_rate(std::uint64_t k, std::uint64_t n);

// A distinct failure mode: one variant of one family failing one way, over
// its types and generators, with the finding chosen to reproduce it.
struct FailureMode {
  std::string family, variant, reason;
  std::vector<std::string> routines, generators;
  std::size_t findings = 0;
  nlohmann::json example;  // the finding (graze.report/1 "findings" entry)
};
std::vector<FailureMode> failure_modes(const nlohmann::json& report);

// The figures as one tidy table (RFC 4180, a header row): one row per
// campaign × routine × scope, scope "all" (the whole campaign), "grazing"
// (one bucket of the grazing parameter: side and log2) or "sweep" (one
// value of the generator's sweep). Text cells are quoted, and a cell that
// a spreadsheet would read as a formula (= + - @ first) is prefixed with '.
std::string report_csv(const nlohmann::json& report);

// NEW against OLD (both graze.report/1), per generator and routine present
// in both: the change in misclassification rate with the verdict of a
// two-sided test (Newcombe's hybrid Wilson interval of the difference at
// 95%: "regression", "improvement" or "no significant change") and the
// change in mean and max bits of error; regressions first. As JSON
// {"rows": [...], "only_new": [...], "only_old": [...]}.
nlohmann::json compare_reports(const nlohmann::json& now, const nlohmann::json& before);

// Small multiples of a campaign's figures against the grazing parameter:
// one panel per variant of the family, its types as at most three curves in
// fixed colours (type_colour), broken where a bucket has no data.
struct Curve {
  std::string name, colour;
  std::vector<std::pair<double, double>> pts;  // (|grazing| = 2^e, y)
  std::vector<bool> gap_before;                // a bucket with no data before this point
};
struct Panel {
  std::string title;
  std::vector<Curve> curves;
};
// The misclassified fraction (both sides; buckets with none left out, for a
// log axis), or the mean bits of error on the hit side.
std::vector<Panel> grazing_panels(const nlohmann::json& summary, bool misclassification);
// Okabe and Ito's colour-blind-safe palette: f32 orange, f64 blue, f80 green.
std::string type_colour(const std::string& type);

}  // namespace graze
