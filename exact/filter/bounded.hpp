// exact/filter/bounded.hpp — bounded double-word values: add, mul, div, sqrt with a proven error bound each, their signs, distilled sums, and quick quotients.
// Part of the filters' toolkit (exact/filter.hpp has the model and the
// proofs' conventions); internal to exact/.
#pragma once

#include <cmath>
#include <limits>

#include "exact/filter/double_word.hpp"

namespace graze::exact::filter {

// The unit roundoff of binary64, and the bound arithmetic's constants,
// each checked against the bound it stands for (the header exact/filter.hpp
// derives them).
inline constexpr double kU = 0x1p-53;
// γ_n = n u / (1 − n u) (Higham, Accuracy and Stability, lemma 3.1).
constexpr double gamma_n(int n) { return n * kU / (1 - n * kU); }

// AccurateDWPlusDW's relative error ρ₊ = 3u² / (1 − 4u) (Joldes, Muller,
// Popescu 2017, theorem 3.1), and kAddRel ≥ ρ₊ (1 + u) / (1 − ρ₊).
inline constexpr double kAddRel = 0x1p-103;
static_assert(kAddRel >= (3 * kU * kU / (1 - 4 * kU)) * (1 + kU) / (1 - 3 * kU * kU / (1 - 4 * kU)) * (1 + 4 * kU));
// DWTimesDW1's ρ× = 7u² (theorem 5.1 there), and kMulRel ≥ ρ× (1 + u) / (1 − ρ×).
inline constexpr double kMulRel = 0x1p-102;
static_assert(kMulRel >= (7 * kU * kU) * (1 + kU) / (1 - 7 * kU * kU) * (1 + 4 * kU));
// sign(): |v| ≥ |hi| (1 − u), and fl(|hi| (1 − m)) ≤ |hi| (1 − u) needs
// (1 − m)(1 + u) ≤ 1 − u.
inline constexpr double kSignMargin = 0x1p-50;
static_assert((1 - kSignMargin) * (1 + kU) <= 1 - kU);
// Two roundings of a sum or a product of three terms: u (2 + u) / (1 − u).
inline constexpr double kTwoRoundings = 0x1p-51;
static_assert(kTwoRoundings >= kU * (2 + kU) / (1 - kU));
// One rounding, relative to the rounded value: u / (1 − u).
inline constexpr double kOneRounding = 0x1p-52;
static_assert(kOneRounding >= kU / (1 - kU));
// A plain double sum of up to 62 terms: γ_62, with Σ|p_i| itself computed
// within a factor 1 + 2γ_62.
inline constexpr double kSum62 = 0x1p-46;
static_assert(kSum62 >= gamma_n(62) * (1 + 2 * gamma_n(62)));

inline double up(double x) { return x * 0x1.0000000000008p0; }  // × (1 + 2^-49)

// ---------------------------------------------------------------- bounded values

struct BV {
  double hi = 0, lo = 0, err = 0;
};
inline BV exact(double x) { return {x, 0, 0}; }
inline double mag(const BV& x) { return std::fabs(x.hi) + std::fabs(x.lo); }  // ≥ |v| up to one rounding
inline BV neg(const BV& x) { return {-x.hi, -x.lo, x.err}; }
inline BV abs(const BV& x) { return x.hi < 0 ? neg(x) : x; }  // for x of decided sign

[[gnu::always_inline]] inline BV add(const BV& x, const BV& y) {
  // Two doubles held exactly add exactly (2Sum): no error term, so that
  // exact zeros (a ray parallel to an axis-aligned face) stay provable.
  if (x.lo == 0 && y.lo == 0 && x.err == 0 && y.err == 0) {
    const DW s = two_sum(x.hi, y.hi);
    return {s.hi, s.lo, 0};
  }
  const DW v = dw_add({x.hi, x.lo}, {y.hi, y.lo});
  return {v.hi, v.lo, up(x.err + y.err + kAddRel * std::fabs(v.hi))};
}
[[gnu::always_inline]] inline BV sub(const BV& x, const BV& y) { return add(x, neg(y)); }
[[gnu::always_inline]] inline BV mul(const BV& x, const BV& y) {
  if (x.lo == 0 && y.lo == 0 && x.err == 0 && y.err == 0) {  // two doubles: 2Prod, exact
    const DW p = two_prod(x.hi, y.hi);
    return {p.hi, p.lo, 0};
  }
  const DW v = dw_mul({x.hi, x.lo}, {y.hi, y.lo});
  return {v.hi, v.lo, up(mag(x) * y.err + mag(y) * x.err + x.err * y.err + kMulRel * std::fabs(v.hi))};
}
// a + b of two doubles, exactly.
inline BV sum_exact(double a, double b) {
  const DW s = two_sum(a, b);
  return {s.hi, s.lo, 0};
}
// a b of two doubles, exactly.
inline BV prod_exact(double a, double b) {
  const DW p = two_prod(a, b);
  return {p.hi, p.lo, 0};
}
// The sum of n doubles (modified in place) as a bounded value whose error
// is relative to the sum, not to its terms: two passes of error-free
// 2Sums along the vector (Ogita, Rump, Oishi, "Accurate sum and dot
// product", SIAM J. Sci. Comput. 26(6), 2005: VecSum, which keeps the
// exact sum and gathers it in the last element), then the bounded sum of
// the distilled terms — the bound is add()'s, so nothing new to prove: the
// partial sums are small but for the last, whose relative bound is
// kAddRel. For the callers' few terms (at most 20), where a sum cancels.
inline BV distilled_sum(double* p, int n) {
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 1; i < n; ++i) {
      const DW s = two_sum(p[i], p[i - 1]);
      p[i] = s.hi, p[i - 1] = s.lo;
    }
  BV acc = exact(p[0]);
  for (int i = 1; i < n; ++i) acc = add(acc, exact(p[i]));
  return acc;
}
// The same for many terms of heavy cancellation (up to 64), cheaper and
// tighter: `passes` passes of VecSum, then the distilled rest p_0..p_(n−2)
// (tiny beside the sum once the passes have converged) summed in plain
// double, whose error is at most γ_(n−2) Σ|p_i| ≤ 2^-47 Σ|p_i| for n ≤ 64
// (Higham, Accuracy and Stability, (4.4)), the computed Σ|p_i| within a
// factor 1 + 2γ of the exact one: err = up(2^-46 Σ|p_i|); the last term and
// the rest's sum then one 2Sum (exact). Unbounded for n > 64.
inline BV distilled_sum_many(double* p, int n, int passes) {
  if (n > 64) return {0, 0, std::numeric_limits<double>::infinity()};
  if (n == 0) return exact(0);
  for (int pass = 0; pass < passes; ++pass)
    for (int i = 1; i < n; ++i) {
      const DW s = two_sum(p[i], p[i - 1]);
      p[i] = s.hi, p[i - 1] = s.lo;
    }
  double rest = 0, mag = 0;
  for (int i = 0; i + 1 < n; ++i) rest += p[i], mag += std::fabs(p[i]);
  const DW v = two_sum(p[n - 1], rest);
  return {v.hi, v.lo, up(mag * kSum62)};
}
[[gnu::always_inline]] inline BV dot3(const BV a[3], const BV b[3]) { return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2])); }

// +1, −1, 0 (an error-free zero) or 2 (undecided; also for an unbounded
// or NaN err, where both comparisons fail).
[[gnu::always_inline]] inline int sign(const BV& x) {
  if (std::fabs(x.hi) * (1 - kSignMargin) > x.err) return x.hi > 0 ? 1 : -1;
  if (x.hi == 0 && x.lo == 0 && x.err == 0) return 0;
  return 2;
}

// x / y. Where y's sign is not decided (|hi_y| (1 − 2^-50) ≤ err_y) the
// quotient is unbounded: err = +∞, and every sign and rounding of it, or of
// anything computed from it, is undecided.
//
// One correction of the double quotient, with its bound (the proof; the
// header's opening comment has the model): q1 = fl(hi_x / hi_y); the
// remainder t = hi_x − q1 hi_y is a double and is computed exactly (by FMA,
// or as (hi_x − p) − e from the exact 2Prod p + e = q1 hi_y, hi_x − p
// exact by Sterbenz: the remainder of a correctly rounded quotient is
// representable without underflow, Boldo–Daumas). With R = v_x − q1 v_y =
// t + lo_x − q1 lo_y (exact real) and s = fl(fl(t + lo_x) − fl(q1 lo_y)),
// |s − R| ≤ u (2 + u)(|t| + |lo_x| + |q1 lo_y|) ≤ 2^-51 m, m = |t| + |lo_x| +
// |fl(q1 lo_y)| (generous: 2^-51 ≥ u (2 + u)/(1 − u)). For the exact x, y
// within err of v_x, v_y: x − q1 y = N with |N − s| ≤ E = 2^-51 m + err_x
// + |q1| err_y; y = hi_y (1 + β), |β| ≤ β̄ = (|lo_y| + err_y)/|hi_y|, taken
// ≤ 1/2 (else unbounded; 1/(1 − β̄) ≤ 1 + 2β̄). With w = fl(1/hi_y) and
// δ = fl(s w) (two roundings: |s/hi_y − δ| ≤ (2u + u²)|s/hi_y| ≤ 2^-51 |δ|;
// one division where three were, the quotient's own q1 staying a true
// division for its remainder's sake):
//   |x/y − q1 − δ| = |N/(hi_y (1 + β)) − δ|
//     ≤ |N − s (1 + β)| / (|hi_y| (1 − β̄)) + |s/hi_y − δ|
//     ≤ (E/|hi_y| + |δ| (1 + 2u) β̄)(1 + 2β̄) + 2^-51 |δ|,
// the factor 1 + 2u (|s/hi_y| ≤ |δ|(1 + 2u)) and w's rounding in E/|hi_y|
// and β̄ (formed as products with |w|) inside up()'s margin. The value
// z = q1 + δ is held exactly by Fast2Sum (|δ| ≤ |q1|, or both 0), so
// |x/y − z| is that bound. (The previous form computed a second residual
// of z as a bounded value: twice the operations for the same bits.)
[[gnu::always_inline]] inline BV div(const BV& x, const BV& y) {
  const double w = 1 / y.hi, aw = std::fabs(w);
  const double beta = up((std::fabs(y.lo) + y.err) * aw);  // NaN or ∞ for hi_y = 0: fails below
  if (!(std::fabs(y.hi) * (1 - kSignMargin) > y.err) || !(beta <= 0.5))
    return {0, 0, std::numeric_limits<double>::infinity()};
  const double q1 = x.hi / y.hi;
#ifdef __FMA__
  const double t = __builtin_fma(-q1, y.hi, x.hi);
#else
  const DW p = two_prod(q1, y.hi);
  const double t = (x.hi - p.hi) - p.lo;
#endif
  const double b = q1 * y.lo;
  const double s = (t + x.lo) - b;
  const double delta = s * w;
  const double E = up(up(std::fabs(t) + std::fabs(x.lo) + std::fabs(b)) * kTwoRoundings + x.err + std::fabs(q1) * y.err);
  const double ad = std::fabs(delta);
  const DW z = fast_two_sum(q1, delta);
  return {z.hi, z.lo, up(up(up(E * aw + ad * beta) * (1 + 2 * beta)) + ad * kTwoRoundings)};
}

// √x; unbounded (err = +∞) unless x > 0 is decided.
//
// As div: s1 = fl(√hi_x), the remainder t = hi_x − s1² a double computed
// exactly (FMA, or (hi_x − p) − e from the 2Prod of s1; the remainder of a
// correctly rounded square root is representable), s = fl(t + lo_x) with
// |s − (t + lo_x)| ≤ 2^-52 |s|; for the exact x within err_x of v_x,
// N = x − s1² has |N − s| ≤ E = 2^-52 |s| + err_x. √x − s1 = N/(√x + s1),
// √x + s1 = 2 s1 (1 + γ), |γ| = |√x − s1|/(2 s1) ≤ |N|/(2 s1²) ≤ γ̄ =
// (|s| + E)/(2 s1²) = 2 (|s| + E) w², w = fl(1/(2 s1)), taken ≤ 1/2. With
// δ = fl(s w) (two roundings, as in div):
//   |√x − s1 − δ| ≤ (E/(2 s1) + |δ| (1 + 2u) γ̄)(1 + 2γ̄) + 2^-51 |δ|,
// E/(2 s1) as E w (w's rounding inside up()), and z = s1 + δ exactly by
// Fast2Sum.
[[gnu::always_inline]] inline BV sqrt(const BV& x) {
  if (!(x.hi > 0 && x.hi * (1 - kSignMargin) > x.err)) return {0, 0, std::numeric_limits<double>::infinity()};
  const double s1 = std::sqrt(x.hi);
#ifdef __FMA__
  const double t = __builtin_fma(-s1, s1, x.hi);
#else
  const DW p = two_prod(s1, s1);
  const double t = (x.hi - p.hi) - p.lo;
#endif
  const double s = t + x.lo;
  const double E = up(std::fabs(s) * kOneRounding + x.err);
  const double w = 1 / (2 * s1);
  const double gamma = up(2 * (std::fabs(s) + E) * w * w);
  if (!(gamma <= 0.5)) return {0, 0, std::numeric_limits<double>::infinity()};
  const double delta = s * w;
  const double ad = std::fabs(delta);
  const DW z = fast_two_sum(s1, delta);
  return {z.hi, z.lo, up(up(up(E * w + ad * gamma) * (1 + 2 * gamma)) + ad * kTwoRoundings)};
}


// ---------------------------------------------------------------- quick quotients

// A plain double approximation of the quotient of two bounded values, with
// a rigorous radius, for comparisons that rarely need more (which of a
// polyhedron's halfspaces bounds t, which cancellation ratio is largest):
// with X = hi_x, Y = hi_y, the exact values are x = X (1 + α), y = Y (1 + β),
// |α| ≤ a = (|lo_x| + err_x)/|X|, |β| ≤ b likewise, and q = fl(X/Y) =
// (X/Y)(1 + δ), |δ| ≤ u. So x/y = q (1 + α)/((1 + δ)(1 + β)), whose factor
// differs from 1 by |α − δ − β − δβ| / |(1 + δ)(1 + β)| ≤ (a + b + 2u) /
// (1 − 2^-9) ≤ (a + b + 2u)(1 + 2^-8) when b ≤ 2^-10 (checked; ub < u).
// rad = |q| times that, each rounding covered by up(). An error-free zero x
// gives q = 0, rad = 0; an x or y that may be zero (X = 0 with an error, or
// b > 2^-10) is not approximated (ok = false).
struct QuickQuotient {
  double q = 0, rad = std::numeric_limits<double>::infinity();
  bool ok = false;
};
inline QuickQuotient quick_div(const BV& x, const BV& y) {
  QuickQuotient r;
  if (y.hi == 0) return r;
  const double b = up((std::fabs(y.lo) + y.err) / std::fabs(y.hi));
  if (!(b <= 0x1p-10)) return r;
  if (x.hi == 0) {
    if (x.lo != 0 || x.err != 0) return r;
    r.q = 0, r.rad = 0, r.ok = true;
    return r;
  }
  const double a = up((std::fabs(x.lo) + x.err) / std::fabs(x.hi));
  r.q = x.hi / y.hi;
  r.rad = up(std::fabs(r.q) * up((a + b + 2 * kU) * (1 + 0x1p-8)));
  r.ok = std::isfinite(r.rad);
  return r;
}
// The sign of x − y for two quick quotients when their enclosures are
// disjoint: d = fl(q_x − q_y) is within u of the difference of the q's, so
// |q_x − q_y| ≥ |d| (1 − 2^-50); 2 when they overlap (or either failed).
inline int quick_compare(const QuickQuotient& x, const QuickQuotient& y) {
  if (!x.ok || !y.ok) return 2;
  const double d = x.q - y.q;
  if (std::fabs(d) * (1 - kSignMargin) > up(x.rad + y.rad)) return d > 0 ? 1 : -1;
  return 2;
}

// The largest of several sum_cancellation figures (a plane's numerator and
// denominator, say), computing the logarithm only for the ratios that may
// be the largest: the figure is a nondecreasing function of the ratio
// max |term| / |sum| (rounded to 64 bits, then to 53, then log2: each step
// monotone), so a ratio proven smaller than another cannot give a larger
// figure. Group i is terms[i] (n[i] of them) and sums[i]. False where a
// sign, a largest term or a needed rounding is unproven.

}  // namespace graze::exact::filter
