// fuzz/fuzz_transform.cpp — the oracle under modelling transforms, under
// libFuzzer. Properties: it never gives up (no exception) on a valid case;
// its model path (the ray mapped by the exact inverse) and its world path
// (the object mapped) agree to the bit on the verdict, t in every format
// and the world normal; every normal component lies in [−1, 1]. Every
// number's exponent is folded into 2^-32..2^31: the family harnesses take
// the whole range of doubles, and a transform whose entries span 2^±1000
// against such geometry makes integers of thousands of bits — answered
// right, but in seconds a case (a fuzzing input found one: 2 s).
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "exact/oracle.hpp"
#include "fuzz/harness.hpp"
#include "src/case.hpp"
#include "src/families/implicit.hpp"
#include "src/families/plane.hpp"
#include "src/families/polygon.hpp"
#include "src/families/polyhedron.hpp"
#include "src/families/quadric.hpp"
#include "src/families/sphere.hpp"
#include "campaign/runner.hpp"

namespace {

using namespace graze;
namespace ex = graze::exact;

template <class F> bool same_bits(F a, F b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof(F) == 16 ? 10 : sizeof(F)) == 0;
}
bool same(const ex::Rounded& a, const ex::Rounded& b) {
  return same_bits(a.f32, b.f32) && same_bits(a.f64, b.f64) && same_bits(a.f80, b.f80);
}

// x with its binary exponent folded into −32..31 (NaN, ±inf and ±0 kept).
double folded(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  int e = 0;
  const double m = std::frexp(x, &e);
  return std::ldexp(m, ((e % 64) + 64) % 64 - 32);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graze::fuzz::Bytes bytes(data, size);
  struct {
    graze::fuzz::Bytes& b;
    std::uint8_t byte() { return b.byte(); }
    double real() { return folded(b.real()); }
  } in{bytes};
  const int kind = in.byte() % 6;
  Ray ray;
  for (double& x : ray.o) x = in.real();
  for (double& x : ray.d) x = in.real();
  ex::Affine M;
  for (double& x : M.m) x = in.real();
  Case c;
  switch (kind) {
    case 0: {
      SphereCase s{ray, {in.real(), in.real(), in.real()}, in.real()};
      c = Case::of(s);
      break;
    }
    case 1: {
      QuadricCase q;
      q.ray = ray;
      for (double& x : q.coef) x = in.real();
      c = Case::of(q);
      break;
    }
    case 2: {
      PlaneCase p;
      p.ray = ray;
      for (double& x : p.plane) x = in.real();
      c = Case::of(p);
      break;
    }
    case 3: {
      PolygonCase p;
      p.ray = ray;
      for (int k = 0; k < 3; ++k) p.vertices.push_back({in.real(), in.real(), in.real()});
      c = Case::of(p);
      break;
    }
    case 4: {
      PolyhedronCase p;
      p.ray = ray;
      const int n = 1 + in.byte() % 6;
      for (int k = 0; k < n; ++k) p.halfspaces.push_back({in.real(), in.real(), in.real(), in.real()});
      c = Case::of(p);
      break;
    }
    default: {
      ImplicitCase t;
      t.ray = ray;
      t.shape = ex::ImplicitShape::torus;
      t.center = {in.real(), in.real(), in.real()};
      t.axis = in.byte() % 3;
      t.R = 2 + std::fabs(in.real()) / 16;
      t.r = 1;
      c = Case::of(t);
    }
  }
  c.transform = M;
  if (!validate(c).empty()) return 0;
  const std::string what = to_json_line(c);
  constexpr unsigned kAll = ex::kAllFormats | ex::kNormal;
  try {
    const ExactAnswer a = oracle(c, kAll), b = oracle(c, kAll | ex::kWorldPath);
    graze::fuzz::check(a.valid == b.valid && a.verdict == b.verdict && a.boundary == b.boundary && a.has_t == b.has_t,
                       "model and world verdicts differ: " + what);
    if (a.has_t) graze::fuzz::check(same(a.t, b.t), "model and world t differ: " + what);
    graze::fuzz::check(a.normal.has_normal == b.normal.has_normal, "one path has a normal, the other none: " + what);
    if (a.normal.has_normal)
      for (int k = 0; k < 3; ++k) {
        graze::fuzz::check(same(a.normal.n[k], b.normal.n[k]), "model and world normals differ: " + what);
        graze::fuzz::check(std::fabs(a.normal.n[k].f64) <= 1, "a normal component beyond 1: " + what);
      }
  } catch (const std::exception& e) {
    graze::fuzz::check(false, std::string("the oracle gave up (") + e.what() + "): " + what);
  }
  return 0;
}
