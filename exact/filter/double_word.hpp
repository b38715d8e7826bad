// exact/filter/double_word.hpp — the inputs' range, and the error-free transformations (2Sum, Fast2Sum, 2Prod) double-word values are built of.
// Part of the filters' toolkit (exact/filter.hpp has the model and the
// proofs' conventions); internal to exact/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace graze::exact::filter {

inline constexpr int kInputRange = 120;  // inputs 0 or within 2^±120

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


}  // namespace graze::exact::filter
