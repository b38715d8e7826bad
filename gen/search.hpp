// gen/search.hpp — search beyond sampling, and shrinking.
//
// search: an error-maximising search. It starts from generator samples and
// mutates the best cases' inputs (ulp steps, bit flips, exponent moves,
// copies between coordinates), keeping a small elite, climbing either on bits
// of error or on closeness to a wrong verdict (the exact grazing parameter).
// shrink: reduces a failing case to a simpler one (fewer significant bits,
// smaller exponents, rounder coordinates) that fails the same way.
// Both are deterministic for a given seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gen/generators.hpp"
#include "src/case.hpp"
#include "src/judgement.hpp"
#include "src/routines.hpp"

namespace graze::gen {

enum class Objective { bits, misclassify };

struct Scored {
  Case c;
  double score = -1;  // −1: invalid
  Outcome outcome;
};

// The score of a case for a routine: bits — its bits of error (a
// misclassification scores the format's width + 1); misclassify — 1000 for a
// misclassification, else −log2 |grazing| (0 to 60: closer to the boundary
// scores higher). Boundary and invalid cases score −1 (they cannot fail).
Scored score(const Case& c, const Routine& r, Objective obj);

struct SearchResult {
  Scored best;
  std::uint64_t evaluations = 0;
  std::vector<std::pair<std::uint64_t, double>> trace;  // (evaluations, best score) at each improvement
};

SearchResult search(const Routine& r, const Generator& g, std::uint64_t seed, std::uint64_t budget, Objective obj);
// The baseline: the same budget spent on the generator's own samples.
SearchResult sample(const Routine& r, const Generator& g, std::uint64_t seed, std::uint64_t budget, Objective obj);

// The complexity the shrinker lowers: over every input number,
// significant bits + |binary exponent| (0 for 0).
double complexity(const Case& c);

struct ShrinkResult {
  Case shrunk;
  std::string failure;  // "false_hit", "false_miss", "wrong_root", "crack", or "bits>=B"
  double before = 0, after = 0;  // complexity
  std::uint64_t evaluations = 0;
  bool failed_initially = false;
};
// min_bits: for a case that is not misclassified, "fails" means bits of
// error ≥ min_bits (default: half the case's own bits, at least 1).
ShrinkResult shrink(const Case& c, const Routine& r, double min_bits = -1);

}  // namespace graze::gen
