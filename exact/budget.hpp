// exact/budget.hpp — a time budget for one exact decision, per thread.
//
// The oracle never guesses, so a case it cannot decide in reasonable time
// (a degree-6 implicit surface whose normal's sign needs thousands of exact
// bisections, a scene of several) is not decided worse: it is given up,
// with OverBudget, and the caller reports it as undecided within the budget.
// The loops that do the exact work (bisections of algebraic roots, root
// isolation, refinement) call budget_check(); it reads the clock every 64th
// call, which costs nothing beside the rational arithmetic of each.
#pragma once

#include <chrono>
#include <stdexcept>

namespace graze::exact {

struct OverBudget : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace detail {
struct BudgetState {
  bool armed = false;
  unsigned calls = 0;
  std::chrono::steady_clock::time_point deadline{};
  double seconds = 0;
};
inline BudgetState& budget_state() {
  thread_local BudgetState s;
  return s;
}
}  // namespace detail

// Throws OverBudget once the armed deadline has passed (none: never).
inline void budget_check() {
  auto& s = detail::budget_state();
  if (!s.armed || (++s.calls & 63u) != 0) return;
  if (std::chrono::steady_clock::now() > s.deadline)
    throw OverBudget("the exact oracle did not decide the case within " + std::to_string(s.seconds) + " s");
}

// Arms the thread's deadline `seconds` from now for its lifetime (0 or less:
// no budget); scopes do not nest (an inner one disarms on exit).
class BudgetScope {
 public:
  explicit BudgetScope(double seconds) {
    auto& s = detail::budget_state();
    if (!(seconds > 0)) return;
    s.armed = true;
    s.calls = 0;
    s.seconds = seconds;
    s.deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  }
  ~BudgetScope() { detail::budget_state().armed = false; }
  BudgetScope(const BudgetScope&) = delete;
  BudgetScope& operator=(const BudgetScope&) = delete;
};

}  // namespace graze::exact
