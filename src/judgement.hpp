// src/judgement.hpp — one routine's answer on one case against the exact
// one (docs/reference.md, "Contract: metrics"): errors in ulps and bits, the outcome
// classes, and the judging steps families share (a first hit t; the roots
// of a quadratic). What is a boundary, a wrong root or a crack is each
// family's (Family::judge); the failure reasons and their one ranking are in
// src/reasons.hpp.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "src/family.hpp"
#include "src/routines.hpp"

namespace graze {

// Bits of error log2(1 + ulps) and the ulps, of x against the exact y, both
// of type T. A non-finite x where y is finite is the format's full width.
struct Error {
  double ulps = 0;
  double bits = 0;
};
template <class T> Error error_of(T x, T y);
Error error_of(Scalar s, long double x, long double y);
long double rounded_in(const exact::Rounded& r, Scalar s);
unsigned format_of(Scalar s);  // exact::kF32, kF64 or kF80
// Hex-float text of a value of the routine's type carried as long double.
std::string hex_in(Scalar s, long double v);

struct Outcome {
  // faulted: audited code gave no answer (a crash, a timeout, a return value
  // outside its ABI); `fault` says which.
  enum Class { invalid, boundary, strict, faulted } cls = invalid;
  bool false_hit = false, false_miss = false, wrong_root = false;
  // A family's own misclassification beyond those three (a scene's hit on
  // the wrong object), counted among the misclassified.
  bool wrong_other = false;
  bool has_error = false;  // ulps/bits below are meaningful
  Error err;
  long double routine_t = 0, exact_t = 0;  // the values compared, for reports
  bool boundary_hit = false;  // on a boundary case, the routine answered hit
  std::uint32_t figures = 0;  // bit i: the family's figures()[i] holds (mesh: seam, crack, double hit)
  std::string fault;          // faulted: "crash:SIGSEGV", "timeout", "return:7"
  long iterations = -1;       // Answer::iterations, carried to the statistics
  // Under a transform, a strict hit the routine got right with a normal:
  // the angle (radians) between its normal and the exact one, the largest
  // component error in units of ε = ulp(1) of its type, and whether it faces
  // the other way along the ray than the exact normal does.
  bool has_normal = false;
  double normal_angle = 0, normal_ulps = 0;
  bool normal_flipped = false;
  unsigned fpenv = 0;         // the call left the floating-point environment changed (kFpenv* bits)
  // The answer holds a NaN where it gives a number: a hit's t, an inside
  // answer's exit t1, a root, an expression's value. A finding whatever the
  // exact answer (a renderer compares it with nothing and keeps going).
  bool nan_answer = false;
  // invalid because the exact oracle did not decide the case within the
  // campaign's --case-budget (exact/budget.hpp): no verdict, never a guess.
  bool over_budget = false;
  // invalid because the case is outside the routine's stated contract (a
  // ray from inside a solid for GRAZE_NO_INSIDE): counted apart, not judged.
  bool outside_contract = false;
  bool misclassified() const { return false_hit || false_miss || wrong_root || wrong_other; }
  bool has(std::size_t figure) const { return (figures >> figure) & 1u; }
};

// Judging steps shared by families.
// The outcome settled before any comparison: invalid (the routine does not
// apply, or the input is not valid for the family) or boundary (either
// answer is right); nothing when the case is strict.
std::optional<Outcome> settled_before_comparing(const Answer& a, const ExactAnswer& ex);
// A first hit t ≥ 0 or a miss against the exact first hit (strict cases); a
// t nearer to the other real root of the ray's quadratic, where there are
// two, is a wrong root.
Outcome judge_first_hit(Scalar s, const Answer& a, const ExactAnswer& ex);
// The real roots of a quadratic against the exact ones.
Outcome judge_roots(Scalar s, const Answer& a, const ExactAnswer& ex);
// One value against its exact value (nullopt: not real, left out).
Outcome judge_value(Scalar s, long double value, const std::optional<exact::Rounded>& exact_value);

}  // namespace graze
