// fuzz/fuzz_polygon.cpp — the polygon and mesh oracle under libFuzzer, on
// triangles (always planar). Properties, each exact: the verdict does not
// depend on where the vertex list starts or on its orientation; a triangle
// as a one-triangle mesh gives the same hit and t; doubling the direction
// halves t; the filtered method gives the integer method's answer to the bit.
// Then, from the bytes left, a polygon of 4-7 vertices in a coordinate plane
// (exactly planar, or made non-planar by one byte), filtered against fast.
#include <algorithm>
#include <cstring>
#include <cmath>
#include <stdexcept>

#include "exact/oracle.hpp"
#include "fuzz/harness.hpp"
#include "src/case.hpp"
#include "src/families/mesh.hpp"
#include "src/families/polygon.hpp"

namespace {

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T) == 16 ? 10 : sizeof(T)) == 0;
}

void polygon_properties(graze::fuzz::Bytes& in) {
  using namespace graze;
  namespace ex = graze::exact;
  if (in.empty()) return;
  const int n = 4 + in.byte() % 4;
  const int axis = in.byte() % 3;  // the coordinate the plane fixes
  Case c = Case::of(PolygonCase{});
  auto& p = c.as<PolygonCase>();
  for (double& x : p.ray.o) x = in.real();
  for (double& x : p.ray.d) x = in.real();
  const double level = in.real();
  for (int i = 0; i < n; ++i) {
    std::array<double, 3> v{in.real(), in.real(), in.real()};
    v[axis] = level;
    p.vertices.push_back(v);
  }
  if (in.byte() == 1) p.vertices.back()[axis] = in.real();  // off the plane (or not)
  if (!validate(c).empty()) return;
  const std::string what = to_json_line(c);
  try {
    const auto in_ = polygon_input(p);
    const auto f = ex::polygon(in_, ex::kAllFormats, ex::Method::integer);
    const auto g = ex::polygon(in_, ex::kAllFormats, ex::Method::filtered);
    graze::fuzz::check(f.valid == g.valid && f.error == g.error && f.verdict == g.verdict && f.where == g.where &&
                           f.convex == g.convex && f.has_t == g.has_t &&
                           (!f.has_t || (same_bits(f.t.f32, g.t.f32) && same_bits(f.t.f64, g.t.f64) &&
                                         same_bits(f.t.f80, g.t.f80))) &&
                           same_bits(f.cancellation_bits, g.cancellation_bits) && same_bits(f.grazing, g.grazing),
                       "the filtered polygon oracle differs: " + what);
  } catch (const std::exception& e) {
    graze::fuzz::check(false, std::string("the oracle gave up (") + e.what() + "): " + what);
  }
}

int triangle_properties(graze::fuzz::Bytes& in) {
  using namespace graze;
  namespace ex = graze::exact;
  Case c = Case::of(PolygonCase{});
  for (double& x : c.as<PolygonCase>().ray.o) x = in.real();
  for (double& x : c.as<PolygonCase>().ray.d) x = in.real();
  for (int i = 0; i < 3; ++i) c.as<PolygonCase>().vertices.push_back({in.real(), in.real(), in.real()});
  if (!validate(c).empty()) return 0;
  const std::string what = to_json_line(c);
  try {
    const auto base = ex::polygon(polygon_input(c.as<PolygonCase>()), ex::kF64);
    auto same_t = [&](const ex::PolygonResult& r) { return r.has_t == base.has_t && (!r.has_t || r.t.f64 == base.t.f64); };
    Case r = c;
    std::rotate(r.as<PolygonCase>().vertices.begin(), r.as<PolygonCase>().vertices.begin() + 1, r.as<PolygonCase>().vertices.end());
    const auto rr = ex::polygon(polygon_input(r.as<PolygonCase>()), ex::kF64);
    graze::fuzz::check(rr.valid == base.valid, "rotating the vertices changed validity: " + what);
    if (!base.valid) return 0;
    graze::fuzz::check(rr.verdict == base.verdict && same_t(rr), "rotating the vertices: " + what);
    Case f = c;
    std::reverse(f.as<PolygonCase>().vertices.begin(), f.as<PolygonCase>().vertices.end());
    const auto rf = ex::polygon(polygon_input(f.as<PolygonCase>()), ex::kF64);
    graze::fuzz::check(rf.verdict == base.verdict && same_t(rf), "reversing the vertices: " + what);
    const MeshCase m{c.as<PolygonCase>().ray, c.as<PolygonCase>().vertices, {{0, 1, 2}}, {}};
    const auto rm = ex::mesh(mesh_input(m), ex::kAllFormats);
    graze::fuzz::check(rm.valid, "a valid triangle is an invalid mesh: " + what);
    // The filtered method: the same answer, to the bit.
    const auto mf = ex::mesh(mesh_input(m), ex::kAllFormats, ex::Method::filtered);
    graze::fuzz::check(mf.valid == rm.valid && mf.hit == rm.hit && mf.on == rm.on && mf.triangle == rm.triangle &&
                           mf.first_hits == rm.first_hits && mf.in_plane == rm.in_plane &&
                           (!rm.hit || (std::memcmp(&mf.t.f64, &rm.t.f64, 8) == 0 && mf.t.f32 == rm.t.f32 &&
                                        mf.t.f80 == rm.t.f80)) &&
                           std::memcmp(&mf.grazing, &rm.grazing, 8) == 0 &&
                           std::memcmp(&mf.cancellation_bits, &rm.cancellation_bits, 8) == 0,
                       "the filtered mesh oracle differs: " + what);
    if (base.verdict != ex::PolygonVerdict::in_plane) {
      graze::fuzz::check(rm.hit == base.has_t && (!rm.hit || rm.t.f64 == base.t.f64), "mesh and polygon disagree: " + what);
      if (rm.hit)
        graze::fuzz::check((rm.on == ex::Contact::face) == (base.verdict == ex::PolygonVerdict::hit),
                           "mesh contact and polygon verdict disagree: " + what);
    }
    Case d = c;
    for (double& x : d.as<PolygonCase>().ray.d) x *= 2;
    // t/2 correctly rounded is the rounded t halved while t/2 stays normal.
    if (validate(d).empty() && base.has_t && std::fpclassify(base.t.f64 / 2) == FP_NORMAL) {
      const auto rd = ex::polygon(polygon_input(d.as<PolygonCase>()), ex::kF64);
      graze::fuzz::check(rd.verdict == base.verdict && rd.t.f64 == base.t.f64 / 2, "doubling d: " + what);
    }
  } catch (const std::exception& e) {
    graze::fuzz::check(false, std::string("the oracle gave up (") + e.what() + "): " + what);
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graze::fuzz::Bytes in(data, size);
  triangle_properties(in);
  polygon_properties(in);
  return 0;
}
