// exact/filter/expansion.hpp — exact signs by floating-point expansions.
// Part of the filters' toolkit (exact/filter.hpp has the model and the
// proofs' conventions); internal to exact/.
#pragma once

#include <cmath>
#include <vector>

#include "exact/filter/double_word.hpp"

namespace graze::exact::filter {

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


}  // namespace graze::exact::filter
