// The polyhedron oracle against CGAL: the polyhedron built exactly by
// CGAL::halfspace_intersection_3 (Epeck), the ray shot exactly at each face's
// triangles, the first and last hit parameters rounded to double by MPFR
// from the exact rationals. Verdict and t must agree, to the bit.
#include <gtest/gtest.h>

#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/intersections.h>
#include <mpfr.h>

#include <optional>

#include "exact/oracle.hpp"
#include "cgal_test_util.hpp"
#include "gen/generators.hpp"
#include "src/judgement.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/polyhedron.hpp"

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polyhedron = CGAL::Polyhedron_3<K>;

using graze::test::round_to_double;

struct Shot {
  bool origin_inside = false;
  std::optional<K::FT> first, last;  // over the boundary, t ≥ 0
};

Shot cgal_shoot(const graze::PolyhedronCase& c) {
  std::vector<K::Plane_3> planes;
  for (const auto& h : c.halfspaces) planes.emplace_back(h[0], h[1], h[2], h[3]);
  Polyhedron P;
  CGAL::halfspace_intersection_3(planes.begin(), planes.end(), P);
  const K::Point_3 o(c.ray.o[0], c.ray.o[1], c.ray.o[2]);
  const K::Vector_3 u(c.ray.d[0], c.ray.d[1], c.ray.d[2]);
  const K::Ray_3 ray(o, u);
  Shot s;
  s.origin_inside = true;
  for (const auto& pl : planes) s.origin_inside = s.origin_inside && !pl.has_on_positive_side(o);
  auto param = [&](const K::Point_3& p) { return ((p - o) * u) / (u * u); };
  auto note = [&](const K::FT& t) {
    if (!s.first || t < *s.first) s.first = t;
    if (!s.last || t > *s.last) s.last = t;
  };
  for (auto f = P.facets_begin(); f != P.facets_end(); ++f) {
    std::vector<K::Point_3> v;
    auto h = f->facet_begin();
    do v.push_back(h->vertex()->point());
    while (++h != f->facet_begin());
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      const K::Triangle_3 tri(v[0], v[i], v[i + 1]);
      auto x = CGAL::intersection(ray, tri);
      if (!x) continue;
      if (const K::Point_3* p = boost::get<K::Point_3>(&*x)) note(param(*p));
      else if (const K::Segment_3* sg = boost::get<K::Segment_3>(&*x)) {
        note(param(sg->source()));
        note(param(sg->target()));
      }
    }
  }
  return s;
}

TEST(PolyhedronCgal, AgreesOnRandomPolyhedra) {
  const auto* g = graze::gen::find_generator("polyhedron/uniform");
  int hits = 0, insides = 0, misses = 0;
  for (int i = 0; i < 60; ++i) {
    const graze::Case cs = graze::gen::generate(*g, 8, i);
    const auto& c = cs.as<graze::PolyhedronCase>();
    const auto ex = graze::exact::polyhedron(graze::polyhedron_input(c), graze::exact::kF64);
    const Shot s = cgal_shoot(c);
    const std::string what = graze::to_json_line(cs);
    switch (ex.verdict) {
      case graze::exact::PolyVerdict::miss:
        EXPECT_FALSE(s.origin_inside) << what;
        EXPECT_FALSE(s.first.has_value()) << what;
        ++misses;
        break;
      case graze::exact::PolyVerdict::hit:
      case graze::exact::PolyVerdict::touch:
        ASSERT_TRUE(s.first.has_value()) << what;
        EXPECT_FALSE(s.origin_inside) << what;
        EXPECT_EQ(ex.t0.f64, round_to_double(*s.first)) << what;
        EXPECT_EQ(ex.t1.f64, round_to_double(*s.last)) << what;
        ++hits;
        break;
      case graze::exact::PolyVerdict::inside:
        EXPECT_TRUE(s.origin_inside) << what;
        ASSERT_TRUE(s.last.has_value()) << what;
        EXPECT_EQ(ex.t1.f64, round_to_double(*s.last)) << what;
        ++insides;
        break;
      case graze::exact::PolyVerdict::inside_unbounded:
        ADD_FAILURE() << "a bounded polyhedron was found unbounded: " << what;
    }
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(insides, 3);
  EXPECT_GT(misses, 10);
}

}  // namespace
