// fuzz/fuzz_polyhedron.cpp — the polyhedron oracle under libFuzzer.
// Metamorphic properties, each exact: scaling every halfspace by its own
// power of two, or the ray's direction by 2^k (t scales by 2^-k), or
// permuting the halfspaces, changes nothing but what it must.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "exact/oracle.hpp"
#include "fuzz/harness.hpp"
#include "src/case.hpp"
#include "src/families/polyhedron.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graze;
  namespace ex = graze::exact;
  graze::fuzz::Bytes in(data, size);
  Case c = Case::of(PolyhedronCase{});
  for (double& x : c.as<PolyhedronCase>().ray.o) x = in.real();
  for (double& x : c.as<PolyhedronCase>().ray.d) x = in.real();
  const int n = 1 + in.byte() % 8;
  for (int i = 0; i < n; ++i) {
    std::array<double, 4> h;
    for (double& x : h) x = in.real();
    c.as<PolyhedronCase>().halfspaces.push_back(h);
  }
  if (!validate(c).empty()) return 0;
  const std::string what = to_json_line(c);
  try {
    const auto base = ex::polyhedron(polyhedron_input(c.as<PolyhedronCase>()), ex::kF64);
    // The filtered method: the same answer, to the bit.
    {
      const auto a = ex::polyhedron(polyhedron_input(c.as<PolyhedronCase>()), ex::kAllFormats);
      const auto f = ex::polyhedron(polyhedron_input(c.as<PolyhedronCase>()), ex::kAllFormats, ex::Method::filtered);
      auto same_r = [](const ex::Rounded& x, const ex::Rounded& y) {
        return std::memcmp(&x.f64, &y.f64, 8) == 0 && std::memcmp(&x.f32, &y.f32, 4) == 0 &&
               std::memcmp(&x.f80, &y.f80, 10) == 0;
      };
      graze::fuzz::check(a.verdict == f.verdict && a.has_t0 == f.has_t0 && a.has_t1 == f.has_t1 &&
                             (!a.has_t0 || same_r(a.t0, f.t0)) && (!a.has_t1 || same_r(a.t1, f.t1)) &&
                             a.enter == f.enter && a.leave == f.leave && a.enter_on == f.enter_on &&
                             a.leave_on == f.leave_on && a.boundary == f.boundary && a.in_face_plane == f.in_face_plane &&
                             a.origin_on_boundary == f.origin_on_boundary &&
                             std::memcmp(&a.grazing, &f.grazing, 8) == 0 &&
                             std::memcmp(&a.cancellation_bits, &f.cancellation_bits, 8) == 0,
                         "the filtered polyhedron oracle differs: " + what);
    }
    graze::fuzz::check(!(base.has_t0 && base.has_t1) || !(base.t0.f64 > base.t1.f64), "t0 > t1: " + what);
    // Scale halfspace i by 2^(i mod 5 − 2): same verdict, same t.
    Case s = c;
    for (std::size_t i = 0; i < s.as<PolyhedronCase>().halfspaces.size(); ++i)
      for (double& x : s.as<PolyhedronCase>().halfspaces[i]) x = std::ldexp(x, static_cast<int>(i % 5) - 2);
    // Only where the scaling is exact: every coefficient scales back to itself
    // (not so for subnormals, or beyond the range).
    bool exact = validate(s).empty();
    for (std::size_t i = 0; i < s.as<PolyhedronCase>().halfspaces.size(); ++i)
      for (int k = 0; k < 4; ++k)
        exact = exact && std::ldexp(s.as<PolyhedronCase>().halfspaces[i][k], 2 - static_cast<int>(i % 5)) == c.as<PolyhedronCase>().halfspaces[i][k];
    if (exact) {
      const auto r = ex::polyhedron(polyhedron_input(s.as<PolyhedronCase>()), ex::kF64);
      graze::fuzz::check(r.verdict == base.verdict && r.has_t0 == base.has_t0 && (!r.has_t0 || r.t0.f64 == base.t0.f64) &&
                             r.has_t1 == base.has_t1 && (!r.has_t1 || r.t1.f64 == base.t1.f64),
                         "scaling the halfspaces changed the answer: " + what);
    }
    // Reverse the halfspaces: same verdict and t.
    Case p = c;
    std::reverse(p.as<PolyhedronCase>().halfspaces.begin(), p.as<PolyhedronCase>().halfspaces.end());
    const auto rp = ex::polyhedron(polyhedron_input(p.as<PolyhedronCase>()), ex::kF64);
    graze::fuzz::check(rp.verdict == base.verdict && (!base.has_t0 || rp.t0.f64 == base.t0.f64) &&
                           (!base.has_t1 || rp.t1.f64 == base.t1.f64) && rp.enter.size() == base.enter.size(),
                       "permuting the halfspaces changed the answer: " + what);
    // Double the direction: t halves (exactly, when no rounding to 0/inf).
    Case d = c;
    for (double& x : d.as<PolyhedronCase>().ray.d) x *= 2;
    // t/2 correctly rounded is the rounded t halved while t/2 stays normal.
    if (validate(d).empty() && base.has_t0 && std::fpclassify(base.t0.f64 / 2) == FP_NORMAL) {
      const auto rd = ex::polyhedron(polyhedron_input(d.as<PolyhedronCase>()), ex::kF64);
      graze::fuzz::check(rd.verdict == base.verdict && rd.t0.f64 == base.t0.f64 / 2, "doubling d: " + what);
    }
  } catch (const std::exception& e) {
    graze::fuzz::check(false, std::string("the oracle gave up (") + e.what() + "): " + what);
  }
  return 0;
}
