// gen/transforms.hpp — modelling transforms for the ray families' cases:
// the kinds graze sweeps, and the wrapper that puts any ray generator's case
// under one ("sphere/grazing@scale").
//
// A wrapped case keeps the base case's object as its model-space object and
// maps the base ray into world space (o ↦ A o + b, d ↦ A d, each rounded to
// double once): the world scene is then the image of the base scene, up to
// the ray's rounding, and the base generator's aim (a grazing ray, an edge
// 1 ulp off) survives as far as that rounding allows; the exact oracle
// measures what the case really is.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exact/oracle.hpp"
#include "gen/generators.hpp"
#include "gen/rng.hpp"
#include "src/family.hpp"

namespace graze::gen {

enum class TransformKind { identity, rotation, permutation, scale, shear, translate, condition, chain };
// "identity", "rotation", ...; nullopt for an unknown name.
std::optional<TransformKind> transform_kind(std::string_view name);
std::string_view to_string(TransformKind k);
// "identity, rotation, ... or chain", for messages and `graze list`.
std::string transform_kind_names();

struct MadeTransform {
  exact::Affine m{};
  std::string sweep_name;  // empty: the kind sweeps nothing (the base case's sweep is kept)
  double sweep = 0;
};
//  identity     the identity map
//  rotation     a random rotation, its entries rounded to doubles (so not exactly orthogonal)
//  permutation  a signed permutation (exact, orthogonal)
//  scale        diag(2^k, 1, 2^-k) permuted, k in 0..60; sweep log2_scale = k
//  shear        I + s e_i e_jᵀ (i ≠ j), s = ±2^j, j in −10..30; sweep log2_shear = j
//  translate    a rotation, then a translation by 2^k in a random direction,
//               k in 0..60; sweep log2_translation = k
//  condition    R₁ diag(1, 1, 2^-k) R₂ rounded, condition number about 2^k,
//               k in 0..50; sweep log2_condition = k
//  chain        two or three of rotation, scale (k ≤ 20), shear and
//               translate (k ≤ 20) composed in double, as an instance of an
//               instance is; sweep chain_length
MadeTransform make_transform(TransformKind k, Rng& r);

// a ∘ b (first b, then a), each entry rounded once per operation in double.
exact::Affine compose(const exact::Affine& a, const exact::Affine& b);
// A v + b (each component rounded once per operation in double).
Vec3d apply_rounded(const exact::Affine& m, const Vec3d& v, bool translate);

// The base case under M: its ray mapped into world space, M its transform.
// The family must be transformable and its case must have a ray.
Case transformed(const Case& base, const exact::Affine& M);

// "base@kind" as a generator, or nullopt with the reason in error (an
// unknown kind, a base that is not a ray family's generator).
std::optional<Generator> transformed_generator(const std::string& name, std::string& error);

// The transformed generators the audits run: one a ray family, each
// sweeping its transform kind (scale, translation, condition number, ...)
// over a generator that stresses the family. `graze list` prints them.
const std::vector<std::string>& audited_transforms();

}  // namespace graze::gen
