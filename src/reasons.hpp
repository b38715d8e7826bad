// src/reasons.hpp — the failure reasons and their one ranking.
//
// A case a routine fails gets one reason, the first of: a fault of audited
// code ("crash:SIGSEGV", "timeout", "return:N"), a floating-point
// environment left changed ("fpenv:ftz", ...), the family's own failures
// ranked before the common ones (a mesh's crack), false_hit, false_miss,
// wrong_root, the family's failures ranked after them (a mesh's
// double_hit), and last "error" (bits lost, verdict right). Every part of
// graze that picks or orders reasons (statistics, replay, report,
// search/shrink) asks here.
#pragma once

#include <string>
#include <string_view>

#include "src/judgement.hpp"

namespace graze {

inline constexpr std::string_view kErrorReason = "error";
// A case the exact oracle did not decide within the campaign's budget.
inline constexpr std::string_view kOverBudgetReason = "over-budget";

// The reason of an outcome for a routine of `family`; empty when it did not
// fail (an error is not a failure here: callers decide what bits count).
std::string failure_reason(const Family& family, const Outcome& o);
// The rank of a reason by name (lower is shown first), across every
// registered family; unknown reasons rank last.
int reason_rank(std::string_view reason);
// Whether the reason is a fault of audited code (no answer: a crash, a
// timeout, a return value outside the ABI).
bool is_fault(std::string_view reason);
// Which kind of fault a fault reason is (the counter it goes to).
enum class Fault { crash, timeout, bad_return };
Fault fault_of(std::string_view reason);
// Whether the reason is a misclassification (a wrong verdict).
bool is_misclassification(std::string_view reason);
// For people: "FALSE HIT" (misclassifications in capitals), "double hit".
std::string reason_label(std::string_view reason);

}  // namespace graze
