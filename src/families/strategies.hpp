// src/families/strategies.hpp — modelling transforms as a dimension over
// every ray family: each routine under each strategy renderers use.
//
// For a case without a transform a routine is what it always was, and its
// strategy variants do not apply. For a transformed case (the object in
// model space, the ray in world space):
//   VARIANT                       model space: the ray by M⁻¹ computed in T
//                                 (Cramer's rule), the direction not
//                                 renormalised, the routine on the model
//                                 object, the normal by M⁻ᵀ (M⁻¹'s transpose)
//   VARIANT@model-inverse         the same with M⁻¹ given exactly (rounded to
//                                 T), as instancing APIs that store both do
//   VARIANT@model-normalized      the model direction normalised, t rescaled
//                                 by 1/|d'| back to the world ray's t
//   VARIANT@model-normalized-bug  normalised and not rescaled: the classic
//                                 mistake (known bad)
//   VARIANT@normal-matrix         model space, the normal mapped by M itself
//                                 (wrong under a non-uniform scale; known bad)
//   VARIANT@world                 the object carried into world space in T
//                                 (Family::world_view), then the routine and
//                                 the object's own normal there
// Every normal is normalised in T. A pattern selects strategy variants only
// when it names one with '@' (src/routines.cpp): "sphere" is the plain
// routines, "sphere/*@*" every strategy.
#pragma once

#include <cstddef>
#include <vector>

#include "src/routines.hpp"

namespace graze {

// Wraps the family's routines out[first..] (the plain variant becomes the
// model strategy on transformed cases) and appends their strategy variants.
void add_strategies(const Family& f, std::vector<Routine>& out, std::size_t first);
// The strategy suffixes ("@world") and what each does, for `graze list`.
std::vector<std::pair<std::string, std::string>> strategies();

}  // namespace graze
