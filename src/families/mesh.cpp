// src/families/mesh.cpp — the mesh family, whole: a ray o + t d against an
// indexed triangle mesh whose shared vertices are shared by index; the first
// hit, and whether a routine cracks or double-hits on a shared edge.
//
//   case      {"kind":"mesh","ray":{..},"vertices":[[x,y,z],...],"triangles":[[i,j,k],...]}
//             or {"kind":"mesh","ray":{..},"mesh_file":"model.off"} (OFF, PLY, OBJ)
//   oracle    exact::mesh (exact/mesh.cpp)
//   routines  the triangle routines (src/families/triangles.hpp) over every
//             triangle, the closest hit kept, every hit recorded
//   judgement a first hit; a hit on the border, in a triangle's plane or
//             grazing a fold is boundary. At a seam (a shared edge or vertex
//             the ray crosses), missing every triangle is a crack and hitting
//             two or more there a double hit.
//   figures   seams, cracks (rate per seam), double hits (rate per seam)
//   generators gen/generators_polygon.cpp
#include "src/families/mesh.hpp"

#include <map>
#include <mutex>

#include "exact/mesh_file.hpp"

#include <algorithm>

#include "float/box.hpp"
#include "float/bvh.hpp"
#include "src/case_fields.hpp"
#include "src/families/adapters.hpp"
#include "src/families/ray_family.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/triangles.hpp"
#include "src/judgement.hpp"

namespace graze {

// The oracle's index of a file's mesh: the BVH routines' builder's tree
// over the doubles (its bounds are min and max of the vertices, exact),
// handed to the oracle, which checks it and walks it with its own
// conservative test. Given `shape` (the file's own index, for its rounded
// twin: the same triangles), its tree is kept and only the boxes are made
// again, leaves from their triangles' vertices and each parent from its
// children (which the builder puts after it).
static std::shared_ptr<const exact::MeshIndex> index_of(const FileMesh& m, std::string& error,
                                                        const exact::MeshIndex* shape = nullptr) {
  std::vector<exact::MeshIndex::Node> nodes;
  std::vector<int> order;
  if (shape) {
    nodes = shape->nodes, order = shape->order;
    const auto& vs = m.vertices.get();
    const auto& ts = m.triangles.get();
    for (std::size_t i = nodes.size(); i-- > 0;) {
      auto& n = nodes[i];
      for (int k = 0; k < 3; ++k) n.lo[k] = INFINITY, n.hi[k] = -INFINITY;
      auto grow = [&](const double* lo, const double* hi) {
        for (int k = 0; k < 3; ++k) n.lo[k] = std::min(n.lo[k], lo[k]), n.hi[k] = std::max(n.hi[k], hi[k]);
      };
      if (n.left < 0) {
        for (int j = n.first; j < n.first + n.count; ++j)
          for (long long v : ts[static_cast<std::size_t>(order[j])]) grow(vs[v].data(), vs[v].data());
      } else {
        grow(nodes[n.left].lo, nodes[n.left].hi);
        grow(nodes[n.right].lo, nodes[n.right].hi);
      }
    }
  } else {
    std::vector<fp::Vec3<double>> v;
    v.reserve(m.vertices.size());
    for (const auto& p : m.vertices.get()) v.push_back({p[0], p[1], p[2]});
    fp::Bvh<double> tree = fp::build_bvh(v, m.triangles.get());
    nodes.resize(tree.nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const auto& t = tree.nodes[i];
      auto& n = nodes[i];
      n.lo[0] = t.box.lo.x, n.lo[1] = t.box.lo.y, n.lo[2] = t.box.lo.z;
      n.hi[0] = t.box.hi.x, n.hi[1] = t.box.hi.y, n.hi[2] = t.box.hi.z;
      n.left = t.left, n.right = t.right, n.first = t.first, n.count = t.count;
    }
    order = std::move(tree.order);
  }
  return exact::index_mesh(m.vertices.data(), static_cast<int>(m.vertices.size()), m.triangles.data(),
                           static_cast<int>(m.triangles.size()), std::move(nodes), std::move(order), error);
}

std::shared_ptr<const FileMesh> load_mesh_file(const std::string& path, std::string& error) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const FileMesh>> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (auto it = loaded.find(path); it != loaded.end()) return it->second;
  exact::MeshFile f = exact::read_mesh_file(path);
  if (!f.error.empty()) {
    error = f.error;
    return nullptr;
  }
  auto m = std::make_shared<FileMesh>();
  m->path = path;
  m->fanned = f.fanned;
  // Zero-area triangles are left out (the oracle refuses them; a scanned
  // mesh has some), once, exactly; the rest need no check per ray.
  const auto bad = exact::degenerate_triangles(f.vertices.data(), static_cast<int>(f.vertices.size()),
                                               f.triangles.data(), static_cast<int>(f.triangles.size()));
  for (auto it = bad.rbegin(); it != bad.rend(); ++it) f.triangles.erase(f.triangles.begin() + *it);
  m->degenerate = static_cast<int>(bad.size());
  if (f.triangles.empty()) {
    error = path + ": every triangle is degenerate";
    return nullptr;
  }
  // The edges, sorted (each once per use), and the seams: those of exactly two uses.
  std::vector<std::array<long long, 2>> edges;
  edges.reserve(3 * f.triangles.size());
  std::vector<char> used(f.vertices.size(), 0);
  for (const auto& t : f.triangles)
    for (int i = 0; i < 3; ++i) {
      used[t[i]] = 1;
      edges.push_back({std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])});
    }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 2) m->seams.push_back(edges[i]);
    i = j;
  }
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) m->used.push_back(static_cast<long long>(i));
  m->vertices = std::move(f.vertices);
  m->triangles = std::move(f.triangles);
  m->index = index_of(*m, error);
  if (!m->index) {
    error = path + ": " + error;
    return nullptr;
  }
  loaded[path] = m;
  return m;
}

const FileMesh* FileMesh::as_float() const {
  std::call_once(twin_made_, [this] {
    auto t = std::make_shared<FileMesh>();
    t->path = path;
    t->rounded = true;
    t->fanned = fanned, t->degenerate = degenerate, t->seams = seams, t->used = used;
    std::vector<Vec3d> v = vertices.get();
    for (auto& p : v)
      for (double& x : p) {
        x = fields::rounded_to_f32(x);  // as fields::Rounder rounds a case's rows
        if (!std::isfinite(x)) return;                 // overflows float: the cases keep their own copies
      }
    t->vertices = std::move(v);
    t->triangles = triangles;  // the same indices, shared
    if (!exact::degenerate_triangles(t->vertices.data(), static_cast<int>(t->vertices.size()), t->triangles.data(),
                                     static_cast<int>(t->triangles.size()))
             .empty())
      return;  // a triangle rounds to zero area: the oracle must meet it case by case
    std::string error;
    t->index = index_of(*t, error, index.get());
    if (t->index) twin_ = std::move(t);
  });
  return twin_.get();
}

const FileMesh* unchanged_file(const MeshCase& c) {
  const FileMesh* f = c.file.get();
  return f && c.vertices.shares_with(f->vertices) && c.triangles.shares_with(f->triangles) ? f : nullptr;
}

exact::MeshInput mesh_input(const MeshCase& c) {
  exact::MeshInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  in.vertices = c.vertices.data();
  in.vertex_count = static_cast<int>(c.vertices.size());
  in.triangles = c.triangles.data();
  in.triangle_count = static_cast<int>(c.triangles.size());
  const FileMesh* f = unchanged_file(c);
  in.checked_nondegenerate = f != nullptr;  // checked when the file was read
  if (f) in.index = f->index.get();
  return in;
}

namespace {

using nlohmann::json;

// Outcome::figures bits, in the order of figures().
enum : std::size_t { kSeam, kCrack, kDoubleHit, kDoubleReport, kTraversalMiss };

// A BVH routine's hierarchy: built once per mesh file and type (the file's
// vertices rounded to T are the same for every case that holds it
// unchanged), per case otherwise (generated meshes are small).
template <class T>
std::shared_ptr<const fp::Bvh<T>> bvh_of(const Case& c, const MeshCase& m, const std::vector<fp::Vec3<T>>& v) {
  const FileMesh* f = m.file.get();
  if (!f || c.view || c.transform || !m.triangles.shares_with(f->triangles) || m.vertices.size() != f->vertices.size())
    return std::make_shared<const fp::Bvh<T>>(fp::build_bvh(v, m.triangles.get()));
  static std::mutex mu;
  static std::map<const FileMesh*, std::shared_ptr<const fp::Bvh<T>>> built;
  std::lock_guard<std::mutex> lock(mu);
  auto& h = built[f];
  if (!h) h = std::make_shared<const fp::Bvh<T>>(fp::build_bvh(v, m.triangles.get()));
  return h;
}

// The box tests a BVH routine is built of (the box family's, float/box.hpp).
template <class Add> void each_box_test(Add&& add) {
  add("slab-naive", [](const auto& r, const auto& b) { return fp::box_slab_naive(r, b); });
  add("kay-kajiya", [](const auto& r, const auto& b) { return fp::box_kay_kajiya(r, b); });
  add("williams", [](const auto& r, const auto& b) { return fp::box_williams(r, b); });
  add("barnes", [](const auto& r, const auto& b) { return fp::box_barnes(r, b); });
  add("barnes-nan-safe", [](const auto& r, const auto& b) { return fp::box_barnes_nan_safe(r, b); });
  add("ize-1ulp", [](const auto& r, const auto& b) { return fp::box_ize(r, b, 1); });
  add("ize-2ulp", [](const auto& r, const auto& b) { return fp::box_ize(r, b, 2); });
  add("pbrt", [](const auto& r, const auto& b) { return fp::box_pbrt(r, b); });
}

bool on_shared(const exact::MeshResult& r) {
  return r.hit && (r.on == exact::Contact::edge || r.on == exact::Contact::vertex);
}
// A seam: a shared (not border) edge or vertex that the ray crosses.
bool is_seam(const exact::MeshResult& r) { return on_shared(r) && !r.border && r.crossing && !r.in_plane; }

// The fields, declared once (src/case_fields.hpp).
struct MeshFields {
  template <class V, class C>
  static void visit(V& v, C& m) {
    v.ray(m.ray);
    v.rows("vertices", m.vertices);
    v.indices("triangles", m.triangles, m.vertices.size());
  }
  static std::string checks(const MeshCase& m) {
    return m.triangles.empty() ? "field \"triangles\": a mesh needs at least one triangle" : std::string();
  }
};

class MeshFamily final : public FieldFamily<MeshCase, MeshFields, RayFamily> {
 public:
  std::string_view name() const override { return "mesh"; }
  std::string grazing_axis() const override { return "|grazing|: the distance of the hit point from the triangle boundary / the longest edge"; }

  Ray* ray(Case& c) const override { return &c.as<MeshCase>().ray; }
  // A mesh file stands for its vertices and triangles: read from it, and
  // written as its name while the case still holds the file's mesh.
  std::any read(const json& obj) const override {
    if (!obj.contains("mesh_file")) return FieldFamily::read(obj);
    MeshCase m;
    m.ray = fields::read_ray(obj);
    const json& f = obj["mesh_file"];
    if (!f.is_string()) throw FieldError("mesh_file", "expected a file name");
    if (obj.contains("vertices") || obj.contains("triangles"))
      throw FieldError("mesh_file", "give either \"mesh_file\" or \"vertices\" and \"triangles\", not both");
    std::string error;
    const auto file = load_mesh_file(f.get<std::string>(), error);
    if (!file) throw FieldError("mesh_file", error);
    m.vertices = file->vertices;
    m.triangles = file->triangles;
    m.file = file;
    return m;
  }
  void write(const Case& c, json& j) const override {
    const auto& m = c.as<MeshCase>();
    if (const FileMesh* f = unchanged_file(m); f && !f->rounded) {
      j["ray"] = fields::write_ray(m.ray);
      j["mesh_file"] = f->path;  // unchanged since it was read: the file's name stands for it
      return;
    }
    FieldFamily::write(c, j);
  }

  // A file's case rounded for the f32 routines: the file's rounded twin
  // (made once, FileMesh::as_float), not a copy per case — the same numbers
  // fields::Rounder gives, and the oracle's index over them.
  Case rounded_to_float(const Case& c) const override {
    const auto& m = c.as<MeshCase>();
    if (const FileMesh* f = unchanged_file(m); f && !f->rounded)
      if (const FileMesh* t = f->as_float()) {
        MeshCase r;
        r.ray = m.ray;
        fields::round_ray_to_f32(r.ray);
        r.vertices = t->vertices;
        r.triangles = t->triangles;
        r.file = std::shared_ptr<const FileMesh>(c.as<MeshCase>().file, t);  // owned with the file
        Case out = c;
        out.data = std::move(r);
        return out;
      }
    return FieldFamily::rounded_to_float(c);
  }
  // A case that still holds its file's mesh (or the file's rounded twin):
  // its vertices and indices were checked when the file was read; the ray
  // is checked here.
  std::string validate(const Case& c) const override {
    const auto& m = c.as<MeshCase>();
    if (!unchanged_file(m)) return FieldFamily::validate(c);
    fields::Checker k;
    k.ray(m.ray);
    return k.error;
  }

  bool has_faces() const override { return true; }
  bool counts(const Routine& r, const Figure& f) const override {
    return f.name != "traversal_miss" || static_cast<bool>(r.leaf_test);
  }
  // Every triangle holding the first hit point must be a front face: at a
  // fold or silhouette one of them is not, and culling may rightly miss.
  bool hit_not_on_front(const Case& c, const ExactAnswer& e) const override {
    const auto& r = e.as<exact::MeshResult>();
    if (!r.hit) return false;
    const auto& m = c.as<MeshCase>();
    for (int t : r.first_hits)
      if (exact::facing(m.ray.d.data(), m.vertices.data(), m.triangles[static_cast<std::size_t>(t)].data(), 3,
                        c.transform ? &*c.transform : nullptr) != -1)
        return true;
    return false;
  }

  ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const override {
    auto in = mesh_input(c.as<MeshCase>());
    set_transform(in, c, formats);
    exact::MeshResult r = exact::mesh(in, formats, m);
    ExactAnswer e;
    e.valid = r.valid;
    e.error = r.error;
    e.verdict = r.valid ? (r.hit ? "hit" : "miss") : "invalid";
    e.has_t = r.hit;
    e.t = r.t;
    e.boundary = r.in_plane || (on_shared(r) && (r.border || !r.crossing));
    e.cancellation_bits = r.cancellation_bits;
    e.grazing = r.grazing;
    e.normal = r.normal;
    if (r.hit && r.t_exact) e.has_surface = true, e.surface_t = r.t, e.surface_exact = r.t_exact;
    e.detail = std::move(r);
    return e;
  }
  // Where the exact hit is (face, edge or vertex), on which triangles, and
  // whether the ray crosses there: classify's fields, which replay shows too.
  static void contact_fields(const exact::MeshResult& m, json& j) {
    j["on"] = std::string(exact::to_string(m.on));
    j["border"] = m.border;
    j["crossing"] = m.crossing;
    j["triangle"] = m.triangle;
    j["triangles_at_hit"] = m.first_hits;
  }
  void describe_exact(const ExactAnswer& e, json& j) const override {
    if (const auto& m = e.as<exact::MeshResult>(); m.hit) contact_fields(m, j);
  }
  // The triangles at the exact hit (at most four), as the routines meet
  // them: Möller–Trumbore's determinant and barycentrics, and the Plücker
  // sides of their edges (exact::mesh_intermediates names them).
  static std::vector<int> replayed_triangles(const ExactAnswer& ex) {
    std::vector<int> v = ex.as<exact::MeshResult>().first_hits;
    if (v.size() > 4) v.resize(4);
    return v;
  }
  std::vector<exact::Quantity> exact_intermediates(const Case& c, const ExactAnswer& ex) const override {
    return exact::mesh_intermediates(mesh_input(c.as<MeshCase>()), replayed_triangles(ex));
  }
  std::vector<FloatQuantity> float_intermediates(const Case& c, Scalar type, const ExactAnswer& ex) const override {
    const auto& mc = c.as<MeshCase>();
    const auto tris = replayed_triangles(ex);
    return adapt::with_type(type, [&]<class T>() {
      std::vector<FloatQuantity> out;
      const auto r = adapt::ray<T>(mc.ray);
      const fp::Vec3<T> m = fp::cross(r.o, r.d);
      for (int t : tris) {
        const auto& tri = mc.triangles[static_cast<std::size_t>(t)];
        fp::Vec3<T> v[3];
        for (int k = 0; k < 3; ++k) {
          const auto& x = mc.vertices[static_cast<std::size_t>(tri[k])];
          v[k] = {static_cast<T>(x[0]), static_cast<T>(x[1]), static_cast<T>(x[2])};
        }
        const std::string k = "tri[" + std::to_string(t) + "] ";
        const auto e1 = v[1] - v[0], e2 = v[2] - v[0], p = fp::cross(r.d, e2), w = r.o - v[0], q = fp::cross(w, e1);
        const T det = fp::dot(e1, p);
        out.push_back({k + "det e1.(d x e2)", det});
        if (det != T(0)) {
          out.push_back({k + "u", fp::dot(w, p) / det});
          out.push_back({k + "v", fp::dot(r.d, q) / det});
        }
        for (int e = 0; e < 3; ++e) {
          const auto& a = v[e];
          const auto& b = v[(e + 1) % 3];
          out.push_back({k + "side " + std::to_string(tri[e]) + "-" + std::to_string(tri[(e + 1) % 3]),
                         fp::dot(r.d, fp::cross(a, b)) + fp::dot(m, b - a)});
        }
      }
      return out;
    });
  }

  void classify(const ExactAnswer& e, json& j) const override {
    RayFamily::classify(e, j);
    const auto& m = e.as<exact::MeshResult>();
    j["t"] = m.hit ? json(hex(m.t.f64)) : json(nullptr);
    if (m.hit) contact_fields(m, j);
    if (m.in_plane) j["in_plane"] = true;
  }

  // The normal (v1 − v0) × (v2 − v0) of the triangle the routine hit.
  std::optional<std::array<long double, 3>> float_normal(const Case& c, Scalar t, const std::array<long double, 3>&,
                                                        const Answer& a) const override {
    const auto& m = c.as<MeshCase>();
    if (a.triangle < 0 || a.triangle >= static_cast<int>(m.triangles.size())) return std::nullopt;
    return adapt::with_type(t, [&]<class T>() -> std::optional<std::array<long double, 3>> {
      const auto& tri = m.triangles[static_cast<std::size_t>(a.triangle)];
      const auto v = adapt::points<T>(c, m.vertices);
      return face_normal_of(c, fp::cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]));
    });
  }
  bool world_strategy() const override { return true; }
  std::shared_ptr<const TypedView> world_view(const Case& c, Scalar t) const override {
    return world_points(c, c.as<MeshCase>().vertices, t);
  }

  void add_routines(std::vector<Routine>& out) const override {
    triangles::each_routine([&](const std::string& variant, const std::string& summary, auto fn) {
      each_type([&]<class T>() {
        out.push_back(make_routine<T>(*this, variant, Shape::ray, summary + ", over every triangle, closest hit",
                                      [fn](const Case& c) {
                                        const auto& m = c.as<MeshCase>();
                                        const auto v = adapt::points<T>(c, m.vertices);
                                        const auto r = adapt::ray<T>(c, m.ray);
                                        Answer a;
                                        for (std::size_t i = 0; i < m.triangles.size(); ++i) {
                                          const auto& t = m.triangles[i];
                                          auto hit = fn(r, v[t[0]], v[t[1]], v[t[2]]);
                                          if (!hit) continue;
                                          a.hit_triangles.push_back(static_cast<int>(i));
                                          if (!a.hit || *hit < a.t) {
                                            a.t = *hit;
                                            a.triangle = static_cast<int>(i);
                                          }
                                          a.hit = true;
                                        }
                                        return a;
                                      }));
        out.back().reports_hits = true;
      });
    });
    // BVH routines: graze's builder (float/bvh.hpp) with a box test of the
    // box family at every node and the watertight triangle test at the
    // leaves, f32 and f64 (a renderer's types). A first-hit answer.
    each_box_test([&](const char* box, auto box_fn) {
      auto add = [&]<class T>() {
        auto tri = [](const auto& r, auto a, auto b, auto c) { return fp::triangle_watertight(r, a, b, c); };
        out.push_back(make_routine<T>(
            *this, std::string("bvh-") + box + "+watertight", Shape::ray,
            std::string("a BVH (median split, exact bounds) with box/") + box +
                " at every node, mesh/watertight at the leaves, nearest first",
            [box_fn, tri](const Case& c) {
              const auto& m = c.as<MeshCase>();
              const auto v = adapt::points<T>(c, m.vertices);
              const auto r = adapt::ray<T>(c, m.ray);
              const auto h = bvh_of<T>(c, m, v);
              const auto hit = fp::traverse(*h, v, m.triangles.get(), r, box_fn, tri);
              Answer a;
              if (hit.hit) a.hit = true, a.t = hit.t, a.triangle = hit.triangle;
              return a;
            }));
        out.back().leaf_test = [tri](const Case& c, int k) -> long double {
          const auto& m = c.as<MeshCase>();
          const auto& t = m.triangles[static_cast<std::size_t>(k)];
          const bool viewed = c.view && !c.view->points.empty();
          auto at = [&](long long i) {
            if (!viewed) return adapt::vec<T>(m.vertices[static_cast<std::size_t>(i)]);
            const auto& p = c.view->points[static_cast<std::size_t>(i)];
            return fp::Vec3<T>{static_cast<T>(p[0]), static_cast<T>(p[1]), static_cast<T>(p[2])};
          };
          const auto s = tri(adapt::ray<T>(c, m.ray), at(t[0]), at(t[1]), at(t[2]));
          return s ? static_cast<long double>(*s) : std::numeric_limits<long double>::quiet_NaN();
        };
      };
      add.template operator()<float>();
      add.template operator()<double>();
    });
  }
  Outcome judge(const Routine& r, const Case& c, const Answer& a, const ExactAnswer& ex, exact::Method) const override {
    if (auto o = settled_before_comparing(a, ex)) return *o;
    std::uint32_t figures = 0;
    const auto& m = ex.as<exact::MeshResult>();
    // A BVH routine that answered a miss, or a triangle away from the first
    // hit (none of the triangles there, nor one sharing a vertex with them:
    // the surface behind a hole), where its own triangle test, run on every
    // triangle without the hierarchy, hits one nearer than what it answered:
    // a box on the ray's path rejected the ray there — a traversal miss.
    // (Every triangle, not only the exact first ones: beside a shared edge
    // the test may put the hit in the neighbour, whose node is then the one
    // that must keep the ray; and a hit on that neighbour is no hole.)
    const auto& mc = c.as<MeshCase>();
    auto at_first_hit = [&](int k) {
      if (k < 0 || static_cast<std::size_t>(k) >= mc.triangles.size()) return false;
      const auto& t = mc.triangles[static_cast<std::size_t>(k)];
      for (int f : m.first_hits) {
        const auto& u = mc.triangles[static_cast<std::size_t>(f)];
        for (long long x : t)
          if (x == u[0] || x == u[1] || x == u[2]) return true;
      }
      return false;
    };
    if (r.leaf_test && m.hit && !ex.boundary && (!a.hit || !at_first_hit(a.triangle)))
      for (std::size_t f = 0; f < mc.triangles.size(); ++f) {
        const long double s = r.leaf_test(c, static_cast<int>(f));
        if (!std::isnan(s) && (!a.hit || s < a.t)) {
          figures |= 1u << kTraversalMiss;
          break;
        }
      }
    if (is_seam(m)) {
      figures |= 1u << kSeam;
      if (!a.hit) figures |= 1u << kCrack;
      int n = 0;
      for (int t : a.hit_triangles)
        for (int f : m.first_hits) n += t == f;
      // Both triangles at a shared edge: a failure only for a routine that
      // promises parity (each crossing once); an enumeration is right to.
      if (n >= 2) figures |= 1u << (r.parity ? kDoubleHit : kDoubleReport);
    }
    Outcome o = judge_first_hit(r.type, a, ex);
    o.figures = figures;
    return o;
  }
  const std::vector<Figure>& figures() const override {
    static const std::vector<Figure> f = {
        {"seam", "seams", "seams", -1, false, "", ""},
        // A crack is a false miss, reported before every other reason.
        {"crack", "cracks", "cracks", 10, true, "seam", "crack_rate"},
        // A double hit is no misclassification (t is right) but a failure of
        // watertightness, reported after the misclassifications.
        {"double_hit", "double_hits", "double hits", 50, false, "seam", "double_hit_rate"},
        // The same for a routine that states no parity contract: an
        // enumeration of every triangle met (all hits) reports both rightly.
        {"double_report", "double_reports", "both triangles reported (no parity contract)", -1, false, "seam",
         "double_report_rate"},
        // A BVH routine's first triangle lost to a box test on the ray's path
        // (its triangle test alone hits it): reported before a crack.
        {"traversal_miss", "traversal_misses", "traversal misses (a box rejected the ray, the triangle test alone hits)", 8,
         true, "", ""},
    };
    return f;
  }

  // prepare(vertices, vertex_count, triangles, triangle_count) → handle, once
  // per mesh; intersect(handle, o, d, &t, &triangle, hits, max_hits, &hit_count).
  bool plugin_encode(const Case& c, PluginCase& p) const override {
    const auto& m = c.as<MeshCase>();
    p.reals = {m.ray.o[0], m.ray.o[1], m.ray.o[2], m.ray.d[0], m.ray.d[1], m.ray.d[2]};
    for (const auto& v : m.vertices) p.reals.insert(p.reals.end(), v.begin(), v.end());
    p.ints.clear();
    for (const auto& t : m.triangles) p.ints.insert(p.ints.end(), t.begin(), t.end());
    return true;
  }
  // A case holding its file's arrays (or their rounded twin) is keyed by
  // the file: its vertices and triangles never change.
  const void* plugin_body_key(const Case& c, double ray[6]) const override {
    const auto& m = c.as<MeshCase>();
    const FileMesh* f = unchanged_file(m);
    if (!f) return nullptr;
    for (int k = 0; k < 3; ++k) ray[k] = m.ray.o[k], ray[3 + k] = m.ray.d[k];
    return f;
  }
  bool plugin_prepares() const override { return true; }
  Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch& s) const override {
    return plugin_abi::with_type(r.type, [&]<class T>() {
      // The ray in T per call; the mesh only when it is prepared.
      T ray[6];
      for (int k = 0; k < 6; ++k) ray[k] = static_cast<T>(in.reals[k]);
      // The mesh is everything but the ray; prepared again only when it
      // changes (compared in place: no copy per ray; not at all where the
      // caller knows it is the last call's).
      const auto mesh_begin = in.reals.begin() + 6;
      const bool same = s.prepared && (in.same_body || (s.mesh_ints == in.ints &&
                                                        std::equal(mesh_begin, in.reals.end(), s.mesh_reals.begin(),
                                                                   s.mesh_reals.end())));
      if (!same) {
        s.reset();
        const auto v = plugin_abi::as<T>(in.reals);
        const auto prepare = reinterpret_cast<void* (*)(const T*, int, const long long*, int)>(r.prepare);
        s.handle = prepare(v.data() + 6, static_cast<int>((in.reals.size() - 6) / 3), in.ints.data(),
                           static_cast<int>(in.ints.size() / 3));
        s.release = reinterpret_cast<void (*)(void*)>(r.release);
        s.mesh_reals.assign(mesh_begin, in.reals.end());
        s.mesh_ints = in.ints;
        s.prepared = true;
      }
      if (!s.handle) return adapt::not_applicable();
      const auto intersect = reinterpret_cast<int (*)(void*, const T*, const T*, T*, int*, int*, int, int*)>(r.intersect);
      const int triangles = static_cast<int>(in.ints.size() / 3);
      std::vector<int>& hits = s.hits;
      hits.resize(static_cast<std::size_t>(triangles));
      T t = 0;
      int first = -1, count = 0;
      const int k = intersect(s.handle, ray, ray + 3, &t, &first, hits.data(), triangles, &count);
      Answer a = plugin_abi::ray_result(k, t);
      if (a.hit && first >= 0 && first < triangles) a.triangle = first;
      if (a.fault.empty() && (r.flags & GRAZE_REPORTS_HITS)) {
        count = std::max(0, std::min(count, triangles));
        a.hit_triangles.assign(hits.begin(), hits.begin() + count);
      }
      return a;
    });
  }


};

}  // namespace

const Family& MeshCase::family() {
  static const MeshFamily f;
  return f;
}

}  // namespace graze
