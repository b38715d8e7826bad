// exact/filter.hpp — internal to exact/: the floating-point filters in front
// of the exact work (Method::filtered). Double-word ("double-double")
// arithmetic with a proven bound on every value's error, exact signs when
// the bound allows, and correct rounding to f32, f64 and f80 when the
// enclosure lies strictly between two rounding midpoints. Whatever the
// filter cannot prove, it says so (false, or sign 2), and the caller goes to
// the exact stage: the filter never guesses.
//
// Header-only, no GMP: plain doubles and long doubles. The toolkit by kind:
// exact/filter/double_word.hpp (the inputs' range, error-free
// transformations), bounded.hpp (bounded values), expansion.hpp (exact signs
// by expansions), rounding.hpp (correct rounding, cancellation figures),
// decisions.hpp (the decisions counted). What one family alone uses lives
// with it (the sphere's Lagrange form in exact/quadric.cpp).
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
//    exact v_x + v_y is at most ρ₊ = 3u²/(1 − 4u) < 3u² + 13u³ (Joldes, Muller, Popescu,
//    "Tight and rigorous error bounds for basic building blocks of
//    double-word arithmetic", ACM TOMS 44(2), 2017, theorem 3.1, algorithm 6).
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

#pragma once

#include "exact/filter/bounded.hpp"
#include "exact/filter/decisions.hpp"
#include "exact/filter/double_word.hpp"
#include "exact/filter/expansion.hpp"
#include "exact/filter/rounding.hpp"
