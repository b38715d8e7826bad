// src/judgement.cpp
#include "src/judgement.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "num/format.hpp"
#include "src/reasons.hpp"

namespace graze {

namespace {
// The distance in ulps where one side is NaN, or only x is infinite: the
// whole format (its bit width).
template <class T> bool incomparable(T x, T y) {
  return std::isnan(x) || (std::isinf(x) && !std::isinf(y)) || std::isnan(y);
}
template <class T> double whole_format_ulps() { return std::ldexp(1.0, fp::format_width<T>()) - 1; }

// fn(x, y) in the routine's type.
template <class Fn> auto in_type(Scalar s, long double x, long double y, Fn fn) {
  switch (s) {
    case Scalar::f32: return fn(static_cast<float>(x), static_cast<float>(y));
    case Scalar::f64: return fn(static_cast<double>(x), static_cast<double>(y));
    case Scalar::f80: break;
  }
  return fn(x, y);
}
}  // namespace

template <class T>
Error error_of(T x, T y) {
  Error e;
  if (incomparable(x, y)) {
    e.bits = fp::format_width<T>();
    e.ulps = whole_format_ulps<T>();
    return e;
  }
  const unsigned __int128 u = fp::ulp_distance(x, y);
  e.ulps = static_cast<double>(u);
  // log2(1 + u) by a table for the distances most answers have (the same
  // expression, evaluated once: log2l was a tenth of a campaign's time with
  // 64 entries, and still 6% of a grazing-sphere campaign, whose f32 and
  // textbook routines are often hundreds of ulps off; 4096 entries, 32 KiB).
  static const auto small_bits = [] {
    std::array<double, 4096> t{};
    for (unsigned k = 0; k < t.size(); ++k) t[k] = static_cast<double>(std::log2(1.0L + static_cast<long double>(k)));
    return t;
  }();
  e.bits = u < small_bits.size() ? small_bits[static_cast<std::size_t>(u)]
                                 : static_cast<double>(std::log2(1.0L + static_cast<long double>(u)));
  return e;
}
template Error error_of<float>(float, float);
template Error error_of<double>(double, double);
template Error error_of<long double>(long double, long double);

namespace {
// error_of(s, x, y).ulps alone (no logarithm): where only distances are compared.
double ulps_between(Scalar s, long double x, long double y) {
  return in_type(s, x, y, [](auto a, auto b) {
    using T = decltype(a);
    return incomparable(a, b) ? whole_format_ulps<T>() : static_cast<double>(fp::ulp_distance(a, b));
  });
}
}  // namespace

Error error_of(Scalar s, long double x, long double y) {
  return in_type(s, x, y, [](auto a, auto b) { return error_of(a, b); });
}

std::string hex_in(Scalar s, long double v) {
  switch (s) {
    case Scalar::f32: return hex(static_cast<float>(v));
    case Scalar::f64: return hex(static_cast<double>(v));
    case Scalar::f80: return hex(v);
  }
  return "";
}

long double rounded_in(const exact::Rounded& r, Scalar s) {
  switch (s) {
    case Scalar::f32: return r.f32;
    case Scalar::f64: return r.f64;
    case Scalar::f80: return r.f80;
  }
  return 0;
}

unsigned format_of(Scalar s) {
  switch (s) {
    case Scalar::f32: return exact::kF32;
    case Scalar::f64: return exact::kF64;
    case Scalar::f80: return exact::kF80;
  }
  return 0;
}

std::optional<Outcome> settled_before_comparing(const Answer& a, const ExactAnswer& ex) {
  if (a.applicable && ex.valid && !ex.boundary) return std::nullopt;  // strict: compared (most cases)
  std::optional<Outcome> o(std::in_place);
  if (!a.applicable || !ex.valid) return o;  // invalid: the routine does not apply here
  o->cls = Outcome::boundary;
  o->boundary_hit = a.hit;
  return o;
}

Outcome judge_first_hit(Scalar s, const Answer& a, const ExactAnswer& ex) {
  Outcome o;
  o.cls = Outcome::strict;
  if (!ex.has_t) {
    o.false_hit = a.hit;
    return o;
  }
  if (!a.hit) {
    o.false_miss = true;
    return o;
  }
  o.exact_t = rounded_in(ex.t, s);
  o.routine_t = a.t;
  o.has_error = true;
  o.err = error_of(s, a.t, o.exact_t);
  // Which root: the other real root of the ray's quadratic is nearer.
  if (ex.root_count == 2) {
    const long double r0 = rounded_in(ex.roots[0], s), r1 = rounded_in(ex.roots[1], s);
    const long double other = (r0 == o.exact_t) ? r1 : r0;
    // (Only the distance: the other root is mostly far, and its logarithm
    // was half of a sphere campaign's log2l calls.)
    if (other != o.exact_t && !std::isnan(a.t) && ulps_between(s, a.t, other) < o.err.ulps) o.wrong_root = true;
  }
  return o;
}

Outcome judge_roots(Scalar s, const Answer& a, const ExactAnswer& ex) {
  Outcome o;
  o.cls = Outcome::strict;
  if (ex.root_count == 0) {
    o.false_hit = a.root_count > 0;
    return o;
  }
  if (a.root_count == 0) {
    o.false_miss = true;
    return o;
  }
  if (a.root_count != ex.root_count) {
    o.wrong_root = true;  // a double root reported for two simple ones, or the reverse
    return o;
  }
  o.has_error = true;
  for (int i = 0; i < ex.root_count; ++i) {
    const long double e = rounded_in(ex.roots[i], s);
    Error err = error_of(s, a.roots[i], e);
    if (i == 0 || err.ulps > o.err.ulps) {
      o.err = err;
      o.exact_t = e;
      o.routine_t = a.roots[i];
    }
  }
  return o;
}

Outcome judge_value(Scalar s, long double value, const std::optional<exact::Rounded>& exact_value) {
  Outcome o;
  if (!exact_value) return o;  // not a real number: Herbie leaves it out
  o.cls = Outcome::strict;
  o.has_error = true;
  o.exact_t = rounded_in(*exact_value, s);
  o.routine_t = value;
  o.err = error_of(s, value, o.exact_t);
  return o;
}

// ---------------------------------------------------------------- reasons

namespace {

// Every reason not a family's own, with its rank (a family's own reasons
// rank around them) and whether it is a misclassification. A prefix entry
// ("crash:") stands for every reason that starts with it.
struct Reason {
  std::string_view name;
  bool prefix;
  int rank;
  bool misclassification;
};
constexpr Reason kReasons[] = {
    {"crash", true, 0, false},     {"timeout", false, 1, false},      {"return:", true, 2, false},
    {"fpenv:", true, 5, false},    {"nan_t", false, 6, false},        {"false_hit", false, 20, true},    {"false_miss", false, 30, true},
    {"wrong_root", false, 40, true}, {kErrorReason, false, 100, false},
};
constexpr int kFirstNonFaultRank = 5, kUnknownRank = 1000;

const Reason* common_reason(std::string_view reason) {
  for (const Reason& r : kReasons)
    if (r.prefix ? reason.rfind(r.name, 0) == 0 : reason == r.name) return &r;
  return nullptr;
}
const Figure* family_reason(std::string_view reason) {
  for (const Family* f : families())
    for (const Figure& g : f->figures())
      if (g.rank >= 0 && g.name == reason) return &g;
  return nullptr;
}

}  // namespace

std::string failure_reason(const Family& family, const Outcome& o) {
  if (o.cls == Outcome::faulted) return o.fault;
  if (o.over_budget) return std::string(kOverBudgetReason);
  if (o.fpenv) return fpenv_reason(o.fpenv);
  if (o.nan_answer) return "nan_t";
  // Neither misclassified nor with a figure: no reason (most outcomes; this
  // runs per routine and case).
  if (!o.misclassified() && !o.figures) return {};
  // The common reasons' ranks, looked up once (this runs per routine and case).
  static const int error_rank = reason_rank(kErrorReason), false_hit_rank = reason_rank("false_hit"),
                   false_miss_rank = reason_rank("false_miss"), wrong_root_rank = reason_rank("wrong_root");
  std::string_view best;
  int best_rank = error_rank;
  auto offer = [&](bool holds, std::string_view name, int rank) {
    if (holds && rank < best_rank) best = name, best_rank = rank;
  };
  offer(o.false_hit, "false_hit", false_hit_rank);
  offer(o.false_miss, "false_miss", false_miss_rank);
  offer(o.wrong_root, "wrong_root", wrong_root_rank);
  const auto& figs = family.figures();
  for (std::size_t i = 0; i < figs.size(); ++i) offer(figs[i].rank >= 0 && o.has(i), figs[i].name, figs[i].rank);
  return std::string(best);
}

int reason_rank(std::string_view reason) {
  if (const Reason* r = common_reason(reason)) return r->rank;
  if (const Figure* g = family_reason(reason)) return g->rank;
  return kUnknownRank;
}

bool is_fault(std::string_view reason) { return reason_rank(reason) < kFirstNonFaultRank; }

Fault fault_of(std::string_view reason) {
  if (reason == "timeout") return Fault::timeout;
  if (reason.rfind("crash", 0) == 0) return Fault::crash;
  return Fault::bad_return;
}

bool is_misclassification(std::string_view reason) {
  if (const Reason* r = common_reason(reason)) return r->misclassification;
  if (const Figure* g = family_reason(reason)) return g->misclassification;
  return false;
}

std::string reason_label(std::string_view reason) {
  std::string s(reason);
  const bool caps = is_misclassification(reason) || is_fault(reason);
  for (char& c : s) {
    if (c == '_') c = ' ';
    else if (caps) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return s;
}

}  // namespace graze
