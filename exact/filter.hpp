// exact/filter.hpp — internal to exact/: the floating-point filters in front
// of the exact work (Method::filtered). Double-word ("double-double")
// arithmetic with a proven bound on every value's error, exact signs when
// the bound allows, and correct rounding to f32, f64 and f80 when the
// enclosure lies strictly between two rounding midpoints. Whatever the
// filter cannot prove, it says so (false, or sign 2), and the caller goes to
// the exact stage: the filter never guesses.
//
// Header-only, no GMP: plain doubles and long doubles.
//
// ---------------------------------------------------------------- the model
//
// IEEE 754 binary64, round to nearest, ties to even (the process never
// changes the rounding mode; routines that do run in a plugin's own
// process), u = 2^-53, no FMA contraction (-ffp-contract=off: the error-free
// transformations below depend on it; the one FMA is 2Prod's, explicit).
// The standard model fl(a op b) = (a op b)(1 + δ), |δ| ≤ u, holds without
// underflow and overflow; the callers check that every input is zero or
// has its magnitude within
// 2^±kRange (kInputRange), which for the degrees the families compute (at
// most 6) keeps every intermediate value within 2^±(6 kRange + 8) and every
// rounding error of a nonzero product above 2^-1022 (normal), so the
// standard model holds and the error-free transformations are exact.
//
// ---------------------------------------------------------------- a bounded value
//
// BV {hi, lo, err}: the double-word value v = hi + lo (|lo| ≤ ulp(hi)/2 after
// every operation, by the final Fast2Sum) of an exact real x with
// |v − x| ≤ err. Operations:
//
//  add(x, y): v = AccurateDWPlusDW(x, y), whose relative error against the
//    exact v_x + v_y is at most ρ₊ = 3u² + 13u³ (Joldes, Muller, Popescu,
//    "Tight and rigorous error bounds for basic building blocks of
//    double-word arithmetic", ACM TOMS 44(2), 2017, theorem 3.?, algorithm 6).
//    Then |v − (x + y)| ≤ err_x + err_y + ρ₊ |v_x + v_y|, and
//    |v_x + v_y| ≤ |v| / (1 − ρ₊) ≤ |hi| (1 + u) / (1 − ρ₊). With
//    kAddRel = 2^-103 ≥ ρ₊ (1 + u) / (1 − ρ₊) (3u² = 2^-104.4):
//      err = err_x + err_y + kAddRel |hi|.
//  mul(x, y): v = DWTimesDW1(x, y) (algorithm 10 there; its 2Prod exact
//    in the range above, by FMA or by Dekker's splitting: two_prod), relative
//    error at most ρ× = 7u² against v_x v_y (theorem 5.1 there). Then
//    |v − x y| ≤ |v_x| err_y + |v_y| err_x + err_x err_y + ρ× |v_x v_y|, and
//    with kMulRel = 2^-102 (16u² ≥ 7u² (1 + u) / (1 − ρ×)):
//      err = |v_x| err_y + |v_y| err_x + err_x err_y + kMulRel |hi|,
//    |v_x| taken as |hi_x| + |lo_x| (a double sum, rounded up below).
//  div(x, y), sqrt(x): an approximation z in double-word, then the error
//    a posteriori from the residual, which only needs add and mul:
//      |x/y − z| ≤ (|x − z y|) / |y|, and x − z y = (v_x − z v_y) + (x − v_x)
//      − z (y − v_y), so with r = v_x − z v_y computed as a BV (error e_r):
//      |x/y − z| ≤ (|r| + e_r + err_x + |z| err_y) / (|v_y| − err_y);
//      |√x − z| = |x − z²| / (√x + z) ≤ (|r| + e_r + err_x) / z for z > 0,
//      r = v_x − z², x ≥ 0 known (its sign decided first).
//  Where both operands are plain doubles held exactly (lo = 0, err = 0),
//  add and mul are 2Sum and 2Prod, exact: err = 0.
//  Every bound is itself computed in double from nonnegative terms, at most
//  7 roundings deep, each ≤ u relative: up() multiplies by 1 + 2^-49, whose
//  rounded product exceeds (1 − u)^-7 ≥ the accumulated factor, so every
//  err is an upper bound (round-to-nearest bound arithmetic, made safe).
//
// ---------------------------------------------------------------- signs
//
// sign(x): +1 or −1 when |hi| (1 − 2^-50) > err (|v| ≥ |hi| (1 − u)); 0 when
// hi = lo = err = 0 (an error-free zero: every operation above gives a zero
// value only for a zero exact input to it — a relative error bound — and err
// 0 means every input was exact); else 2, undecided.
//
// ---------------------------------------------------------------- rounding
//
// round<F>(x): the candidate c = RN_F(v) (f64: fl(hi + lo), the correctly
// rounded exact sum of two doubles; f32: RN_32(hi) refined below; f80: the
// x87 sum (long double)hi + lo, one rounding to 64 bits), the residual
// r = v − c = (hi − c) + lo with hi − c exact (Sterbenz: c is within a factor
// 2 of hi) and one rounding in the last sum (|r̃ − r| ≤ u_F' |r| in the
// working type), and the half-gaps to c's two rounding midpoints (exact;
// they differ at a power of two). If |r| + err is strictly below the
// half-gap on r's side and err below the other, every real in
// [v − err, v + err] lies strictly between the midpoints, so RN_F(x) = c —
// no tie is possible (proven_nearest).
// Zero, subnormal and near-overflow candidates are left to the exact stage
// in f64 and f80; f32 rounds over its whole range (round<float>).
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "exact/oracle.hpp"

namespace graze::exact::filter {

// ---------------------------------------------------------------- decisions

// The decisions the filters make, each counted (decision_counts()).
enum class Decision : int {
  quadric_signs,    // the signs of a, b, c and Δ (verdict, which root is first)
  quadric_roots,    // each root correctly rounded to each requested format
  quadric_figures,  // the cancellation and the grazing parameter
  polyhedron_signs, // the signs of each halfspace's N and D
  polyhedron_order, // which halfspaces bound t0 and t1, and t0, t1 against 0
  polyhedron_round, // t0, t1 rounded, the cancellation and the grazing
  triangle_cull,        // a mesh triangle the line provably misses (Plücker sides)
  triangle_degenerate,  // a culled mesh triangle's area provably nonzero
  triangle_crossing,    // a mesh triangle not culled: crossed strictly inside, t signed
  mesh_first,           // the first of the crossed triangles, its t rounded, its figures
  polygon_triangle,     // a triangle polygon: crossed inside or missed, t signed
  polygon_round,        // a polygon: t rounded, the cancellation and the grazing
  polygon_valid,        // a polygon of 4+ vertices: validity, its normal's dominant axes
  polygon_locate,       // a polygon of 4+ vertices: t signed, the plane point inside or outside
  plane_signs,          // a plane: the signs of N and D
  plane_round,          // a plane: t rounded, the cancellation and the grazing
  count
};
inline constexpr const char* kDecisionNames[] = {
    "quadric.signs",    "quadric.roots",    "quadric.figures", "polyhedron.signs",
    "polyhedron.order", "polyhedron.round", "mesh.cull",       "mesh.degenerate", "mesh.crossing",
    "mesh.first", "polygon.triangle", "polygon.round", "polygon.valid", "polygon.locate", "plane.signs",
    "plane.round"};
static_assert(sizeof kDecisionNames / sizeof *kDecisionNames == static_cast<int>(Decision::count));
void count(Decision d, bool filtered, unsigned long long n = 1);  // exact/filter.cpp
// Counts d and passes ok through.
inline bool decided(Decision d, bool ok) {
  count(d, ok);
  return ok;
}
// A decision made once per item of a loop (a mesh's triangles), counted
// locally and added to the shared counters once, when it goes out of scope:
// an atomic add per item would be contended between the worker threads.
struct Tally {
  Decision d;
  unsigned long long yes = 0, no = 0;
  explicit Tally(Decision d_) : d(d_) {}
  bool operator()(bool ok) {
    ++(ok ? yes : no);
    return ok;
  }
  ~Tally() {
    if (yes) count(d, true, yes);
    if (no) count(d, false, no);
  }
  Tally(const Tally&) = delete;
  Tally& operator=(const Tally&) = delete;
};

inline constexpr double kAddRel = 0x1p-103;
inline constexpr double kMulRel = 0x1p-102;
inline constexpr int kInputRange = 120;  // inputs 0 or within 2^±120

inline double up(double x) { return x * 0x1.0000000000008p0; }  // × (1 + 2^-49)

// Every nonzero input within 2^±kInputRange (NaN and infinity fail).
inline bool in_range(double x) {
  const double a = std::fabs(x);
  return x == 0 || (a >= 0x1p-120 && a <= 0x1p+120);
}
template <class... D>
bool all_in_range(D... x) {
  return (in_range(x) && ...);
}

// Where a family's answer is invariant under scaling every input by one
// power of two (a polygon's t, verdict, validity, cancellation and grazing
// label: each a ratio of homogeneous terms of one degree, and every
// rounding commutes with the scaling while nothing under- or overflows),
// inputs beyond the range are scaled into it, when their binary exponents
// span at most 2 kInputRange − 1 binades. `shift` gives the exponent s
// (x → x 2^s, exact), 0 when every input is already in range.
// The binary exponent e of a finite nonzero x (2^e ≤ |x| < 2^(e+1)), by the
// bits (ilogb was a library call per coordinate); subnormals, whose field is
// 0, by ilogb.
inline int binary_exponent(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  const int field = static_cast<int>((b >> 52) & 0x7ff);
  return field != 0 ? field - 1023 : std::ilogb(x);
}
struct RangeShift {
  int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
  void add(double x) {
    if (x == 0 || !std::isfinite(x)) return;
    add_exponent(binary_exponent(x));
  }
  void add_exponent(int e) { lo = std::min(lo, e), hi = std::max(hi, e); }
  bool shift(int& s) const {
    s = 0;
    if (lo > hi || (lo >= -kInputRange && hi < kInputRange)) return true;
    const int from = -kInputRange - lo, to = kInputRange - 1 - hi;  // e + s in [−120, 119]
    if (from > to) return false;
    s = from + (to - from) / 2;
    return true;
  }
};

// ---------------------------------------------------------------- error-free transformations

struct DW {
  double hi, lo;
};
[[gnu::always_inline]] inline DW two_sum(double a, double b) {
  const double s = a + b, bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
[[gnu::always_inline]] inline DW fast_two_sum(double a, double b) {  // |a| ≥ |b| or a = 0
  const double s = a + b;
  return {s, b - (s - a)};
}
[[gnu::always_inline]] inline DW split(double a) {
  const double c = 134217729.0 * a;  // 2^27 + 1
  const double h = c - (c - a);
  return {h, a - h};
}
// 2Prod: p + e = a b exactly, p = fl(a b). Dekker's form (Veltkamp's split,
// 17 operations) is exact without FMA in the range above; the FMA form
// (e = fl(a b − p), one rounding of a value that is a double: exact) where
// the oracle is built for a machine with FMA (CMake GRAZE_FMA: every unit
// that includes this header is then built so). Both give the same pair.
[[gnu::always_inline]] inline DW dekker_two_prod(double a, double b) {
  const double p = a * b;
  const DW x = split(a), y = split(b);
  return {p, ((x.hi * y.hi - p) + x.hi * y.lo + x.lo * y.hi) + x.lo * y.lo};
}
[[gnu::always_inline]] inline DW two_prod(double a, double b) {
#ifdef __FMA__
  const double p = a * b;
  return {p, __builtin_fma(a, b, -p)};
#else
  return dekker_two_prod(a, b);
#endif
}
[[gnu::always_inline]] inline DW dw_add(DW x, DW y) {  // AccurateDWPlusDW
  const DW s = two_sum(x.hi, y.hi), t = two_sum(x.lo, y.lo);
  const DW v = fast_two_sum(s.hi, s.lo + t.hi);
  return fast_two_sum(v.hi, t.lo + v.lo);
}
[[gnu::always_inline]] inline DW dw_mul(DW x, DW y) {  // DWTimesDW1
  const DW c = two_prod(x.hi, y.hi);
  const double cl3 = c.lo + (x.hi * y.lo + x.lo * y.hi);
  return fast_two_sum(c.hi, cl3);
}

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
  return {v.hi, v.lo, up(mag * 0x1p-46)};
}
[[gnu::always_inline]] inline BV dot3(const BV a[3], const BV b[3]) { return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2])); }

// +1, −1, 0 (an error-free zero) or 2 (undecided; also for an unbounded
// or NaN err, where both comparisons fail).
[[gnu::always_inline]] inline int sign(const BV& x) {
  if (std::fabs(x.hi) * (1 - 0x1p-50) > x.err) return x.hi > 0 ? 1 : -1;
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
  if (!(std::fabs(y.hi) * (1 - 0x1p-50) > y.err) || !(beta <= 0.5))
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
  const double E = up(up(std::fabs(t) + std::fabs(x.lo) + std::fabs(b)) * 0x1p-51 + x.err + std::fabs(q1) * y.err);
  const double ad = std::fabs(delta);
  const DW z = fast_two_sum(q1, delta);
  return {z.hi, z.lo, up(up(up(E * aw + ad * beta) * (1 + 2 * beta)) + ad * 0x1p-51)};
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
  if (!(x.hi > 0 && x.hi * (1 - 0x1p-50) > x.err)) return {0, 0, std::numeric_limits<double>::infinity()};
  const double s1 = std::sqrt(x.hi);
#ifdef __FMA__
  const double t = __builtin_fma(-s1, s1, x.hi);
#else
  const DW p = two_prod(s1, s1);
  const double t = (x.hi - p.hi) - p.lo;
#endif
  const double s = t + x.lo;
  const double E = up(std::fabs(s) * 0x1p-52 + x.err);
  const double w = 1 / (2 * s1);
  const double gamma = up(2 * (std::fabs(s) + E) * w * w);
  if (!(gamma <= 0.5)) return {0, 0, std::numeric_limits<double>::infinity()};
  const double delta = s * w;
  const double ad = std::fabs(delta);
  const DW z = fast_two_sum(s1, delta);
  return {z.hi, z.lo, up(up(up(E * w + ad * gamma) * (1 + 2 * gamma)) + ad * 0x1p-51)};
}

// ---------------------------------------------------------------- rounding

// The half-gap of c's two rounding midpoints (the smaller side), exact, for
// a normal c: with 2^e the power of two at or below |c| (c's exponent
// field, significand cleared), the gaps on both sides are ulp = 2^(e − p + 1)
// (p the precision), and the one below is half that when c is a power of
// two; half the smaller gap is 2^(e − p), or 2^(e − p − 1) at a power of two
// — except at the smallest normal, whose neighbour below (the largest
// subnormal) is one ulp away, as far as its neighbour above. By the bits,
// not by nextafter or frexp (library calls, 9% of the filtered sphere's time
// by perf). binary32 and binary64 by one rule, formed in double (for f32,
// 2^-151 is not a float; the f64 callers keep |c| ≥ 2^-1000, where every
// result is a double): U the bits' type, `half` 2^-p. `away`: the
// half-gap on the side away from zero (c − pred or succ − c, whichever moves
// away from 0, halved), which at a power of two is twice the other (the
// binade above is twice as coarse).
template <class F, class U, U kExponent, U kSignificand, U kMinNormal>
double ieee_half_gap(F c, double half, bool away) {
  U b;
  std::memcpy(&b, &c, sizeof b);
  const U e = b & kExponent;
  F pw;
  std::memcpy(&pw, &e, sizeof pw);
  const bool uniform = (b & kSignificand) || away || e == kMinNormal;
  return static_cast<double>(pw) * (uniform ? half : half / 2);
}
inline double f64_half_gap(double c, bool away) {
  return ieee_half_gap<double, std::uint64_t, 0x7ff0000000000000ULL, 0x000fffffffffffffULL, 0x0010000000000000ULL>(
      c, 0x1p-53, away);
}
inline double f32_half_gap(float c, bool away) {
  return ieee_half_gap<float, std::uint32_t, 0x7f800000U, 0x007fffffU, 0x00800000U>(c, 0x1p-24, away);
}
inline double half_gap(double c) { return f64_half_gap(c, false); }
inline double half_gap_away(double c) { return f64_half_gap(c, true); }
inline double half_gap(float c) { return f32_half_gap(c, false); }
inline double half_gap_away(float c) { return f32_half_gap(c, true); }
// x87 extended: a 64-bit significand with its leading bit explicit, then 15
// bits of exponent and the sign.
inline long double x87_half_gap(long double c, bool away) {
  unsigned char raw[sizeof(long double)] = {};
  std::memcpy(raw, &c, 10);
  std::uint64_t m;
  std::uint16_t se;
  std::memcpy(&m, raw, 8);
  std::memcpy(&se, raw + 8, 2);
  unsigned char pw[sizeof(long double)] = {};
  const std::uint64_t lead = 1ULL << 63;
  const std::uint16_t ex = se & 0x7fff;
  std::memcpy(pw, &lead, 8);
  std::memcpy(pw + 8, &ex, 2);
  long double p;
  std::memcpy(&p, pw, sizeof p);
  return m != lead || away ? p * 0x1p-64L : p * 0x1p-65L;
}
inline long double half_gap(long double c) { return x87_half_gap(c, false); }
inline long double half_gap_away(long double c) { return x87_half_gap(c, true); }

// The candidate c is RN(x) when x − c lies strictly between the two
// midpoints around c: −g_toward < x − c < g_away in the direction away from
// zero, where g_away = half_gap_away(c) and g_toward = half_gap(c) (they
// differ at a power of two, where the gap above in magnitude is twice the
// gap below). With r the residual v − c rounded once (|r_true| ≤
// |r| (1 + 2^-51), its sign exact) and err the enclosure's radius: when r
// points away from zero, x − c ≤ |r_true| + err < g_away and x − c ≥
// −err > −g_toward; when it points toward zero (or is 0), the same with
// the sides exchanged — and g_toward ≤ g_away.
// T is the working type of r and the bound: double (f32 and f64 candidates:
// r rounds once, relative 2^-53, the bound's sums within up()) or long
// double (f80: relative 2^-64, each rounding a factor ≤ 1 + 2^-64, covered
// by 1 + 2^-62 on r and 1 + 2^-60 on the sum).
template <class T>
bool proven_nearest(T r, bool c_positive, T err, T g_toward, T g_away) {
  constexpr bool x87 = sizeof(T) > sizeof(double);
  const T r_factor = x87 ? 1 + 0x1p-62L : 1 + 0x1p-51, sum_factor = x87 ? 1 + 0x1p-60L : 0x1.0000000000008p0;
  const bool away = r != 0 && (r > 0) == c_positive;
  return (std::fabs(r) * r_factor + err) * sum_factor < (away ? g_away : g_toward) && err * sum_factor < g_toward;
}

// RN_F(x) when the enclosure proves it; false otherwise. The candidate must
// be a normal number of F not at ±max.
template <class F>
bool round(const BV& x, F& out);

template <>
inline bool round<double>(const BV& x, double& out) {
  const double c = x.hi + x.lo;
  const double a = std::fabs(c);
  if (!(a >= 0x1p-1000) || a >= 0x1p+1020) return false;
  const double r = (x.hi - c) + x.lo;
  if (!proven_nearest<double>(r, c > 0, x.err, half_gap(c), half_gap_away(c))) return false;
  out = c;
  return true;
}
// binary32 over its whole range (f32 coefficients' roots reach 2^±250):
//  - overflow: every real ≥ 2^128 − 2^103 (FLT_MAX plus half its ulp; the
//    tie rounds to the even 2^128, which overflows) rounds to ±∞, proven
//    when the enclosure's lower bound (|v|(1 − 2^-50) − up(err))(1 − 2^-52)
//    exceeds it (v = fl(hi + lo) is within u|v| of hi + lo; up() and the
//    last factor cover the bound's own three roundings); nearer, undecided;
//  - a normal candidate c = RN_32(v) (|c| ≥ 2^-126): the half-gap test, the
//    gaps in double (f32_half_gap); the gap above FLT_MAX is its half-ulp to
//    the overflow threshold, as for any other c;
//  - a subnormal or zero candidate (|c| < 2^-126): the grid is uniform
//    there, 2^-149, so both half-gaps are 2^-150; a zero candidate is ±0 by
//    the sign of x, which must be decided (RN keeps the sign).
// In each case r = (hi − c) + lo with hi − c exact: for c normal by
// Sterbenz (c within a factor 2 of hi); for c subnormal both are multiples
// of ulp(hi) (or of 2^-1074) and the difference is below 2^-149, so it
// holds at most 53 bits; for c = 0 it is hi itself.
template <>
inline bool round<float>(const BV& x, float& out) {
  const double v = x.hi + x.lo;
  if (!std::isfinite(v)) return false;
  if (std::fabs(v) >= 0x1p127 && (std::fabs(v) * (1 - 0x1p-50) - up(x.err)) * (1 - 0x1p-52) > 0x1.ffffffp127) {
    out = v > 0 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
    return true;
  }
  const float c = static_cast<float>(v);
  if (std::isinf(c)) return false;  // near the overflow threshold: undecided
  const double cd = static_cast<double>(c);
  const double r = (x.hi - cd) + x.lo;
  if (std::fabs(cd) >= 0x1p-126) {
    if (!proven_nearest<double>(r, c > 0, x.err, half_gap(c), half_gap_away(c))) return false;
    out = c;
    return true;
  }
  if (!proven_nearest<double>(r, c > 0, x.err, 0x1p-150, 0x1p-150)) return false;
  if (c != 0) {
    out = c;
    return true;
  }
  const int sx = sign(x);
  if (sx == 2) return false;
  out = sx < 0 ? -0.0f : 0.0f;
  return true;
}
// RN_64(x), the 64-bit (x87) rounding, as the exact sum c = hi + l of two
// doubles, without the x87 unit (its loads and stores of 10-byte values
// were most of an f80 rounding's cost): hi's binade [2^E, 2^(E+1)) has the
// 64-bit grid g = 2^(E−63), so the candidate is hi + RN_g(lo), lo rounded
// to a multiple of g by the classic shift (lo + C) − C, C = 1.5·2^52 g
// (|lo| ≤ ulp(hi)/2 = 2^10 g ≪ 2^51 g: the sum's ulp is g, and both
// operations are exact but the one rounding to the grid). The residual
// r = lo − l is exact (Sterbenz, or l = 0), and c, within ulp(hi)/2 of hi
// with hi not a power of two, stays in hi's binade, where both half-gaps
// are g/2: RN_64(x) = c when |r| + err < g/2 (proven_nearest's test with
// exact r). A power-of-two hi (the binade below is twice as fine) and the
// range's ends: false, undecided here (round<long double> then takes the
// x87 path).
inline bool round64_dw(const BV& x, double& hi, double& l) {
  std::uint64_t b;
  std::memcpy(&b, &x.hi, sizeof b);
  const std::uint64_t field = b & 0x7ff0000000000000ULL;
  if ((b & 0x000fffffffffffffULL) == 0 || field < 0x0170000000000000ULL || field >= 0x7fb0000000000000ULL)
    return false;  // a power of two, |hi| < 2^-1000 or ≥ 2^1020
  double pw;
  std::memcpy(&pw, &field, sizeof pw);  // 2^E
  if (!(std::fabs(x.lo) <= pw * 0x1p-53)) return false;  // not a normalised pair (|lo| ≤ ulp(hi)/2)
  const double g = pw * 0x1p-63, C = pw * 0x1.8p-11;
  const double lo = (x.lo + C) - C;
  if (!(up(std::fabs(x.lo - lo) + x.err) < g / 2)) return false;
  hi = x.hi, l = lo;
  return true;
}
template <>
inline bool round<long double>(const BV& x, long double& out) {
  double h, l;
  if (round64_dw(x, h, l)) {
    out = static_cast<long double>(h) + static_cast<long double>(l);  // exact: c has 64 bits
    return true;
  }
  const long double c = static_cast<long double>(x.hi) + static_cast<long double>(x.lo);
  const long double a = std::fabs(c);
  if (!(a >= 0x1p-1000L) || a >= 0x1p+1020L) return false;
  const long double r = (static_cast<long double>(x.hi) - c) + static_cast<long double>(x.lo);
  if (!proven_nearest<long double>(r, c > 0, x.err, half_gap(c), half_gap_away(c))) return false;
  out = c;
  return true;
}

// A double: the error-free zero as +0, else round<double>.
inline bool round_d(const BV& x, double& out) {
  if (x.hi == 0 && x.lo == 0 && x.err == 0) {
    out = 0.0;
    return true;
  }
  return round<double>(x, out);
}

// Every requested format, or false. The error-free zero is +0.
inline bool round_all(const BV& x, unsigned formats, Rounded& out) {
  if (x.hi == 0 && x.lo == 0 && x.err == 0) {
    if (formats & kF32) out.f32 = 0.0f;
    if (formats & kF64) out.f64 = 0.0;
    if (formats & kF80) out.f80 = 0.0L;
    return true;
  }
  if ((formats & kF32) && !round<float>(x, out.f32)) return false;
  if ((formats & kF64) && !round<double>(x, out.f64)) return false;
  if ((formats & kF80) && !round<long double>(x, out.f80)) return false;
  return true;
}

// log2(x / y) as detail::log2_ratio reports it (the quotient correctly
// rounded to 64 bits, its significand then to 53, e + log2(m)), from the
// quotient's enclosure; false if its 64-bit rounding is not proven.
inline bool log2_ratio(const BV& x, const BV& y, double& out) {
  const BV quotient = div(x, y);
  // The quotient's 64-bit rounding as hi + l (round64_dw), then to 53 bits
  // as detail::log2_ratio's conversion of m rounds it: fl(hi + l), ties to
  // even as there; m and e by the bits (m = d 2^-(E+1) for d's binade 2^E).
  double h, l;
  if (round64_dw(quotient, h, l)) {
    const double d = h + l;
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    const int e = static_cast<int>((b >> 52) & 0x7ff) - 1022;
    b = (b & 0x800fffffffffffffULL) | (1022ULL << 52);
    double m;
    std::memcpy(&m, &b, sizeof m);
    out = static_cast<double>(e) + std::log2(m);
    return true;
  }
  long double q;
  if (!round<long double>(quotient, q)) return false;
  // frexp by the bits (q normal: round<> proved it): q = m 2^e, m in [0.5, 1),
  // e the exponent field − 16382, m the significand under the field 16382.
  unsigned char raw[sizeof(long double)] = {};
  std::memcpy(raw, &q, 10);
  std::uint16_t se;
  std::memcpy(&se, raw + 8, 2);
  const int e = static_cast<int>(se & 0x7fff) - 16382;
  se = static_cast<std::uint16_t>((se & 0x8000) | 16382);
  std::memcpy(raw + 8, &se, 2);
  long double m;
  std::memcpy(&m, raw, sizeof m);
  out = static_cast<double>(e) + std::log2(static_cast<double>(m));
  return true;
}

// detail::sum_cancellation of n terms and their sum: log2(max |term| /
// |sum|), ≥ 0; 0 when every term is 0, +inf when the sum is (an error-free
// zero); false where a sign, the largest term or the rounding is unproven.
inline bool max_cancellation(const BV* const* terms, const int* n, const BV* const* sums, int groups, double& out);
inline bool sum_cancellation(const BV* terms, int n, const BV& sum, double& out) {
  const BV* s = &sum;
  return max_cancellation(&terms, &n, &s, 1, out);
}

// ---------------------------------------------------------------- exact signs by expansions
//
// Where a bounded value's sign is undecided because the exact value may be
// 0 (a ray exactly through a mesh edge: its Plücker side product is 0), the
// sign of a polynomial in the inputs can still be had in floating point, as
// Shewchuk's predicates have it ("Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", Discrete Comput. Geom.
// 18, 1997): every monomial made an exact sum of doubles by 2Prod (a
// product of k doubles is 2^(k−1) of them), and the monomials added one by
// one into a nonoverlapping expansion by GROW-EXPANSION with zero
// elimination (its theorem 10, round to nearest with ties to even, no
// overflow or underflow: the range above, where every 2Prod of degree ≤ 4
// stays normal). The expansion's value is the exact sum; its components
// increase in magnitude and do not overlap, so its sign is its largest
// (last) component's, and the sum is 0 exactly when no component is left.
// No bound, nothing unproven: these signs are exact, and answer 0 too.
struct Expansion {
  static constexpr int kCapacity = 128;
  double e[kCapacity];
  int n = 0;
  bool overflow = false;  // more terms than kCapacity (never for the callers' ≤ 96): the sign is then unknown
  // e += b: GROW-EXPANSION in place (component i is read before any write
  // at k ≤ i).
  [[gnu::always_inline]] void add(double b) {
    if (b == 0) return;
    double q = b;
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const DW s = two_sum(q, e[i]);
      q = s.hi;
      if (s.lo != 0) e[k++] = s.lo;
    }
    if (q != 0) {
      if (k == kCapacity) {
        overflow = true;
        return;
      }
      e[k++] = q;
    }
    n = k;
  }
  // += x y and += x y z, exactly.
  void add_product(double x, double y) {
    const DW p = two_prod(x, y);
    add(p.lo), add(p.hi);
  }
  void add_product(double x, double y, double z) {
    const DW p = two_prod(x, y);
    add_product(p.lo, z), add_product(p.hi, z);
  }
  // −1, 0, +1; 2 only on overflow.
  int sign() const {
    if (overflow) return 2;
    return n == 0 ? 0 : e[n - 1] > 0 ? 1 : -1;
  }
  // Shewchuk's COMPRESS (the paper's section 2.8), in place: the same value
  // in as few components as his two sweeps of Fast2Sum leave — nonoverlapping,
  // increasing, the largest within an ulp of the sum, so that a value of b
  // bits' span takes about b/53 components (GROW-EXPANSION may leave many
  // sparse ones).
  void compress() {
    if (n < 2) return;
    double g[kCapacity];
    int bottom = n - 1;
    double Q = e[n - 1];
    for (int i = n - 2; i >= 0; --i) {
      const DW s = fast_two_sum(Q, e[i]);
      if (s.lo != 0) {
        g[bottom--] = s.hi;
        Q = s.lo;
      } else {
        Q = s.hi;
      }
    }
    g[bottom] = Q;
    int top = 0;
    for (int i = bottom + 1; i < n; ++i) {
      const DW s = fast_two_sum(g[i], Q);
      Q = s.hi;
      if (s.lo != 0) e[top++] = s.lo;
    }
    e[top++] = Q;
    n = top;
  }
};

// ---------------------------------------------------------------- rounding by exact comparison
//
// Where the enclosure of a value x straddles a rounding midpoint (x exactly
// a tie, or within the enclosure's radius of one), RN_F(x) still follows
// from one exact comparison of x with that midpoint, as a correctly rounded
// library's accurate path has it: below it rounds down, above up, on it to
// the even neighbour. `compare(m, k)` gives sign(x − M) exactly for the
// midpoint M = m[0] + … + m[k−1] (k ≤ 3 doubles, which hold any midpoint of
// f32, f64 or f80 exactly); the caller has x exactly (an expansion). The
// enclosure must hold at most one midpoint: its radius below the smaller
// half-gap around the candidate c = RN_F(v). Candidates within 2^±300 only
// (false otherwise), so that the midpoints' products stay in the range of
// the callers' expansions.
template <class F>
bool neighbour_is_even(F c, F other);
template <>
inline bool neighbour_is_even<double>(double, double other) {
  std::uint64_t b;
  std::memcpy(&b, &other, sizeof b);
  return (b & 1) == 0;
}
template <>
inline bool neighbour_is_even<float>(float, float other) {
  std::uint32_t b;
  std::memcpy(&b, &other, sizeof b);
  return (b & 1) == 0;
}
template <>
inline bool neighbour_is_even<long double>(long double, long double other) {
  std::uint64_t m;
  std::memcpy(&m, &other, 8);  // the x87 significand, its last bit the unit
  return (m & 1) == 0;
}
// F's candidate and its two midpoints, each as up to three doubles.
template <class F, class Compare>
bool round_by_midpoint(const BV& x, Compare compare, F& out) {
  if (!std::isfinite(x.hi) || !std::isfinite(x.err)) return false;
  F c;
  if constexpr (sizeof(F) > sizeof(double))
    c = static_cast<long double>(x.hi) + static_cast<long double>(x.lo);
  else
    c = static_cast<F>(x.hi + x.lo);  // f32: a double rounding, but only the candidate: the test below decides
  const long double a = std::fabs(static_cast<long double>(c));
  if (!(a >= 0x1p-300L) || a >= 0x1p+300L) return false;
  // The half-gaps below and above c (in value), exact: toward zero and away
  // from it swap with c's sign.
  const auto toward = static_cast<long double>(half_gap(c)), away = static_cast<long double>(half_gap_away(c));
  const long double below = c > 0 ? toward : away, above = c > 0 ? away : toward;
  if (!(static_cast<long double>(x.err) * (1 + 0x1p-60L) < std::min(below, above))) return false;
  // M = c ± gap as doubles: c itself in one or two (an f80 c has 64 bits),
  // the gap a power of two.
  auto midpoint_sign = [&](long double gap) {
    double m[3];
    m[0] = static_cast<double>(c);
    m[1] = static_cast<double>(static_cast<long double>(c) - static_cast<long double>(m[0]));  // exact
    m[2] = static_cast<double>(gap);                                                           // exact
    return compare(m, 3);
  };
  const int lo_side = midpoint_sign(-below), hi_side = midpoint_sign(above);
  if (lo_side == 2 || hi_side == 2) return false;
  if (lo_side > 0 && hi_side < 0) {
    out = c;
  } else if (lo_side <= 0) {
    const F pred = std::nextafter(c, -std::numeric_limits<F>::infinity());
    out = lo_side < 0 || neighbour_is_even(c, pred) ? pred : c;
  } else {
    const F succ = std::nextafter(c, std::numeric_limits<F>::infinity());
    out = hi_side > 0 || neighbour_is_even(c, succ) ? succ : c;
  }
  return true;
}
// Every requested format: the bounded rounding where it proves it, the
// comparison where not.
template <class Compare>
bool round_all_exactly(const BV& x, unsigned formats, Compare compare, Rounded& out) {
  if (x.hi == 0 && x.lo == 0 && x.err == 0) return round_all(x, formats, out);
  if ((formats & kF32) && !round<float>(x, out.f32) && !round_by_midpoint<float>(x, compare, out.f32)) return false;
  if ((formats & kF64) && !round<double>(x, out.f64) && !round_by_midpoint<double>(x, compare, out.f64)) return false;
  if ((formats & kF80) && !round<long double>(x, out.f80) && !round_by_midpoint<long double>(x, compare, out.f80))
    return false;
  return true;
}

// ---------------------------------------------------------------- exact values as bounded ones

// An expansion's value as a bounded value, its error relative to the value
// (distilled_sum of the components: nonoverlapping components may still lie
// close in magnitude, so the largest two alone can be far from the sum).
inline BV bounded(const Expansion& x) {
  if (x.n == 0) return exact(0);
  if (x.n == 1) return exact(x.e[0]);
  double p[Expansion::kCapacity];
  std::copy(x.e, x.e + x.n, p);
  return distilled_sum(p, x.n);
}
// sx x + sy y (sx, sy = ±1) of two expansions, exactly.
inline Expansion combined(const Expansion& x, int sx, const Expansion& y, int sy) {
  Expansion r;
  for (int i = 0; i < x.n; ++i) r.add(sx * x.e[i]);
  for (int i = 0; i < y.n; ++i) r.add(sy * y.e[i]);
  r.overflow = r.overflow || x.overflow || y.overflow;
  return r;
}
// x y of two expansions, exactly (every pair of components by 2Prod).
inline Expansion product(const Expansion& x, const Expansion& y) {
  Expansion r;
  for (int i = 0; i < x.n; ++i)
    for (int j = 0; j < y.n; ++j) r.add_product(x.e[i], y.e[j]);
  r.overflow = r.overflow || x.overflow || y.overflow;
  return r;
}
// sign(x / y − M) exactly, for expansions x, y (y ≠ 0) and M a sum of k
// doubles: sign(x − M y) sign(y) (round_by_midpoint's comparison).
inline auto ratio_comparison(const Expansion& x, const Expansion& y) {
  return [&x, &y](const double* m, int k) {
    Expansion e = x;
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < y.n; ++i) e.add_product(-m[j], y.e[i]);
    const int s = e.sign(), sy = y.sign();
    return s == 2 || sy == 2 ? 2 : s * sy;
  };
}
// x / y rounded to double (the error-free zero as +0), by the bounded
// quotient or the exact comparison.
inline bool round_ratio_d(const Expansion& x, const Expansion& y, double& out) {
  if (x.overflow || y.overflow) return false;
  const BV q = div(bounded(x), bounded(y));
  return round_d(q, out) || round_by_midpoint<double>(q, ratio_comparison(x, y), out);
}
// max_cancellation on exact terms and sums: each group's largest |term| by
// exact comparisons (terms of equal magnitude, which symmetric inputs have,
// leave bounded values undecided), then the same log2 of its ratio to the
// sum; +inf for a sum exactly 0, 0 for a group of zero terms. Group g is
// terms[g][0..n[g]) and *sums[g].
inline bool exact_cancellation(const Expansion* const* terms, const int* n, const Expansion* const* sums, int groups,
                               double& out) {
  double best = 0;
  for (int g = 0; g < groups; ++g) {
    int big = -1, sbig = 0;
    for (int i = 0; i < n[g]; ++i) {
      const int st = terms[g][i].sign();
      if (st == 2) return false;
      if (st == 0) continue;
      const int c = big < 0 ? 1 : combined(terms[g][i], st, terms[g][big], -sbig).sign();
      if (c == 2) return false;
      if (c > 0) big = i, sbig = st;
    }
    if (big < 0) continue;
    const int ss = sums[g]->sign();
    if (ss == 2) return false;
    if (ss == 0) {
      out = std::numeric_limits<double>::infinity();
      return true;
    }
    double bits = 0;
    if (!log2_ratio(abs(bounded(terms[g][big])), abs(bounded(*sums[g])), bits)) return false;
    best = std::max(best, bits);
  }
  out = std::max(0.0, best);
  return true;
}

// ---------------------------------------------------------------- a sphere near tangency

// Δ' = a r² − |f × d|² and |f × d|² of a sphere, bounded to some 2^-100
// of Δ' plus 2^-130 of a r², where double-word leaves 2^-104 a r² (near
// tangency Δ' is a small fraction g of a r², and its figures need Δ' to
// ~2^-70 of itself). Each component C = f_j d_k − f_k d_j is the exact sum
// of eight doubles (four 2Prods, f = fh + fl exactly), grown into a
// nonoverlapping expansion and compressed (Expansion, above); its three largest
// components H, L, M (|L| < 2^-52 |H|, |M| < 2^-52 |L|) and the rest R,
// |R| ≤ ρ = the others' absolute sum (rounded up), give
//   C² = H² + 2HL + L² + 2HM + [2LM + M² + (2(H + L + M) + R) R],
// the first four exactly (2Prods, eight doubles) and the bracket at most
// 2|L||M| + M² + (2(|H| + |L| + |M|) + ρ) ρ, added to the bound. a r² =
// Σ d_i² r² exactly (each d_i² a 2Prod, times r²'s two parts: eight
// doubles). Δ' is then the distilled sum of those 48 doubles (a r²'s 24,
// the squares' 24 negated; distilled_sum_many, three passes) plus the
// brackets' bound; |f × d|² likewise from the 24, where asked for (the
// figures need it only on a line near the centre). False if a bound is not
// finite. Where the result still cannot prove a figure, the caller's exact
// expansion does.
// Component i of f × d exactly, for f held exactly as hi + lo (a 2Sum of
// o − centre): f_j d_k − f_k d_j, the expansion of its four 2Prods.
inline Expansion cross_component(const BV f[3], const double d[3], int i) {
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  Expansion c;
  c.add_product(f[j].hi, d[k]), c.add_product(f[j].lo, d[k]);
  c.add_product(-f[k].hi, d[j]), c.add_product(-f[k].lo, d[j]);
  return c;
}
inline bool sphere_lagrange(const BV f[3], const double d[3], const BV& r2, BV& disc, BV* cross2 = nullptr) {
  double t[48], u[24];
  int n = 0, m = 0;
  double rest = 0;
  for (int i = 0; i < 3; ++i) {
    Expansion c = cross_component(f, d, i);
    c.compress();
    const double H = c.n > 0 ? c.e[c.n - 1] : 0, L = c.n > 1 ? c.e[c.n - 2] : 0, M = c.n > 2 ? c.e[c.n - 3] : 0;
    double rho = 0;
    for (int q = 0; q + 3 < c.n; ++q) rho += std::fabs(c.e[q]);
    rho = up(rho);
    const double aH = std::fabs(H), aL = std::fabs(L), aM = std::fabs(M);
    rest += up(up(2 * aL * aM + aM * aM) + up((2 * (aH + aL + aM) + rho) * rho));
    const DW hh = two_prod(H, H), hl = two_prod(2 * H, L), ll = two_prod(L, L), hm = two_prod(2 * H, M);
    for (double x : {hh.hi, hh.lo, hl.hi, hl.lo, ll.hi, ll.lo, hm.hi, hm.lo}) u[m++] = x, t[n++] = -x;
    const DW di2 = two_prod(d[i], d[i]);
    for (double x : {di2.hi, di2.lo})
      for (double y : {r2.hi, r2.lo}) {
        const DW q = two_prod(x, y);
        t[n++] = q.hi, t[n++] = q.lo;
      }
  }
  rest = up(rest);
  disc = distilled_sum_many(t, n, 3);
  disc.err = up(disc.err + rest);
  if (!cross2) return std::isfinite(disc.err);
  *cross2 = distilled_sum_many(u, m, 2);
  cross2->err = up(cross2->err + rest);
  return std::isfinite(disc.err) && std::isfinite(cross2->err);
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
struct Quick {
  double q = 0, rad = std::numeric_limits<double>::infinity();
  bool ok = false;
};
inline Quick quick_div(const BV& x, const BV& y) {
  Quick r;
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
  r.rad = up(std::fabs(r.q) * up((a + b + 0x1p-52) * (1 + 0x1p-8)));
  r.ok = std::isfinite(r.rad);
  return r;
}
// The sign of x − y for two quick quotients when their enclosures are
// disjoint: d = fl(q_x − q_y) is within u of the difference of the q's, so
// |q_x − q_y| ≥ |d| (1 − 2^-50); 2 when they overlap (or either failed).
inline int quick_compare(const Quick& x, const Quick& y) {
  if (!x.ok || !y.ok) return 2;
  const double d = x.q - y.q;
  if (std::fabs(d) * (1 - 0x1p-50) > up(x.rad + y.rad)) return d > 0 ? 1 : -1;
  return 2;
}

// The largest of several sum_cancellation figures (a plane's numerator and
// denominator, say), computing the logarithm only for the ratios that may
// be the largest: the figure is a nondecreasing function of the ratio
// max |term| / |sum| (rounded to 64 bits, then to 53, then log2: each step
// monotone), so a ratio proven smaller than another cannot give a larger
// figure. Group i is terms[i] (n[i] of them) and sums[i]. False where a
// sign, a largest term or a needed rounding is unproven.
inline bool max_cancellation(const BV* const* terms, const int* n, const BV* const* sums, int groups, double& out) {
  constexpr int kMax = 4;
  if (groups > kMax) return false;
  BV big[kMax], den[kMax];
  Quick ratio[kMax];
  bool live[kMax] = {};
  out = 0;
  for (int g = 0; g < groups; ++g) {
    BV b = exact(0);
    for (int i = 0; i < n[g]; ++i) {
      const int st = sign(terms[g][i]);
      if (st == 2) return false;
      if (st == 0) continue;
      const BV a = abs(terms[g][i]);
      const int c = sign(b.hi == 0 && b.err == 0 ? a : sub(a, b));
      if (c == 2) return false;
      if (c > 0) b = a;
    }
    if (b.hi == 0) continue;  // every term 0: the figure 0
    const int ss = sign(*sums[g]);
    if (ss == 2) return false;
    if (ss == 0) {  // an error-free zero sum: +inf, the largest possible
      out = std::numeric_limits<double>::infinity();
      return true;
    }
    big[g] = b, den[g] = abs(*sums[g]);
    ratio[g] = quick_div(big[g], den[g]);
    live[g] = true;
  }
  double best = 0;
  for (int g = 0; g < groups; ++g) {
    if (!live[g]) continue;
    bool smaller = false;  // proven below another live ratio
    for (int h = 0; h < groups && !smaller; ++h)
      smaller = h != g && live[h] && quick_compare(ratio[g], ratio[h]) < 0;
    if (smaller) continue;
    double bits = 0;
    if (!log2_ratio(big[g], den[g], bits)) return false;
    best = std::max(best, bits);
  }
  out = std::max(0.0, best);
  return true;
}
// Two groups, as most callers have (a numerator and a denominator).
inline bool max_cancellation(const BV* t0, int n0, const BV& s0, const BV* t1, int n1, const BV& s1, double& out) {
  const BV* terms[2] = {t0, t1};
  const int n[2] = {n0, n1};
  const BV* sums[2] = {&s0, &s1};
  return max_cancellation(terms, n, sums, 2, out);
}

}  // namespace graze::exact::filter
