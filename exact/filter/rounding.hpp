// exact/filter/rounding.hpp — bounded values rounded correctly to f32, f64 and f80 where their bound proves it, by exact comparison where an expansion decides, and the cancellation figures.
// Part of the filters' toolkit (exact/filter.hpp has the model and the
// proofs' conventions); internal to exact/.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "exact/oracle.hpp"
#include "exact/filter/bounded.hpp"
#include "exact/filter/expansion.hpp"

namespace graze::exact::filter {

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
  QuickQuotient ratio[kMax];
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
