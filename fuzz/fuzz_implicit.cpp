// fuzz/fuzz_implicit.cpp — the implicit family's oracle under libFuzzer.
// Properties: the oracle never gives up (no exception) on a valid torus or
// monomial surface; its roots ≥ 0 come in increasing order with
// multiplicities ≥ 1 and the verdict their first one implies; and every
// root of odd multiplicity is where the exact p(t) changes sign between
// the rounding midpoints around its correctly rounded double.
#include <gmpxx.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "exact/oracle.hpp"
#include "fuzz/harness.hpp"
#include "src/case.hpp"
#include "src/families/implicit.hpp"

namespace {

using namespace graze;
namespace ex = graze::exact;

int sign_of(const std::vector<mpq_class>& p, const mpq_class& t) {
  mpq_class acc = 0;
  for (std::size_t i = p.size(); i-- > 0;) acc = acc * t + p[i];
  return sgn(acc);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graze::fuzz::Bytes in(data, size);
  ImplicitCase c;
  for (double& x : c.ray.o) x = in.real();
  for (double& x : c.ray.d) x = in.real();
  const std::uint8_t kind = in.byte();
  if (kind % 2 == 0) {
    c.shape = ex::ImplicitShape::torus;
    for (double& x : c.center) x = in.real();
    c.axis = in.byte() % 3;
    c.R = in.real();
    c.r = in.real();
  } else {
    const int n = 1 + in.byte() % 6;
    for (int k = 0; k < n; ++k) {
      const std::uint8_t e = in.byte();
      int i = e % 7, j = (e / 7) % 7, l = in.byte() % 7;
      while (i + j + l > 6) (l > 0 ? l : (j > 0 ? j : i))--;
      c.terms.push_back({in.real(), i, j, l});
    }
    c.bound_radius = 1;
  }
  const Case cs = Case::of(c);
  if (!validate(cs).empty()) return 0;
  const std::string what = to_json_line(cs);
  const ex::ImplicitInput input = implicit_input(c);
  ex::ImplicitResult r;
  try {
    r = ex::implicit(input);
  } catch (const std::exception& e) {
    graze::fuzz::check(false, std::string("the implicit oracle threw: ") + e.what() + " on " + what);
  }
  graze::fuzz::check(r.roots.size() == r.multiplicities.size(), "roots and multiplicities differ in number: " + what);
  for (std::size_t i = 1; i < r.roots.size(); ++i)
    graze::fuzz::check(!(r.roots[i].f80 < r.roots[i - 1].f80), "roots out of order: " + what);
  if (r.verdict == ex::RayVerdict::on_surface) return 0;
  graze::fuzz::check(r.has_t == !r.roots.empty(), "a first root without t, or t without roots: " + what);
  if (r.has_t)
    graze::fuzz::check((r.verdict == ex::RayVerdict::hit) == (r.multiplicities[0] % 2 == 1),
                       "the verdict is not the first root's parity: " + what);
  std::vector<mpq_class> p;
  for (const auto& s : ex::implicit_polynomial(input)) p.emplace_back(s);
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    graze::fuzz::check(r.multiplicities[i] >= 1, "a root of multiplicity < 1: " + what);
    const double x = r.roots[i].f64;
    if (r.multiplicities[i] % 2 == 0 || !std::isfinite(x) || std::fabs(x) == std::numeric_limits<double>::max())
      continue;
    // Two roots that round to one double share the interval: skip them;
    // and t = 0 (or the least subnormal), whose interval reaches t < 0,
    // where roots are not listed (a regression: a root at 0 and one at
    // −2^-2559 from a direction of 2^759 share it).
    if ((i > 0 && r.roots[i - 1].f64 == x) || (i + 1 < r.roots.size() && r.roots[i + 1].f64 == x)) continue;
    if (x <= std::numeric_limits<double>::denorm_min()) continue;
    const mpq_class lo = (mpq_class(x) + mpq_class(std::nextafter(x, -INFINITY))) / 2;
    const mpq_class hi = (mpq_class(x) + mpq_class(std::nextafter(x, INFINITY))) / 2;
    const int a = sign_of(p, lo), b = sign_of(p, hi);
    graze::fuzz::check(a == 0 || b == 0 || a != b, "no sign change around a rounded odd root: " + what);
  }
  return 0;
}
