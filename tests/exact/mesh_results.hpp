// tests/exact/mesh_results.hpp — two mesh oracle results compared field by
// field (t in both formats, the contact, the triangles at the hit, the
// in-plane flag, cancellation and grazing, NaN equal to NaN).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "exact/oracle.hpp"

namespace graze::test {

inline bool same_or_both_nan(double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }

inline void expect_same_mesh_result(const graze::exact::MeshResult& a, const graze::exact::MeshResult& b, const std::string& what) {
  ASSERT_EQ(a.valid, b.valid) << what;
  EXPECT_EQ(a.error, b.error) << what;
  ASSERT_EQ(a.hit, b.hit) << what;
  if (a.hit) {
    EXPECT_TRUE(same_or_both_nan(a.t.f64, b.t.f64)) << what;
    EXPECT_TRUE(same_or_both_nan(a.t.f32, b.t.f32)) << what;
  }
  EXPECT_EQ(a.on, b.on) << what;
  EXPECT_EQ(a.border, b.border) << what;
  EXPECT_EQ(a.crossing, b.crossing) << what;
  EXPECT_EQ(a.triangle, b.triangle) << what;
  EXPECT_EQ(a.first_hits, b.first_hits) << what;
  EXPECT_EQ(a.in_plane, b.in_plane) << what;
  EXPECT_TRUE(same_or_both_nan(a.cancellation_bits, b.cancellation_bits)) << what;
  EXPECT_TRUE(same_or_both_nan(a.grazing, b.grazing)) << what;
}

}  // namespace graze::test
