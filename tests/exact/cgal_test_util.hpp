// Helpers shared by the CGAL cross-check tests.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <mpfr.h>

namespace graze::test {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

// An exact Epeck number correctly rounded to double by MPFR (independent of
// graze's own rounding code).
inline double round_to_double(const K::FT& x) {
  const mpq_class q = CGAL::exact(x);
  mpfr_t m;
  mpfr_init2(m, 53);
  mpfr_set_q(m, q.get_mpq_t(), MPFR_RNDN);
  const double d = mpfr_get_d(m, MPFR_RNDN);
  mpfr_clear(m);
  return d;
}

}  // namespace graze::test
