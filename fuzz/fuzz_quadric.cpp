// fuzz/fuzz_quadric.cpp — the quadric family's oracle under libFuzzer.
// Properties: the oracle never gives up (no exception), and its fast and
// filtered methods each agree with the reference to the bit on every answer
// (verdict, every rounding, cancellation, grazing); the quadratic's roots
// are ordered.
#include <cstring>
#include <stdexcept>

#include "exact/oracle.hpp"
#include "fuzz/harness.hpp"
#include "src/case.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/quadric.hpp"
#include "src/families/sphere.hpp"

namespace {

using namespace graze;
namespace ex = graze::exact;

bool same(double a, double b) { return (a != a && b != b) || std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const ex::Rounded& a, const ex::Rounded& b) {
  return same(a.f64, b.f64) && same(static_cast<double>(a.f32), static_cast<double>(b.f32)) &&
         std::memcmp(&a.f80, &b.f80, 10) == 0;
}
bool same(const ex::RayQuadricResult& a, const ex::RayQuadricResult& b) {
  if (a.verdict != b.verdict || a.has_t != b.has_t || a.root_count != b.root_count) return false;
  if (a.has_t && !same(a.t, b.t)) return false;
  for (int i = 0; i < a.root_count; ++i)
    if (!same(a.roots[i], b.roots[i])) return false;
  return same(a.cancellation_bits, b.cancellation_bits) && same(a.grazing, b.grazing);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graze::fuzz::Bytes in(data, size);
  Case c;
  switch (in.byte() % 3) {
    case 0: {
      QuadraticCase q;
      for (double& x : q.coef) x = in.real(false);
      c = Case::of(q);
      break;
    }
    case 1: {
      SphereCase s;
      for (double& x : s.ray.o) x = in.real();
      for (double& x : s.ray.d) x = in.real();
      for (double& x : s.center) x = in.real();
      s.radius = in.real();
      c = Case::of(s);
      break;
    }
    default: {
      QuadricCase q;
      for (double& x : q.ray.o) x = in.real();
      for (double& x : q.ray.d) x = in.real();
      for (double& x : q.coef) x = in.real();
      c = Case::of(q);
    }
  }
  if (!validate(c).empty()) return 0;
  const std::string what = to_json_line(c);
  try {
    for (ex::Method m : {ex::Method::integer, ex::Method::filtered}) {
      const std::string how = std::string(ex::to_string(m)) + " and reference ";
      if (c.is<QuadraticCase>()) {
        const auto& q = c.as<QuadraticCase>().coef;
        const auto f = ex::quadratic(q[0], q[1], q[2], ex::kAllFormats, m);
        const auto r = ex::quadratic(q[0], q[1], q[2], ex::kAllFormats, ex::Method::reference);
        graze::fuzz::check(f.verdict == r.verdict && f.root_count == r.root_count, how + "quadratic verdicts differ: " + what);
        for (int i = 0; i < f.root_count; ++i) graze::fuzz::check(same(f.roots[i], r.roots[i]), how + "roots differ: " + what);
        graze::fuzz::check(same(f.cancellation_bits, r.cancellation_bits) && same(f.grazing, r.grazing),
                           how + "quadratic figures differ: " + what);
        if (f.root_count == 2) graze::fuzz::check(!(f.roots[0].f64 > f.roots[1].f64), "roots out of order: " + what);
        for (int s : {1, -1}) {
          auto hf = ex::herbie_quadratic(q[0], q[1], q[2], s, ex::kAllFormats, m);
          auto hr = ex::herbie_quadratic(q[0], q[1], q[2], s, ex::kAllFormats, ex::Method::reference);
          graze::fuzz::check(hf.has_value() == hr.has_value() && (!hf || same(*hf, *hr)), how + "herbie differs: " + what);
        }
      } else if (c.is<SphereCase>()) {
        const auto in2 = sphere_input(c.as<SphereCase>());
        graze::fuzz::check(same(ex::sphere(in2, ex::kAllFormats, m), ex::sphere(in2, ex::kAllFormats, ex::Method::reference)),
                           how + "sphere methods differ: " + what);
      } else {
        const auto in2 = quadric_input(c.as<QuadricCase>());
        graze::fuzz::check(same(ex::quadric(in2, ex::kAllFormats, m), ex::quadric(in2, ex::kAllFormats, ex::Method::reference)),
                           how + "quadric methods differ: " + what);
      }
    }
  } catch (const std::exception& e) {
    graze::fuzz::check(false, std::string("the oracle gave up (") + e.what() + "): " + what);
  }
  return 0;
}
