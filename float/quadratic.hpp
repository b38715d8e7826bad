// float/quadratic.hpp — real roots of a x² + b x + c in floating point.
//
// Every solver is a template on the scalar type T and returns Roots<T>:
// count 0, 1 or 2, roots smaller first. All four "solver" variants share the
// same case analysis (a == 0 is solved as the linear equation b x + c = 0,
// a == b == 0 has no root reported), so that they differ only in the
// numerics of the discriminant and of the root formula — which is what the
// testbed measures. The Herbie expressions quadp/quadm are single expressions
// with no case analysis at all, exactly as benchmarked by Herbie and FPBench.
#pragma once

#include <cmath>
#include <limits>

#include "float/kernels.hpp"

namespace graze::fp {

template <class T>
struct Roots {
  int count = 0;
  T root[2] = {T(0), T(0)};
};

namespace detail {

template <class T>
inline Roots<T> linear_root(T b, T c) {
  Roots<T> r;
  if (b != T(0)) {
    r.count = 1;
    r.root[0] = -c / b;
  }
  return r;
}

template <class T>
inline Roots<T> two(T x, T y) {
  Roots<T> r;
  auto [lo, hi] = ordered(x, y);
  r.count = 2;
  r.root[0] = lo;
  r.root[1] = hi;
  return r;
}

template <class T>
inline Roots<T> one(T x) {
  Roots<T> r;
  r.count = 1;
  r.root[0] = x;
  return r;
}

// Roots from the textbook form x = (−b ± √Δ) / 2a; Δ must be ≥ 0.
template <class T>
inline Roots<T> textbook_from_discriminant(T a, T b, T disc) {
  using std::sqrt;
  if (disc == T(0)) return one(-b / (T(2) * a));
  T s = sqrt(disc);
  return two((-b - s) / (T(2) * a), (-b + s) / (T(2) * a));
}

// Roots from the stable form q = -(b + sign(b)√Δ)/2, x = q/a and c/q.
// Δ must be ≥ 0. q = 0 only when b = 0 and Δ = 0 (then c = 0 too, or Δ
// underflowed): both roots are then -b/2a = 0.
template <class T>
inline Roots<T> stable_from_discriminant(T a, T b, T c, T disc) {
  using std::sqrt;
  if (disc == T(0)) return one(-b / (T(2) * a));
  T q = T(-0.5) * (b + sign_of(b) * sqrt(disc));
  if (q == T(0)) return one(T(0));
  return two(q / a, c / q);
}

}  // namespace detail

// textbook: Δ = b² − 4ac, x = (−b ± √Δ) / 2a. Known to fail: the root of
// smaller magnitude cancels catastrophically when b² ≫ |4ac|; Δ itself
// cancels near a double root; b² overflows for |b| > ~1e154 (double).
template <class T>
inline Roots<T> quadratic_textbook(T a, T b, T c) {
  if (a == T(0)) return detail::linear_root(b, c);
  T disc = b * b - T(4) * a * c;
  if (disc < T(0)) return {};
  return detail::textbook_from_discriminant(a, b, disc);
}

// stable: the naive Δ, then q = −(b + sign(b)√Δ)/2, x = q/a, c/q (Numerical
// Recipes §5.6). Removes the root-formula cancellation; Δ still cancels near a
// double root and overflows as in textbook.
template <class T>
inline Roots<T> quadratic_stable(T a, T b, T c) {
  if (a == T(0)) return detail::linear_root(b, c);
  T disc = b * b - T(4) * a * c;
  if (disc < T(0)) return {};
  return detail::stable_from_discriminant(a, b, c, disc);
}

// fma: Kahan's discriminant b·b − (4a)·c as a difference of products with an
// FMA (accurate to ~1.5 ulp of Δ itself), then the stable roots. Still
// overflows for huge coefficients.
template <class T>
inline Roots<T> quadratic_fma(T a, T b, T c) {
  if (a == T(0)) return detail::linear_root(b, c);
  T disc = difference_of_products(b, b, T(4) * a, c);
  if (disc < T(0)) return {};
  return detail::stable_from_discriminant(a, b, c, disc);
}

// robust: fma's numerics, made safe from overflow and underflow by exact
// power-of-two scaling, as careful libraries do.
//  1. c = 0: the roots are 0 and −b/a, no discriminant needed.
//  2. Substitute x = 2^m y with m ≈ (e_c − e_a)/2 and divide by 2^e_c, so
//     the new a' and c' are of order 1 (exact: powers of two). b' = b_m 2^E
//     is kept as mantissa and exponent, so it never overflows.
//  3. If b' is huge, √Δ' = |b'|√(1 − 4a'c'/b'²) and the roots are formed
//     from b_m with the exponents applied last; otherwise b' is formed and
//     Kahan's FMA discriminant gives the stable roots.
//  4. Back to x by 2^m (exact unless the root is beyond the range of T).
template <class T>
inline Roots<T> quadratic_robust(T a, T b, T c) {
  using std::ilogb;
  using std::scalbn;
  using std::sqrt;
  if (a == T(0)) return detail::linear_root(b, c);
  // Step 1: a zero root.
  if (c == T(0)) {
    if (b == T(0)) return detail::one(T(0));
    return detail::two(T(0), -b / a);
  }
  // Step 2: scale so that a' and c' are O(1).
  const int ea = ilogb(a), ec = ilogb(c);
  const int m = (ec - ea) / 2;  // x = 2^m y
  // a x² + b x + c = a 2^{2m} y² + b 2^m y + c, divided by 2^ec.
  const T as = scalbn(a, 2 * m - ec);
  const T cs = scalbn(c, -ec);
  constexpr int huge_exp = std::numeric_limits<T>::max_exponent / 2 - 2;
  Roots<T> r;
  if (b != T(0) && ilogb(b) + m - ec > huge_exp) {
    // Step 3, huge b': b' = bm 2^E with bm in [1, 2).
    const int eb = ilogb(b);
    const int E = eb + m - ec;
    const T bm = scalbn(b, -eb);
    // k = 1 − 4a'c'/b'², the 2^-2E applied to a product of O(1) values.
    const T k = T(1) - scalbn(T(4) * as * cs / (bm * bm), -2 * E);
    if (k < T(0)) return {};
    const T qm = T(-0.5) * bm * (T(1) + sqrt(k));  // q = qm 2^E
    // y1 = q/a', y2 = c'/q; x = 2^m y: each scaled once, at the end.
    return detail::two(scalbn(qm / as, E + m), scalbn(cs / qm, m - E));
  }
  const T bs = scalbn(b, m - ec);
  const T disc = difference_of_products(bs, bs, T(4) * as, cs);
  if (disc < T(0)) return {};
  r = detail::stable_from_discriminant(as, bs, cs, disc);
  // Step 4: back to x.
  for (int i = 0; i < r.count; ++i) r.root[i] = scalbn(r.root[i], m);
  if (r.count == 2 && r.root[1] < r.root[0]) std::swap(r.root[0], r.root[1]);
  return r;
}

// herbie-quadp: (−b + √(b·b − 4(a·c))) / (2a), exactly as written in the
// Herbie/FPBench quadp benchmark; NaN where the expression is not real.
template <class T>
inline T quadratic_herbie_quadp(T a, T b, T c) {
  using std::sqrt;
  return (-b + sqrt(b * b - T(4) * (a * c))) / (T(2) * a);
}

// herbie-quadm: (−b − √(b·b − 4(a·c))) / (2a), as in FPBench quadm.
template <class T>
inline T quadratic_herbie_quadm(T a, T b, T c) {
  using std::sqrt;
  return (-b - sqrt(b * b - T(4) * (a * c))) / (T(2) * a);
}

}  // namespace graze::fp
