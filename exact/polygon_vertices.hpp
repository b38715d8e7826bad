// exact/polygon_vertices.hpp — a polygon's validity checks written once
// for any exact representation of its vertices (internal to exact/): the
// duck-typed interface prepare_with() takes, and its integer model
// (IntegerVertices). The double model, by CGAL's exact predicates and
// bounded double-word values, is the filtered stage's (DoubleVertices in
// exact/polygon_filtered.cpp).
#pragma once

#include "exact/polygon_stage.hpp"

namespace graze::exact::polygon_stage {

template <class K>
PreparedOf<typename K::P2, typename K::N3> prepare_with(K& k) {
  PreparedOf<typename K::P2, typename K::N3> p;
  const int n = k.n;
  if (n < 3) {
    p.error = "a polygon needs at least 3 vertices";
    return p;
  }
  for (int i = 0; i < n; ++i)
    if (k.same(i, (i + 1) % n)) {
      p.error = "degenerate: vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
      return p;
    }
  auto project_all = [&] {
    p.proj.clear();
    for (int i = 0; i < n; ++i) p.proj.push_back(k.proj(i, p.axis));
  };
  if (n == 3) {
    // A triangle: planar; with distinct vertices and a nonzero cross product
    // (Newell's normal is that cross product) simple and convex, with no
    // fold — the general checks below give the same answer, at several
    // times the cost (a mesh's every candidate triangle pays this).
    const int axis = k.newell(p.normal);
    if (axis == -2) {
      p.undecided = true;
      return p;
    }
    if (axis < 0) {
      p.error = "degenerate: all vertices are collinear (zero area)";
      return p;
    }
    p.axis = axis;
    project_all();
    p.convex = true;
    return p;
  }
  // A non-collinear triple v0, v1, vk gives the plane every vertex must lie on.
  const int k3 = k.plane_triple();
  if (k3 < 0) {
    p.error = "degenerate: all vertices are collinear (zero area)";
    return p;
  }
  for (int i = 2; i < n; ++i)
    if (k.off_plane(i)) {
      p.error = "not planar: vertex " + std::to_string(i) + " is off the plane of vertices 0, 1 and " +
                std::to_string(k3);
      return p;
    }
  p.axis = k.plane_axis();
  if (p.axis < 0) {
    p.undecided = true;
    return p;
  }
  project_all();
  // Simple: no two non-adjacent edges meet; adjacent ones do not fold back.
  // The first fold, and the first meeting pair (i, j) in (i, j) order — the
  // error the plain O(n²) loop would give — for more than 16 edges found by
  // a sweep in x: only edges whose x ranges overlap are compared (n log n +
  // the overlaps, not n²: a polygon of 10^4 vertices is a user's input).
  int fold = -1;
  for (int i = 0; i < n && fold < 0; ++i) {
    const auto &a = p.proj[i], &b = p.proj[(i + 1) % n], &c = p.proj[(i + 2) % n];
    if (orient_sign(a, b, c) == 0 && turn_dot_sign(a, b, c) < 0) fold = i;
  }
  auto lo_x = [&](int i) -> const auto& { return std::min(p.proj[i].x, p.proj[(i + 1) % n].x); };
  auto hi_x = [&](int i) -> const auto& { return std::max(p.proj[i].x, p.proj[(i + 1) % n].x); };
  auto lo_y = [&](int i) -> const auto& { return std::min(p.proj[i].y, p.proj[(i + 1) % n].y); };
  auto hi_y = [&](int i) -> const auto& { return std::max(p.proj[i].y, p.proj[(i + 1) % n].y); };
  auto disjoint_boxes = [&](int i, int j) {
    return lo_x(j) > hi_x(i) || lo_x(i) > hi_x(j) || lo_y(j) > hi_y(i) || lo_y(i) > hi_y(j);
  };
  std::pair<int, int> meet{n, n};
  if (n <= 16) {
    // Few edges: the pairs in (i, j) order, the first that meets (no sort).
    for (int e = 0; e < n && meet.first == n; ++e)
      for (int f = e + 2; f < n; ++f) {
        if (e == 0 && f == n - 1) continue;  // adjacent
        if (!disjoint_boxes(e, f) && segments_meet(p.proj[e], p.proj[(e + 1) % n], p.proj[f], p.proj[(f + 1) % n])) {
          meet = {e, f};
          break;
        }
      }
  } else {
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return lo_x(a) < lo_x(b); });
    for (int a = 0; a < n; ++a) {
      const int i = order[a];
      for (int b = a + 1; b < n; ++b) {
        const int j = order[b];
        if (lo_x(j) > hi_x(i)) break;
        if (lo_y(j) > hi_y(i) || lo_y(i) > hi_y(j)) continue;
        const int e = std::min(i, j), f = std::max(i, j);
        if (f == e + 1 || (e == 0 && f == n - 1)) continue;  // adjacent
        if (std::make_pair(e, f) < meet && segments_meet(p.proj[e], p.proj[(e + 1) % n], p.proj[f], p.proj[(f + 1) % n]))
          meet = {e, f};
      }
    }
  }
  if (fold >= 0 && fold <= meet.first) {
    p.error = "self-intersecting: edges " + std::to_string(fold) + " and " + std::to_string((fold + 1) % n) +
              " fold back at vertex " + std::to_string((fold + 1) % n);
    return p;
  }
  if (meet.first < n) {
    p.error = "self-intersecting: edges " + std::to_string(meet.first) + " and " + std::to_string(meet.second) + " meet";
    return p;
  }
  // Newell's normal: twice the area vector; nonzero for a simple polygon.
  const int axis = k.newell(p.normal);
  if (axis == -2) {
    p.undecided = true;
    return p;
  }
  if (axis < 0) {
    p.error = "degenerate: zero area";
    return p;
  }
  p.axis = axis;
  project_all();
  int pos = 0, neg = 0;
  for (int i = 0; i < n; ++i) {
    const int s = orient_sign(p.proj[i], p.proj[(i + 1) % n], p.proj[(i + 2) % n]);
    pos += s > 0;
    neg += s < 0;
  }
  p.convex = pos == 0 || neg == 0;
  return p;
}

// The integer representation (scaled vertices): every answer decided.
struct IntegerVertices {
  using P2 = ZPoint2;
  using N3 = Z3;
  const std::vector<Z3>& v;
  int n = static_cast<int>(v.size());
  Z3 tri{0, 0, 0};
  bool same(int i, int j) const { return v[i] == v[j]; }
  int plane_triple() {
    for (int k = 2; k < n; ++k) {
      tri = cross3(sub3(v[1], v[0]), sub3(v[k], v[0]));
      if (!is_zero(tri)) return k;
    }
    return -1;
  }
  bool off_plane(int i) const { return sgn(dot3(tri, sub3(v[i], v[0]))) != 0; }
  int plane_axis() const { return dominant_axis(tri); }
  int newell(Z3& N) const {
    if (n == 3) {
      N = cross3(sub3(v[1], v[0]), sub3(v[2], v[0]));
    } else {
      N = {0, 0, 0};
      for (int i = 0; i < n; ++i) {
        const Z3 c = cross3(v[i], v[(i + 1) % n]);
        for (int k = 0; k < 3; ++k) N[k] += c[k];
      }
    }
    return is_zero(N) ? -1 : dominant_axis(N);
  }
  ZPoint2 proj(int i, int axis) const { return project(v[i], axis); }
};

}  // namespace graze::exact::polygon_stage
