// float/bvh.hpp — a bounding volume hierarchy as renderers build and
// traverse one, generic in the box test and the triangle test, so that a
// hole in a picture can be told apart: a box on the ray's path that rejected
// it (a traversal miss) or the triangle test itself.
//
// The builder (documented, not tuned): the triangles' centroids split at
// the median along the axis where they spread widest, recursively, leaves
// of at most kLeafSize triangles. A node's bounds are the min and max of
// its triangles' vertices in T: exact (min and max round nothing), so a
// vertex on a node's face lies exactly on it — the bounds are tight, never
// widened; a widening belongs to the box test (Ize, pbrt).
//
// The traversal: depth first from the root, a node visited only where the
// box test says the ray meets its box and its entry is not beyond the best
// hit found so far (ties kept); the nearer child first. The first hit is
// the nearest t any tested triangle gives (the lowest index on a tie).
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <optional>
#include <vector>

#include "float/polyhedron.hpp"
#include "float/vec.hpp"

namespace graze::fp {

template <class T> struct Bvh {
  static constexpr int kLeafSize = 2;
  struct Node {
    Box<T> box;
    int left = -1, right = -1;   // children (inner nodes)
    int first = 0, count = 0;    // order[first .. first + count) (leaves)
  };
  std::vector<Node> nodes;  // nodes[0] the root
  std::vector<int> order;   // triangle indices, grouped by leaf
};

namespace bvh_detail {
template <class T> T at(const Vec3<T>& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }
template <class T> void grow(Box<T>& b, const Vec3<T>& p) {
  b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
  b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
}
}  // namespace bvh_detail

// Builds the hierarchy over triangles (indices into v).
template <class T, class Tri>
Bvh<T> build_bvh(const std::vector<Vec3<T>>& v, const std::vector<Tri>& triangles) {
  using namespace bvh_detail;
  Bvh<T> h;
  h.order.resize(triangles.size());
  std::iota(h.order.begin(), h.order.end(), 0);
  if (triangles.empty()) return h;
  // Centroids in long double: they only order the split, never bound a node.
  std::vector<std::array<long double, 3>> c(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      c[i][k] = (static_cast<long double>(at(v[triangles[i][0]], k)) + at(v[triangles[i][1]], k) + at(v[triangles[i][2]], k)) / 3;
  struct Job {
    int node, first, count;
  };
  std::vector<Job> jobs{{0, 0, static_cast<int>(triangles.size())}};
  h.nodes.emplace_back();
  while (!jobs.empty()) {
    const Job j = jobs.back();
    jobs.pop_back();
    const T inf = std::numeric_limits<T>::infinity();
    Box<T> b{{inf, inf, inf}, {-inf, -inf, -inf}};
    std::array<long double, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<long double>::infinity());
    hi.fill(-std::numeric_limits<long double>::infinity());
    for (int i = j.first; i < j.first + j.count; ++i) {
      const auto& t = triangles[h.order[i]];
      for (int k = 0; k < 3; ++k) grow(b, v[t[k]]);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[h.order[i]][k]), hi[k] = std::max(hi[k], c[h.order[i]][k]);
    }
    h.nodes[j.node].box = b;
    if (j.count <= Bvh<T>::kLeafSize) {
      h.nodes[j.node].first = j.first;
      h.nodes[j.node].count = j.count;
      continue;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const int half = j.count / 2;
    std::nth_element(h.order.begin() + j.first, h.order.begin() + j.first + half, h.order.begin() + j.first + j.count,
                     [&](int a, int b2) { return c[a][axis] < c[b2][axis] || (c[a][axis] == c[b2][axis] && a < b2); });
    const int l = static_cast<int>(h.nodes.size());
    h.nodes.emplace_back();
    h.nodes.emplace_back();
    h.nodes[j.node].left = l;
    h.nodes[j.node].right = l + 1;
    jobs.push_back({l + 1, j.first + half, j.count - half});
    jobs.push_back({l, j.first, half});
  }
  return h;
}

template <class T> struct BvhHit {
  bool hit = false;
  T t = T(0);
  int triangle = -1;
};

// The first hit of r by the traversal above: box(r, node box) → PolyAnswer
// (the box family's answer), triangle(r, a, b, c) → optional t.
template <class T, class Tri, class BoxTest, class TriTest>
BvhHit<T> traverse(const Bvh<T>& h, const std::vector<Vec3<T>>& v, const std::vector<Tri>& triangles, const Ray<T>& r,
                   BoxTest&& box, TriTest&& triangle) {
  BvhHit<T> best;
  if (h.nodes.empty()) return best;
  struct Item {
    int node;
    T entry;
  };
  std::vector<Item> stack;
  auto entry_of = [&](int n, T& e) {
    const PolyAnswer<T> a = box(r, h.nodes[n].box);
    if (a.kind == PolyAnswer<T>::miss) return false;
    e = a.kind == PolyAnswer<T>::inside ? T(0) : a.t0;
    return true;
  };
  T e0 = T(0);
  if (entry_of(0, e0)) stack.push_back({0, e0});
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (best.hit && it.entry > best.t) continue;
    const auto& n = h.nodes[it.node];
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int k = h.order[i];
        const auto& t = triangles[k];
        const std::optional<T> s = triangle(r, v[t[0]], v[t[1]], v[t[2]]);
        if (s && (!best.hit || *s < best.t || (*s == best.t && k < best.triangle))) best = {true, *s, k};
      }
      continue;
    }
    T el = T(0), er = T(0);
    const bool hl = entry_of(n.left, el), hr = entry_of(n.right, er);
    // Pushed far first, so the nearer child is visited first.
    if (hl && hr) {
      if (el <= er) stack.push_back({n.right, er}), stack.push_back({n.left, el});
      else stack.push_back({n.left, el}), stack.push_back({n.right, er});
    } else if (hl) {
      stack.push_back({n.left, el});
    } else if (hr) {
      stack.push_back({n.right, er});
    }
  }
  return best;
}

}  // namespace graze::fp
