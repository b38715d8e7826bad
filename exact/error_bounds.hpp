// exact/error_bounds.hpp — the floating-point error bounds of the exact
// oracle's filters, derived here in one place (Higham's standard model:
// fl(a op b) = (a op b)(1 + δ), |δ| ≤ u = 2^-53, no underflow).
#pragma once

namespace graze::exact::bounds {

inline constexpr double kUnitRoundoff = 0x1p-53;

// γ_n = n u / (1 − n u): a quantity computed through n roundings lies within
// γ_n |exact| of its exact value (Higham, Accuracy and Stability of
// Numerical Algorithms, lemma 3.1).
constexpr double gamma(int n) { return n * kUnitRoundoff / (1 - n * kUnitRoundoff); }

// ---- The mesh cull's Plücker side product (exact/mesh_sides.hpp)
//
// The side of the line (d, m = o × d) against the edge v → w is
//   s = d·(v × w) + m·(w − v),
// a sum of degree-3 monomials. Computed in double as written, a monomial of
// d·(v × w) passes through 6 roundings (2 in the cross product, 1 product,
// 2 in the dot's sums, 1 in the final sum), one of m·(w − v) through 7 (2 in
// m, 1 in w − v, 1 product, 2 sums, 1 final): |s_computed − s| ≤ γ7 M, with
// M = Σ |monomials|. M computed in double (positive terms, 7 roundings) is
// at least M (1 − γ7). So |s_computed − s| ≤ γ7 / (1 − γ7) · M_computed, and
// one more rounding forms the bound's product.
inline constexpr int kPluckerSideRoundings = 7;
inline constexpr double kPluckerSideRelative = 0x1p-49;  // 16 u
static_assert(kPluckerSideRelative >= gamma(kPluckerSideRoundings) / (1 - gamma(kPluckerSideRoundings)) *
                                          (1 + kUnitRoundoff),
              "the cull's relative bound must cover gamma(7) / (1 - gamma(7)), rounded");
// The standard model needs no underflow. With every input 0 or within
// 2^±300 (the cull's range check), every nonzero product of the expansion is
// above 2^-1010 and normal; this absolute term is a guard beyond that proof.
inline constexpr double kPluckerSideAbsolute = 0x1p-1010;

constexpr double plucker_side_bound(double monomial_sum) {
  return kPluckerSideRelative * monomial_sum + kPluckerSideAbsolute;
}

// ---- The mesh's degeneracy filter (exact/mesh_sides.hpp)
//
// A triangle is degenerate iff c = (v1 − v0) × (v2 − v0) = 0 exactly. In
// double, each component a_y b_z − a_z b_y (a = v1 − v0, b = v2 − v0) goes
// through 4 roundings per monomial (the two differences, the product, the
// final difference): |c̃ − c| ≤ γ4 (|a_y b_z| + |a_z b_y|) (Higham, lemma
// 3.3), and the magnitude computed from the rounded factors, M̃ (3 roundings
// more), is at least (1 − γ4)(1 − γ3) of the exact one. So a component with
// |c̃| > γ4 / ((1 − γ4)(1 − γ3)) · M̃ (rounded up) is nonzero: the triangle is
// proven nondegenerate. Same range check as the cull (every input 0 or
// within 2^±300: no overflow, no underflow of a nonzero product).
inline constexpr int kCrossRoundings = 4;
inline constexpr double kCrossRelative = 0x1p-49;  // 16 u
static_assert(kCrossRelative >= gamma(kCrossRoundings) / ((1 - gamma(kCrossRoundings)) * (1 - gamma(3))) *
                                    (1 + kUnitRoundoff),
              "the degeneracy filter's relative bound must cover gamma(4) / ((1 - gamma(4))(1 - gamma(3))), rounded");

}  // namespace graze::exact::bounds
