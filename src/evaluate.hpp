// src/evaluate.hpp — one case evaluated: the oracle on the inputs as given
// and rounded to f32, each routine's answer and its outcome. Shared by the
// campaign (campaign/runner.cpp), replay and the generation layer's search
// and shrink (gen/search.cpp), which is why it lives in the core.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "exact/budget.hpp"
#include "src/case.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"

namespace graze {

// The time the exact oracle may take on one case (both its calls, on the
// inputs as given and rounded to f32) before the case is given up as
// undecided within the budget (Outcome::over_budget; the oracle never
// guesses); 0, the default, is none. `graze run --case-budget` sets it.
void set_case_budget(double seconds);

// The per-case work of a run, shared by `run` and `replay`: the oracle on the
// inputs as given and on the inputs rounded to f32, each routine's answer and
// its outcome.
struct CaseResult {
  ExactAnswer exact64;  // on the inputs as given (f32, f64, f80 roundings)
  ExactAnswer exact32;  // on the inputs rounded to f32 (f32 rounding), when f32_computed
  bool f32_computed = false;  // some routine was f32
  bool f32_valid = true;
  std::string f32_error;
  bool over_budget = false;  // the oracle did not decide within the case budget: no exact answer
  struct PerRoutine {
    const Routine* routine = nullptr;
    Answer answer;
    Outcome outcome;
  };
  std::vector<PerRoutine> per_routine;
};
// Routines of other families than the case's are left out. `given`, when
// not null, holds for each routine an answer computed beforehand (a plugin
// routine's, from a batch) or nullptr to run it here. `extra_formats` asks
// the oracle for more (exact::kNormal: `graze render` shades by it).
CaseResult evaluate_case(const Case& c, const std::vector<const Routine*>& routines,
                         exact::Method method = exact::Method::filtered,
                         const std::vector<const Answer*>* given = nullptr, unsigned extra_formats = 0);
// The outcome of an answer: the family's judgement, or the fault of audited
// code that gave none.
Outcome judge_answer(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex, exact::Method m);
// The oracle on a case (its family's), rounded to `formats`.
ExactAnswer oracle(const Case& c, unsigned formats, exact::Method method = exact::Method::filtered);

// The formats the oracle must round to for the routines of family k (and
// whether any is f32: then the inputs are rounded to f32 and asked again).
unsigned formats_needed(const std::vector<const Routine*>& rs, const Family* k, bool& any_f32);
// The budget set_case_budget gave (0: none).
double case_budget_seconds();

// The work of evaluate_case, each routine's answer and outcome handed to
// `each(k, routine, answer, outcome)` (k its index in `routines`) as it is
// judged, not kept: a campaign adds them to its figures at once, where a
// record per routine and case would cost more than judging it
// (docs/performance.md). `cr` gets the oracle's answers; its per_routine is
// left as it is.
template <class Each>
void evaluate_each(const Case& c, const std::vector<const Routine*>& routines, exact::Method method,
                   const std::vector<const Answer*>* given, unsigned extra_formats, CaseResult& cr, Each&& each) {
  bool any_f32 = false;
  unsigned formats = formats_needed(routines, c.family, any_f32);
  // A transformed case's routines answer normals: the exact one, in f80.
  const unsigned normal = c.transform ? exact::kNormal | exact::kF80 : 0u;
  formats |= normal | extra_formats;
  Case c32;
  try {
    // The exact decisions within the campaign's budget (none outside `run`).
    const exact::BudgetScope budget(case_budget_seconds());
    cr.exact64 = oracle(c, formats, method);
    if (any_f32) {
      cr.f32_computed = true;
      c32 = rounded_to_float(c);
      cr.f32_error = validate(c32);
      cr.f32_valid = cr.f32_error.empty();
      if (cr.f32_valid) cr.exact32 = oracle(c32, exact::kF32 | normal, method);
    }
  } catch (const exact::OverBudget&) {
    // Undecided within the budget: every routine of the family gets no
    // verdict, counted as over_budget, and the campaign goes on.
    cr = CaseResult{};
    cr.over_budget = true;
    for (std::size_t k = 0; k < routines.size(); ++k)
      if (routines[k]->family == c.family) {
        Outcome o;
        o.over_budget = true;
        each(k, *routines[k], Answer{}, o);
      }
    return;
  }
  for (std::size_t k = 0; k < routines.size(); ++k) {
    const Routine* r = routines[k];
    if (r->family != c.family) continue;
    const bool f32 = r->type == Scalar::f32;
    if (f32 && !cr.f32_valid) {  // invalid: the inputs do not survive rounding to f32
      each(k, *r, Answer{}, Outcome{});
      continue;
    }
    // A plugin routine on a transformed case runs under its strategy, which
    // gives it the model-space ray or the world-space object (the plugin
    // ABI has no transform of its own).
    auto judged = [&](const Answer& a) {
      each(k, *r, a, judge_answer(*r, f32 ? c32 : c, a, f32 ? cr.exact32 : cr.exact64, method));
    };
    if (given && (*given)[k]) {
      judged(*(*given)[k]);
    } else {
      judged(r->answer(c));
    }
  }
}

}  // namespace graze
