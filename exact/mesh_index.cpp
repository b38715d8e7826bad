// exact/mesh_index.cpp — the mesh oracle's acceleration structure
// (exact/oracle.hpp's MeshIndex): a caller's tree, checked, and the
// conservative slab test that walks it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "exact/filter/double_word.hpp"
#include "exact/integers.hpp"
#include "exact/oracle.hpp"

namespace graze::exact {

namespace {

// The least double above x (x itself at +inf), and the greatest below: the
// outward steps after each rounded operation of the slab test. A result
// rounded to nearest is within half an ulp of the exact one, or (subnormal)
// within 2^-1075, or (overflowed to ±inf) beyond ±DBL_MAX: one step out
// brackets it in every case, so the interval of every operation holds the
// exact value, under round-to-nearest (the oracle's environment).
inline double next_up(double x) {
  if (x == std::numeric_limits<double>::infinity() || std::isnan(x)) return x;
  if (x == 0) return 0x1p-1074;
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  b = x > 0 ? b + 1 : b - 1;
  std::memcpy(&x, &b, sizeof b);
  return x;
}
inline double next_down(double x) { return -next_up(-x); }

std::string node_name(int n) { return "node " + std::to_string(n); }

}  // namespace

std::shared_ptr<const MeshIndex> index_mesh(const std::array<double, 3>* vertices, int vertex_count,
                                            const std::array<long long, 3>* triangles, int triangle_count,
                                            std::vector<MeshIndex::Node> nodes, std::vector<int> order,
                                            std::string& error) {
  auto ix = std::make_shared<MeshIndex>();
  ix->vertices = vertices, ix->vertex_count = vertex_count;
  ix->triangles = triangles, ix->triangle_count = triangle_count;
  ix->in_filter_range = true;
  for (int i = 0; i < vertex_count; ++i)
    for (double x : vertices[i]) {
      if (!std::isfinite(x)) {
        error = "vertex " + std::to_string(i) + ": not finite";
        return nullptr;
      }
      ix->in_filter_range = ix->in_filter_range && filter::in_range(x);
      if (x == 0) continue;
      const long e = detail::low_exponent(x);
      ix->low_exponent = ix->any_nonzero ? std::min(ix->low_exponent, e) : e;
      ix->any_nonzero = true;
    }
  for (int i = 0; i < triangle_count; ++i)
    for (long long k : triangles[i])
      if (k < 0 || k >= vertex_count) {
        error = "triangle " + std::to_string(i) + ": vertex index " + std::to_string(k) + " out of range";
        return nullptr;
      }
  // The tree: a permutation of the triangles; each leaf a range of it, each
  // node reached once from the root, its box holding its triangles' vertices
  // (a leaf's checked against them, an inner node's against its children's
  // boxes, which hold theirs).
  if (order.size() != static_cast<std::size_t>(triangle_count) || nodes.empty()) {
    error = "the tree does not list every triangle";
    return nullptr;
  }
  std::vector<char> seen(order.size(), 0);
  for (int t : order) {
    if (t < 0 || t >= triangle_count || seen[t]) {
      error = "the tree lists triangle " + std::to_string(t) + " twice or out of range";
      return nullptr;
    }
    seen[t] = 1;
  }
  auto holds = [](const MeshIndex::Node& n, const double* lo, const double* hi) {
    for (int k = 0; k < 3; ++k)
      if (!(n.lo[k] <= lo[k] && hi[k] <= n.hi[k])) return false;
    return true;
  };
  std::vector<char> reached(nodes.size(), 0);
  std::vector<char> covered(order.size(), 0);
  std::vector<int> stack{0};
  reached[0] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const MeshIndex::Node& n = nodes[i];
    if (n.left < 0 && n.right < 0) {
      if (n.first < 0 || n.count < 0 || n.first > triangle_count - n.count) {
        error = node_name(i) + ": its range is outside the triangle order";
        return nullptr;
      }
      for (int j = n.first; j < n.first + n.count; ++j) {
        if (covered[j]) {
          error = node_name(i) + ": its range overlaps another leaf's";
          return nullptr;
        }
        covered[j] = 1;
        for (long long v : triangles[order[j]])
          if (!holds(n, vertices[v].data(), vertices[v].data())) {
            error = node_name(i) + ": its box does not hold triangle " + std::to_string(order[j]);
            return nullptr;
          }
      }
      continue;
    }
    for (int c : {n.left, n.right}) {
      if (c <= 0 || c >= static_cast<int>(nodes.size()) || reached[c]) {
        error = node_name(i) + ": a child is missing, out of range or reached twice";
        return nullptr;
      }
      if (!holds(n, nodes[c].lo, nodes[c].hi)) {
        error = node_name(i) + ": its box does not hold its child's";
        return nullptr;
      }
      reached[c] = 1;
      stack.push_back(c);
    }
  }
  if (std::find(covered.begin(), covered.end(), 0) != covered.end()) {
    error = "the tree's leaves do not cover every triangle";
    return nullptr;
  }
  // The triangles at each vertex, ascending (counted, then filled in
  // triangle order); a triangle that names a vertex twice is listed once.
  ix->at_start.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  auto distinct = [&](int i, int k) {
    const auto& t = triangles[i];
    return (k == 0 || t[k] != t[0]) && (k < 2 || t[2] != t[1]);
  };
  for (int i = 0; i < triangle_count; ++i)
    for (int k = 0; k < 3; ++k)
      if (distinct(i, k)) ++ix->at_start[triangles[i][k] + 1];
  for (int v = 0; v < vertex_count; ++v) ix->at_start[v + 1] += ix->at_start[v];
  ix->at.resize(static_cast<std::size_t>(ix->at_start[vertex_count]));
  std::vector<int> fill(ix->at_start.begin(), ix->at_start.end() - 1);
  for (int i = 0; i < triangle_count; ++i)
    for (int k = 0; k < 3; ++k)
      if (distinct(i, k)) ix->at[fill[triangles[i][k]]++] = i;
  ix->nodes = std::move(nodes);
  ix->order = std::move(order);
  return ix;
}

// The slab test, outward-rounded. On an axis with d_k = 0 the ray stays in
// the slab exactly when lo_k ≤ o_k ≤ hi_k (compared exactly). Otherwise it
// is in the slab for t between (lo_k − o_k)/d_k and (hi_k − o_k)/d_k: the
// entry's lower bound and the exit's upper bound are computed with a step
// outward after the subtraction and after the division (next_up above),
// so [enter, leave] holds the exact interval on every axis, and a box is
// passed over only where max enter > min leave or min leave < 0 — where the
// exact intervals have no common t ≥ 0. No NaN arises: the inputs are
// finite (checked), d_k ≠ 0, and ±inf ÷ d_k is ±inf.
void mesh_candidates(const MeshIndex& index, const double o[3], const double d[3], std::vector<int>& out) {
  out.clear();
  if (index.nodes.empty()) return;
  auto meets = [&](const MeshIndex::Node& n) {
    double enter = 0, leave = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (d[k] == 0) {
        if (o[k] < n.lo[k] || o[k] > n.hi[k]) return false;
        continue;
      }
      const double a = n.lo[k] - o[k], b = n.hi[k] - o[k];
      double lo_t, hi_t;
      if (d[k] > 0) {
        lo_t = next_down(next_down(a) / d[k]);
        hi_t = next_up(next_up(b) / d[k]);
      } else {  // dividing by a negative turns the bounds round
        lo_t = next_down(next_up(b) / d[k]);
        hi_t = next_up(next_down(a) / d[k]);
      }
      enter = std::max(enter, lo_t);
      leave = std::min(leave, hi_t);
      if (enter > leave) return false;
    }
    return true;
  };
  thread_local std::vector<int> stack;
  stack.clear();
  if (meets(index.nodes[0])) stack.push_back(0);
  while (!stack.empty()) {
    const MeshIndex::Node& n = index.nodes[stack.back()];
    stack.pop_back();
    if (n.left < 0 && n.right < 0) {
      out.insert(out.end(), index.order.begin() + n.first, index.order.begin() + n.first + n.count);
      continue;
    }
    for (int c : {n.left, n.right})
      if (meets(index.nodes[c])) stack.push_back(c);
  }
  std::sort(out.begin(), out.end());
}

}  // namespace graze::exact
