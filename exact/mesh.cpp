// exact/mesh.cpp — the exact oracle for triangle meshes: the first hit over
// all triangles, decided exactly, and the mesh's own questions (an edge's
// uses, a vertex on the border, a ray through a vertex crossing the
// surface). Its integer geometry is the polygon's (exact/polygon_stage.hpp);
// its filtered stage is exact/polygon_filtered.cpp.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "exact/real.hpp"
#include "exact/error_bounds.hpp"
#include "exact/affine.hpp"
#include "exact/integers.hpp"
#include "exact/normals.hpp"
#include "exact/oracle.hpp"
#include "exact/filter.hpp"
#include "exact/preconditions.hpp"
#include "exact/predicates.hpp"
#include "exact/rounding.hpp"
#include "exact/polygon_stage.hpp"
#include "exact/polygon_vertices.hpp"
#include "exact/mesh_sides.hpp"

namespace graze::exact {

namespace polygon_stage {

// The ray through mesh vertex vtx crosses the surface: every triangle around
// it faces the same way along u (nonzero triple products), their opposite
// edges form one cycle, and that cycle, projected along u, winds exactly
// once around the vertex.
// A mesh edge's uses (the triangles that have it) and the third vertices of
// the first two of them, in triangle order: its border (one use) and its
// fold test (two), as both the exact and the filtered stage take them.
int edge_thirds(const MeshInput& in, std::pair<long long, long long> e, long long third[2]) {
  int uses = 0;
  const TriangleRange around = triangles_at(in, e.first);
  for (int n = 0; n < around.size; ++n)
    for (int k = 0; k < 3; ++k) {
      const auto& t = in.triangles[around[n]];
      const long long a = t[k], b = t[(k + 1) % 3];
      if (std::min(a, b) != e.first || std::max(a, b) != e.second) continue;
      if (uses < 2) third[uses] = t[(k + 2) % 3];
      ++uses;
    }
  return uses;
}
// Mesh vertex vtx lies on the mesh's open border: an edge at it has one use.
bool vertex_on_border(const MeshInput& in, long long vtx) {
  long long third[2];
  const TriangleRange around = triangles_at(in, vtx);
  for (int n = 0; n < around.size; ++n)
    for (int k = 0; k < 3; ++k) {
      const int i = around[n];
      const long long a = in.triangles[i][k], b = in.triangles[i][(k + 1) % 3];
      if ((a == vtx || b == vtx) && edge_thirds(in, {std::min(a, b), std::max(a, b)}, third) == 1) return true;
    }
  return false;
}


bool vertex_crossing(const MeshInput& in, const ScaledGeometry& s, long long vtx) {
  const Z3& V = s.vertex(vtx);
  std::vector<std::pair<long long, long long>> link;
  int sign = 0;
  auto face = [&](long long x, long long y) { return sgn(dot3(sub3(s.vertex(x), V), cross3(sub3(s.vertex(y), V), s.u))); };
  if (vertex_link(in, vtx, face, link, sign) != 1) return false;
  // 2D coordinates in the plane ⟂ u: e1 = u × axis, e2 = u × e1.
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (abs(s.u[i]) < abs(s.u[k])) k = i;
  Z3 axis{0, 0, 0};
  axis[k] = 1;
  const Z3 e1 = cross3(s.u, axis), e2 = cross3(s.u, e1);
  auto flat = [&](long long i) {
    const Z3 w = sub3(s.vertex(i), V);
    return ZPoint2{dot3(w, e1), dot3(w, e2)};
  };
  int winding = 0;
  const ZPoint2 origin{0, 0};
  for (const auto& e : link) {
    const ZPoint2 a = flat(e.first), b = flat(e.second);
    const int o = sgn(orient(a, b, origin));
    if (o == 0 && on_segment(a, b, origin)) return false;
    if (sgn(a.y) <= 0) {
      if (sgn(b.y) > 0 && o > 0) ++winding;
    } else if (sgn(b.y) <= 0 && o < 0) {
      --winding;
    }
  }
  return winding == 1 || winding == -1;
}

}  // namespace polygon_stage

using namespace polygon_stage;

std::vector<int> degenerate_triangles(const std::array<double, 3>* vertices, int vertex_count,
                                      const std::array<long long, 3>* triangles, int triangle_count) {
  const double zero[3] = {0, 0, 0};
  std::optional<ScaledGeometry> s;  // made only for a triangle the double filter cannot prove
  std::vector<int> out;
  for (int i = 0; i < triangle_count; ++i) {
    const auto& t = triangles[i];
    if (proven_nondegenerate(vertices[t[0]], vertices[t[1]], vertices[t[2]])) continue;
    if (!s) s = scale_all(zero, zero, vertices, vertex_count);  // exact: zero area is scale-free
    if (is_zero(cross3(sub3(s->vertex(t[1]), s->vertex(t[0])), sub3(s->vertex(t[2]), s->vertex(t[0])))))
      out.push_back(i);
  }
  return out;
}

MeshResult mesh(const MeshInput& given, unsigned formats, Method m) {
  pre::ray(given.o, given.d);
  if (given.triangle_count < 1) throw BadInput("field \"triangles\": a mesh needs at least one triangle");
  // An index is used only where it was made of these very arrays; its
  // making checked their vertices and indices once.
  MeshInput in = given;
  const MeshIndex* ix = in.index;
  if (ix && !(ix->vertices == in.vertices && ix->vertex_count == in.vertex_count && ix->triangles == in.triangles &&
              ix->triangle_count == in.triangle_count))
    ix = in.index = nullptr;
  if (!ix) {
    for (int i = 0; i < in.vertex_count; ++i) pre::finite3(in.vertices[i].data(), "vertices");
    for (int i = 0; i < in.triangle_count; ++i)
      for (long long k : in.triangles[i])
        if (k < 0 || k >= in.vertex_count)
          throw BadInput("field \"triangles\": vertex index " + std::to_string(k) + " out of range");
  }
  // The triangles tried: the index's candidates where triangles it passes
  // over need nothing (culled, untransformed, no degeneracy check left), else
  // all. Either way the answer is the same: a passed-over triangle is one
  // the ray provably misses, which the Plücker cull would have culled or the
  // exact stage found missed.
  thread_local std::vector<int> candidates;
  const std::vector<int>* tried = nullptr;
  if (ix && in.cull && !in.transform && in.checked_nondegenerate) {
    mesh_candidates(*ix, in.o, in.d, candidates);
    tried = &candidates;
  }
  const int tried_count = tried ? static_cast<int>(tried->size()) : in.triangle_count;
  MeshResult r;
  std::vector<std::array<int, 3>> filter_sides;  // the filtered stage's, where it got to, in tried order
  if (m == Method::filtered && !in.transform && in.cull && filtered_mesh(in, tried, formats, r, filter_sides)) return r;
  std::optional<detail::ExactAffine> X;
  if (in.transform) X = detail::checked_affine(*in.transform);
  const ScaledGeometry s = X    ? scale_transformed(in.o, in.d, in.vertices, in.vertex_count, *X, in.space)
                           : ix ? scale_indexed(in.o, in.d, *ix)
                                : scale_all(in.o, in.d, in.vertices, in.vertex_count);
  const bool cull = in.cull && !X;
  struct Hit {
    int tri;
    PlaneHit shot;
    std::vector<Z3> v;
    std::optional<Prepared> pr;  // prepared where needed: the first hit's
  };
  std::vector<Hit> hits;
  filter::Tally culled(decision::triangle_cull), area(decision::triangle_degenerate);
  const LineSides line_sides(in.o, in.d);
  std::optional<SideFilter> dw_sides;
  if (m == Method::filtered && filter::all_in_range(in.o[0], in.o[1], in.o[2], in.d[0], in.d[1], in.d[2]))
    dw_sides.emplace(in.o, in.d);
  for (int j = 0; j < tried_count; ++j) {
    const int i = tried ? (*tried)[j] : j;
    const auto& t = in.triangles[i];
    // The line's sides of the edges, where the filter proves them: by the
    // double bound (every method), then in double-word (the filtered one).
    int sg[3] = {2, 2, 2};
    if (cull && static_cast<std::size_t>(j) < filter_sides.size()) {  // the filtered stage's signs, already taken
      for (int k = 0; k < 3; ++k) sg[k] = filter_sides[j][k];
    } else if (cull) {
      const auto &v0 = in.vertices[t[0]], &v1 = in.vertices[t[1]], &v2 = in.vertices[t[2]];
      if (dw_sides && filter::all_in_range(v0[0], v0[1], v0[2], v1[0], v1[1], v1[2], v2[0], v2[1], v2[2])) {
        dw_sides->triangle(v0, v1, v2, sg);
      } else {
        sg[0] = line_sides.side(v0, v1), sg[1] = line_sides.side(v1, v2), sg[2] = line_sides.side(v2, v0);
      }
    }
    const bool opposite = (sg[0] == 1 || sg[1] == 1 || sg[2] == 1) && (sg[0] == -1 || sg[1] == -1 || sg[2] == -1);
    if (cull && culled(opposite)) {
      // Still validated exactly: a degenerate triangle is an error, culled or not.
      if (!in.checked_nondegenerate &&
          !(m == Method::filtered && area(proven_nondegenerate(in.vertices[t[0]], in.vertices[t[1]], in.vertices[t[2]]))) &&
          is_zero(cross3(sub3(s.vertex(t[1]), s.vertex(t[0])), sub3(s.vertex(t[2]), s.vertex(t[0]))))) {
        r.valid = false;
        r.error = "triangle " + std::to_string(i) + ": degenerate: all vertices are collinear (zero area)";
        return r;
      }
      continue;
    }
    const Z3* tv[3] = {&s.vertex(t[0]), &s.vertex(t[1]), &s.vertex(t[2])};  // the cache does not move
    PlaneHit quick;
    if (quick_triangle(s, tv, sg, quick)) {
      if (quick.has_t) hits.push_back({i, std::move(quick), {*tv[0], *tv[1], *tv[2]}, std::nullopt});
      continue;
    }
    std::vector<Z3> v = {*tv[0], *tv[1], *tv[2]};
    Prepared pr = prepare(v);
    if (!pr.error.empty()) {
      r.valid = false;
      r.error = "triangle " + std::to_string(i) + ": " + pr.error;
      return r;
    }
    PlaneHit sh = shoot(s, v, pr);
    if (sh.verdict == PolygonVerdict::in_plane) {
      r.in_plane = r.in_plane || in_plane_ray_meets(s, pr);
      continue;
    }
    if (sh.has_t) hits.push_back({i, std::move(sh), std::move(v), std::move(pr)});
  }
  if (hits.empty()) return r;
  // The first hit: the smallest p/q; every triangle at it.
  std::size_t best = 0;
  for (std::size_t i = 1; i < hits.size(); ++i)
    if (sgn(Z(hits[i].shot.p * hits[best].shot.q - hits[best].shot.p * hits[i].shot.q)) < 0) best = i;
  if (!hits[best].pr) hits[best].pr = prepare(hits[best].v);  // a nonzero normal: no error
  annotate(s, hits[best].v, *hits[best].pr, hits[best].shot);
  const PlaneHit& b = hits[best].shot;
  r.hit = true;
  round_t(s, b.p, b.q, formats, r.t, r.t_exact);
  r.cancellation_bits = b.cancellation;
  r.grazing = b.grazing;
  std::vector<const Hit*> first;
  for (const auto& h : hits)
    if (sgn(Z(h.shot.p * b.q - b.p * h.shot.q)) == 0) first.push_back(&h);
  r.triangle = first.front()->tri;
  for (const auto* h : first) r.first_hits.push_back(h->tri);
  // On: the contact as the triangles see it, in mesh (global) indices.
  auto global_vertex = [&](const Hit& h, int local) { return in.triangles[h.tri][local]; };
  auto global_edge = [&](const Hit& h, int local) {
    long long a = in.triangles[h.tri][local], c = in.triangles[h.tri][(local + 1) % 3];
    return std::pair<long long, long long>{std::min(a, c), std::max(a, c)};
  };
  bool all_edge = true, all_vertex = true;
  for (const auto* h : first) {
    all_edge = all_edge && h->shot.verdict == PolygonVerdict::edge && global_edge(*h, h->shot.where) == global_edge(*first[0], first[0]->shot.where);
    all_vertex = all_vertex && h->shot.verdict == PolygonVerdict::vertex &&
                 global_vertex(*h, h->shot.where) == global_vertex(*first[0], first[0]->shot.where);
  }
  auto V3 = [&](long long i) { return s.vertex(i); };
  if (all_edge) {
    r.on = Contact::edge;
    const auto e = global_edge(*first[0], first[0]->shot.where);
    long long third[2];
    const int uses = edge_thirds(in, e, third);
    r.border = uses == 1;
    r.crossing = false;
    if (uses == 2) {
      // The third vertices of the two triangles on the edge, on opposite
      // sides of the plane through the edge and u.
      int side[2];
      for (int k = 0; k < 2; ++k)
        side[k] = sgn(dot3(sub3(V3(e.second), V3(e.first)), cross3(sub3(V3(third[k]), V3(e.first)), s.u)));
      r.crossing = side[0] * side[1] < 0;
    }
  } else if (all_vertex) {
    r.on = Contact::vertex;
    const long long vtx = global_vertex(*first[0], first[0]->shot.where);
    r.border = vertex_on_border(in, vtx);
    r.crossing = !r.border && vertex_crossing(in, s, vtx);
  } else {
    r.on = Contact::face;
    if (formats & kNormal) r.normal = face_normal(hits[best].pr->normal, X ? &*X : nullptr, in.space, formats);
  }
  return r;
}

}  // namespace graze::exact

