// src/evaluate.cpp — one case evaluated: the oracle, each routine's
// answer and its judgement (src/evaluate.hpp).
#include "src/evaluate.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>

#include "num/vec3.hpp"

namespace graze {

unsigned formats_needed(const std::vector<const Routine*>& rs, const Family* k, bool& any_f32) {
  unsigned f = 0;
  any_f32 = false;
  for (const Routine* r : rs) {
    if (r->family != k) continue;
    if (r->type == Scalar::f32) any_f32 = true;
    if (r->type == Scalar::f64) f |= exact::kF64;
    if (r->type == Scalar::f80) f |= exact::kF80;
  }
  if (any_f32) f |= exact::kF32;  // the input-rounding figure
  return f;
}

ExactAnswer oracle(const Case& c, unsigned formats, exact::Method method) {
  return c.family->oracle(c, formats, method);
}

namespace {

// The normal figures of a strict hit answered right, against the exact
// world normal (in f80 where it was rounded there: ample for every type).
void judge_normal(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex, Outcome& o) {
  if (!a.has_normal || !ex.normal.has_normal || o.cls != Outcome::strict || !a.hit || o.misclassified()) return;
  long double n[3];
  for (int k = 0; k < 3; ++k) {
    const auto& x = ex.normal.n[k];
    n[k] = !std::isnan(x.f80) ? x.f80 : !std::isnan(x.f64) ? static_cast<long double>(x.f64) : x.f32;
  }
  const std::array<long double, 3> m{a.normal[0], a.normal[1], a.normal[2]}, nn{n[0], n[1], n[2]};
  const long double dot = num::dot3(m, nn);
  const auto c = num::cross3(m, nn);
  const long double cx = c[0], cy = c[1], cz = c[2];
  const long double eps = r.type == Scalar::f32 ? 0x1p-23L : r.type == Scalar::f64 ? 0x1p-52L : 0x1p-63L;
  long double worst = 0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(m[k] - n[k]));
  o.has_normal = true;
  o.normal_angle = static_cast<double>(std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot));
  o.normal_ulps = static_cast<double>(worst / eps);
  // Flipped: the two normals face opposite ways along the ray; where the
  // exact one is within 2^-40 of perpendicular to it, neither way is told.
  const Ray& ray = *seen.family->ray(seen);
  long double dn = 0, dm = 0, dd = 0;
  for (int k = 0; k < 3; ++k) dn += n[k] * ray.d[k], dm += m[k] * ray.d[k], dd += ray.d[k] * static_cast<long double>(ray.d[k]);
  o.normal_flipped = std::fabs(dn) > 0x1p-40L * std::sqrt(dd) && ((dn > 0) != (dm > 0) || dm == 0);
}

}  // namespace

Outcome judge_answer(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex, exact::Method m) {
  if ((a.outside_range && a.fault.empty()) || (r.no_inside && ex.valid && r.family->origin_inside(ex)) ||
      (r.cull_back && ex.valid && r.family->hit_not_on_front(seen, ex))) {
    Outcome o;
    o.outside_contract = true;
    return o;
  }
  Outcome o = a.fault.empty() ? r.family->judge(r, seen, a, ex, m) : Outcome{};  // built in place, not assigned
  if (!a.fault.empty()) {
    o.cls = Outcome::faulted;
    o.fault = a.fault;
  }
  o.fpenv = a.fpenv;
  // Counted on the cases judged (strict or boundary): an invalid case's
  // inputs are not a valid case in the routine's type, and nothing is judged
  // there.
  if (a.fault.empty() && a.applicable && o.cls != Outcome::invalid) {
    switch (r.shape) {
      case Shape::ray: o.nan_answer = a.hit && std::isnan(a.t); break;
      case Shape::interval:
        o.nan_answer = (a.inside && !r.first_surface) ? std::isnan(a.t1) : a.hit && std::isnan(a.t);
        break;
      case Shape::roots:
        for (int i = 0; i < std::min(a.root_count, 2); ++i) o.nan_answer |= std::isnan(a.roots[i]);
        break;
      case Shape::region:  // a location, no number
      case Shape::expression: break;  // NaN can be the expression's exact value (a square root of a negative)
    }
  }
  o.iterations = a.iterations;
  judge_normal(r, seen, a, ex, o);
  return o;
}

namespace {

std::atomic<double>& case_budget() {
  static std::atomic<double> seconds{0};
  return seconds;
}
}  // namespace

double case_budget_seconds() { return case_budget().load(std::memory_order_relaxed); }

void set_case_budget(double seconds) { case_budget() = seconds; }


CaseResult evaluate_case(const Case& c, const std::vector<const Routine*>& routines, exact::Method method,
                         const std::vector<const Answer*>* given, unsigned extra_formats) {
  CaseResult cr;
  cr.per_routine.reserve(routines.size());
  evaluate_each(c, routines, method, given, extra_formats, cr,
                [&](std::size_t, const Routine& r, const Answer& a, const Outcome& o) {
                  cr.per_routine.push_back({&r, a, o});
                });
  return cr;
}

}  // namespace graze
