// src/metrics.cpp
#include "src/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "float/format.hpp"

namespace graze {

exact::SphereInput sphere_input(const Case& c) {
  exact::SphereInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
    in.center[i] = c.center[i];
  }
  in.radius = c.radius;
  return in;
}

exact::QuadricInput quadric_input(const Case& c) {
  exact::QuadricInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  for (int i = 0; i < 10; ++i) in.coef[i] = c.quadric[i];
  return in;
}

exact::PolyhedronInput polyhedron_input(const Case& c) {
  exact::PolyhedronInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  in.halfspaces = c.halfspaces.data();
  in.count = static_cast<int>(c.halfspaces.size());
  return in;
}

exact::PolygonInput polygon_input(const Case& c) {
  exact::PolygonInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  in.vertices = c.vertices.data();
  in.count = static_cast<int>(c.vertices.size());
  return in;
}

exact::MeshInput mesh_input(const Case& c) {
  exact::MeshInput in{};
  for (int i = 0; i < 3; ++i) {
    in.o[i] = c.ray.o[i];
    in.d[i] = c.ray.d[i];
  }
  in.vertices = c.vertices.data();
  in.vertex_count = static_cast<int>(c.vertices.size());
  in.triangles = c.triangles.data();
  in.triangle_count = static_cast<int>(c.triangles.size());
  return in;
}

namespace {

Exact from_polygon(exact::PolygonResult r) {
  Exact e;
  e.valid = r.valid;
  e.error = r.error;
  e.verdict = r.valid ? std::string(exact::to_string(r.verdict)) : "invalid";
  e.boundary = exact::is_boundary(r.verdict);
  e.has_t = r.has_t;
  e.t = r.t;
  e.convex = r.convex;
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  e.polygon = std::move(r);
  return e;
}

Exact from_mesh(exact::MeshResult r) {
  Exact e;
  e.valid = r.valid;
  e.error = r.error;
  e.verdict = r.valid ? (r.hit ? "hit" : "miss") : "invalid";
  e.has_t = r.hit;
  e.t = r.t;
  const bool shared = r.hit && (r.on == exact::Contact::edge || r.on == exact::Contact::vertex);
  e.boundary = r.in_plane || (shared && (r.border || !r.crossing));
  e.seam = shared && !r.border && r.crossing && !r.in_plane;
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  e.mesh = std::move(r);
  return e;
}

Exact from_poly(exact::PolyhedronResult r) {
  Exact e;
  e.verdict = std::string(exact::to_string(r.verdict));
  e.boundary = r.boundary;
  e.has_t = r.has_t0;
  e.t = r.t0;
  e.has_t1 = r.has_t1;
  e.t1 = r.t1;
  e.inside = r.verdict == exact::PolyVerdict::inside || r.verdict == exact::PolyVerdict::inside_unbounded;
  e.either = e.inside && r.origin_on_boundary;
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  e.poly = std::move(r);
  return e;
}

Exact from_ray(const exact::RayQuadricResult& r) {
  Exact e;
  e.verdict = std::string(exact::to_string(r.verdict));
  e.boundary = exact::is_boundary(r.verdict);
  e.has_t = r.has_t;
  e.t = r.t;
  e.root_count = r.root_count;
  e.roots[0] = r.roots[0];
  e.roots[1] = r.roots[1];
  e.cancellation_bits = r.cancellation_bits;
  e.grazing = r.grazing;
  return e;
}

}  // namespace

Exact oracle(const Case& c, unsigned formats, exact::Method method) {
  switch (c.kind) {
    case Kind::sphere: return from_ray(exact::sphere(sphere_input(c), formats, method));
    case Kind::quadric: return from_ray(exact::quadric(quadric_input(c), formats, method));
    case Kind::quadratic: {
      auto q = exact::quadratic(c.quadratic[0], c.quadratic[1], c.quadratic[2], formats, method);
      Exact e;
      e.verdict = std::string(exact::to_string(q.verdict));
      e.boundary = q.verdict == exact::QuadraticVerdict::one || q.verdict == exact::QuadraticVerdict::degenerate;
      e.root_count = q.root_count;
      e.roots[0] = q.roots[0];
      e.roots[1] = q.roots[1];
      e.cancellation_bits = q.cancellation_bits;
      e.grazing = q.grazing;
      return e;
    }
    case Kind::polyhedron: return from_poly(exact::polyhedron(polyhedron_input(c), formats));
    case Kind::polygon: return from_polygon(exact::polygon(polygon_input(c), formats));
    case Kind::mesh: return from_mesh(exact::mesh(mesh_input(c), formats));
  }
}

template <class T>
Error error_of(T x, T y) {
  Error e;
  if (std::isnan(x) || (std::isinf(x) && !std::isinf(y)) || std::isnan(y)) {
    e.bits = fp::format_width<T>();
    e.ulps = std::ldexp(1.0, fp::format_width<T>()) - 1;
    return e;
  }
  const unsigned __int128 u = fp::ulp_distance(x, y);
  e.ulps = static_cast<double>(u);
  e.bits = static_cast<double>(std::log2(1.0L + static_cast<long double>(u)));
  return e;
}
template Error error_of<float>(float, float);
template Error error_of<double>(double, double);
template Error error_of<long double>(long double, long double);

Error error_of(Scalar s, long double x, long double y) {
  switch (s) {
    case Scalar::f32: return error_of<float>(static_cast<float>(x), static_cast<float>(y));
    case Scalar::f64: return error_of<double>(static_cast<double>(x), static_cast<double>(y));
    case Scalar::f80: return error_of<long double>(x, y);
  }
  return {};
}

long double rounded_in(const exact::Rounded& r, Scalar s) {
  switch (s) {
    case Scalar::f32: return r.f32;
    case Scalar::f64: return r.f64;
    case Scalar::f80: return r.f80;
  }
  return 0;
}

Outcome evaluate(const Routine& r, const Answer& a, const Exact& ex,
                 const std::optional<exact::Rounded>& expression) {
  Outcome o;
  if (!ex.supported) return o;
  const Scalar s = r.type;
  if (r.shape == Shape::expression) {
    if (!expression) return o;  // not a real number: Herbie leaves it out
    o.cls = Outcome::strict;
    o.has_error = true;
    o.exact_t = rounded_in(*expression, s);
    o.routine_t = a.value;
    o.err = error_of(s, a.value, o.exact_t);
    return o;
  }
  if (!a.applicable || !ex.valid) return o;  // invalid: the routine does not apply here
  if (r.convex_only && !ex.convex) return o;
  if (ex.boundary) {
    o.cls = Outcome::boundary;
    o.boundary_hit = a.hit;
    return o;
  }
  o.cls = Outcome::strict;
  if (r.shape == Shape::interval) {
    const bool exact_hit = ex.has_t || ex.inside;
    if (!exact_hit) {
      o.false_hit = a.hit;
      return o;
    }
    if (!a.hit) {
      o.false_miss = true;
      return o;
    }
    if (a.inside != ex.inside && !ex.either) {
      o.wrong_root = true;  // entering taken for inside, or the reverse
      return o;
    }
    // The worse of t0 (hits) and t1.
    o.has_error = true;
    o.exact_t = rounded_in(ex.t1, s);
    o.routine_t = a.t1;
    o.err = error_of(s, a.t1, o.exact_t);
    if (!ex.inside && !a.inside) {
      const long double e0 = rounded_in(ex.t, s);
      const Error err0 = error_of(s, a.t, e0);
      if (err0.ulps >= o.err.ulps) {
        o.err = err0;
        o.exact_t = e0;
        o.routine_t = a.t;
      }
    }
    return o;
  }
  if (r.family == Kind::mesh && ex.seam) {
    o.seam = true;
    o.crack = !a.hit;
    int n = 0;
    for (int t : a.hit_triangles)
      for (int f : ex.mesh.first_hits) n += t == f;
    o.double_hit = n >= 2;
  }
  if (r.shape == Shape::ray) {
    if (!ex.has_t) {
      o.false_hit = a.hit;
      return o;
    }
    if (!a.hit) {
      o.false_miss = true;
      return o;
    }
    o.exact_t = rounded_in(ex.t, s);
    o.routine_t = a.t;
    o.has_error = true;
    o.err = error_of(s, a.t, o.exact_t);
    // Which root: the other real root of the ray's quadratic is nearer.
    if (ex.root_count == 2) {
      const long double r0 = rounded_in(ex.roots[0], s), r1 = rounded_in(ex.roots[1], s);
      const long double other = (r0 == o.exact_t) ? r1 : r0;
      if (other != o.exact_t && !std::isnan(a.t) &&
          error_of(s, a.t, other).ulps < o.err.ulps)
        o.wrong_root = true;
    }
    return o;
  }
  // Shape::roots: none / linear / two.
  if (ex.root_count == 0) {
    o.false_hit = a.root_count > 0;
    return o;
  }
  if (a.root_count == 0) {
    o.false_miss = true;
    return o;
  }
  if (a.root_count != ex.root_count) {
    o.wrong_root = true;  // a double root reported for two simple ones, or the reverse
    return o;
  }
  o.has_error = true;
  for (int i = 0; i < ex.root_count; ++i) {
    const long double e = rounded_in(ex.roots[i], s);
    Error err = error_of(s, a.roots[i], e);
    if (i == 0 || err.ulps > o.err.ulps) {
      o.err = err;
      o.exact_t = e;
      o.routine_t = a.roots[i];
    }
  }
  return o;
}

Interval wilson(std::uint64_t k, std::uint64_t n) {
  Interval iv;
  if (n == 0) return iv;
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, nn = static_cast<double>(n);
  const double den = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / den;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / den;
  iv.rate = p;
  iv.lo = std::max(0.0, centre - half);
  iv.hi = std::min(1.0, centre + half);
  return iv;
}

void Bucket::add(const Outcome& o) {
  ++cases;
  if (o.cls == Outcome::boundary) {
    ++boundary;
    boundary_hits += o.boundary_hit;
  }
  if (o.cls != Outcome::strict) return;
  ++strict;
  if (o.misclassified()) ++misclassified;
  if (o.false_hit) ++false_hit;
  if (o.false_miss) ++false_miss;
  if (o.has_error) {
    ++errors;
    bits.push_back(o.err.bits);
  }
}

void Bucket::merge(const Bucket& b) {
  cases += b.cases;
  strict += b.strict;
  misclassified += b.misclassified;
  false_hit += b.false_hit;
  false_miss += b.false_miss;
  errors += b.errors;
  boundary += b.boundary;
  boundary_hits += b.boundary_hits;
  bits.insert(bits.end(), b.bits.begin(), b.bits.end());
}

namespace {

// Nearest-rank quantile of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  if (k == 0) k = 1;
  return sorted[std::min(k, sorted.size()) - 1];
}

// Mean of the values, summed in sorted order (deterministic under merging).
double mean_sorted(const std::vector<double>& sorted) {
  if (sorted.empty()) return 0;
  long double s = 0;
  for (double v : sorted) s += v;
  return static_cast<double>(s / sorted.size());
}

std::vector<double> sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

bool worse(const WorstCase& a, const WorstCase& b) {
  if (a.bits != b.bits) return a.bits > b.bits;
  return a.index < b.index;
}
bool earlier(const WorstCase& a, const WorstCase& b) { return a.index < b.index; }

template <class Less>
void keep(std::vector<WorstCase>& v, WorstCase w, Less less) {
  v.push_back(std::move(w));
  std::sort(v.begin(), v.end(), less);
  if (v.size() > kWorstKept) v.resize(kWorstKept);
}

std::string value_hex(Scalar s, long double v) {
  switch (s) {
    case Scalar::f32: return hex(static_cast<float>(v));
    case Scalar::f64: return hex(static_cast<double>(v));
    case Scalar::f80: return hex(v);
  }
  return "";
}

nlohmann::json bucket_json(const Bucket& b) {
  const auto bs = sorted(b.bits);
  nlohmann::json j = {{"cases", b.cases}, {"strict", b.strict}, {"misclassified", b.misclassified},
                      {"false_hit", b.false_hit}, {"false_miss", b.false_miss},
                      {"boundary", b.boundary}, {"boundary_hits", b.boundary_hits}};
  const Interval iv = wilson(b.misclassified, b.strict);
  j["misclassified_rate"] = {{"rate", iv.rate}, {"lo", iv.lo}, {"hi", iv.hi}};
  j["bits"] = {{"mean", mean_sorted(bs)}, {"max", bs.empty() ? 0.0 : bs.back()}, {"p99", quantile(bs, 0.99)}};
  return j;
}

}  // namespace

void RoutineStats::add(std::uint64_t index, const Case& c, const Outcome& o, const Exact& ex, const Routine& r) {
  ++cases;
  if (!c.sweep_name.empty()) sweep_name = c.sweep_name;
  switch (o.cls) {
    case Outcome::invalid: ++invalid; return;
    case Outcome::boundary:
      ++boundary;
      boundary_hits += o.boundary_hit;
      break;
    case Outcome::strict: ++strict; break;
  }
  if (o.false_hit) ++false_hit;
  if (o.false_miss) ++false_miss;
  if (o.wrong_root) ++wrong_root;
  seams += o.seam;
  cracks += o.crack;
  double_hits += o.double_hit;
  if (o.cls == Outcome::strict && std::isfinite(ex.cancellation_bits)) cancellation.push_back(ex.cancellation_bits);
  if (o.has_error) {
    ulps.push_back(o.err.ulps);
    bits.push_back(o.err.bits);
  }
  if (!std::isnan(ex.grazing)) {
    const double g = ex.grazing;
    const int side = g < 0 ? -1 : (g > 0 ? 1 : 0);
    const int e = g == 0 ? 0 : std::ilogb(g);
    by_grazing[{side, e}].add(o);
  }
  if (!std::isnan(c.sweep)) by_sweep[c.sweep].add(o);

  auto item = [&](const char* reason) {
    WorstCase w;
    w.index = index;
    w.bits = o.has_error ? o.err.bits : 0;
    w.reason = reason;
    w.item = to_json(c);
    nlohmann::json why = {{"routine", r.name}, {"reason", reason}, {"verdict", ex.verdict}};
    if (o.has_error) {
      why["bits"] = o.err.bits;
      why["ulps"] = o.err.ulps;
      why["routine_t"] = value_hex(r.type, o.routine_t);
      why["exact_t"] = value_hex(r.type, o.exact_t);
    }
    if (std::isfinite(ex.cancellation_bits)) why["cancellation_bits"] = ex.cancellation_bits;
    if (!std::isnan(ex.grazing)) why["grazing"] = ex.grazing;
    w.item["graze"] = why;
    return w;
  };
  if (o.misclassified())
    keep(worst_misclassified,
         item(o.crack ? "crack" : o.false_hit ? "false_hit" : o.false_miss ? "false_miss" : "wrong_root"), earlier);
  else if (o.double_hit)
    keep(worst_misclassified, item("double_hit"), earlier);
  else if (o.has_error && o.err.bits > 0 &&
           (worst_errors.size() < kWorstKept || o.err.bits >= worst_errors.back().bits))
    keep(worst_errors, item("error"), worse);
}

void RoutineStats::merge(RoutineStats&& b) {
  cases += b.cases;
  strict += b.strict;
  boundary += b.boundary;
  boundary_hits += b.boundary_hits;
  seams += b.seams;
  cracks += b.cracks;
  double_hits += b.double_hits;
  invalid += b.invalid;
  false_hit += b.false_hit;
  false_miss += b.false_miss;
  wrong_root += b.wrong_root;
  ulps.insert(ulps.end(), b.ulps.begin(), b.ulps.end());
  bits.insert(bits.end(), b.bits.begin(), b.bits.end());
  cancellation.insert(cancellation.end(), b.cancellation.begin(), b.cancellation.end());
  input_ulps.insert(input_ulps.end(), b.input_ulps.begin(), b.input_ulps.end());
  input_verdict_changes += b.input_verdict_changes;
  input_compared += b.input_compared;
  for (auto& [k, v] : b.by_grazing) by_grazing[k].merge(v);
  for (auto& [k, v] : b.by_sweep) by_sweep[k].merge(v);
  if (sweep_name.empty()) sweep_name = b.sweep_name;
  for (auto& w : b.worst_errors) keep(worst_errors, std::move(w), worse);
  for (auto& w : b.worst_misclassified) keep(worst_misclassified, std::move(w), earlier);
}

nlohmann::json RoutineStats::summary(const Routine& r) const {
  using nlohmann::json;
  const auto us = sorted(ulps), bs = sorted(bits), cs = sorted(cancellation), is = sorted(input_ulps);
  const std::uint64_t mis = false_hit + false_miss + wrong_root;
  json j;
  j["routine"] = r.name;
  j["family"] = std::string(to_string(r.family));
  j["variant"] = r.variant;
  j["type"] = std::string(to_string(r.type));
  j["cases"] = cases;
  j["strict"] = strict;
  j["boundary"] = boundary;
  j["boundary_hits"] = boundary_hits;
  j["invalid"] = invalid;
  j["false_hit"] = false_hit;
  j["false_miss"] = false_miss;
  j["wrong_root"] = wrong_root;
  j["misclassified"] = mis;
  const Interval iv = wilson(mis, strict);
  j["misclassified_rate"] = {{"rate", iv.rate}, {"lo", iv.lo}, {"hi", iv.hi}};
  if (r.family == Kind::mesh) {
    const Interval c = wilson(cracks, seams), d = wilson(double_hits, seams);
    j["seams"] = seams;
    j["cracks"] = cracks;
    j["double_hits"] = double_hits;
    j["crack_rate"] = {{"rate", c.rate}, {"lo", c.lo}, {"hi", c.hi}};
    j["double_hit_rate"] = {{"rate", d.rate}, {"lo", d.lo}, {"hi", d.hi}};
  }
  j["errors_measured"] = us.size();
  j["ulps"] = {{"max", us.empty() ? 0.0 : us.back()}, {"median", quantile(us, 0.5)}, {"p99", quantile(us, 0.99)}};
  j["bits"] = {{"mean", mean_sorted(bs)}, {"max", bs.empty() ? 0.0 : bs.back()}, {"p99", quantile(bs, 0.99)},
               {"median", quantile(bs, 0.5)}};
  j["cancellation_bits"] = {{"max", cs.empty() ? 0.0 : cs.back()}, {"mean", mean_sorted(cs)},
                            {"p99", quantile(cs, 0.99)}};
  j["input_rounding"] = {{"compared", input_compared},
                         {"verdict_changes", input_verdict_changes},
                         {"ulps", {{"max", is.empty() ? 0.0 : is.back()}, {"median", quantile(is, 0.5)},
                                   {"p99", quantile(is, 0.99)}}}};
  json g = json::array();
  for (const auto& [k, b] : by_grazing) {
    json e = bucket_json(b);
    e["side"] = k.first < 0 ? "hit" : (k.first > 0 ? "miss" : "tangent");
    e["log2_grazing"] = k.first == 0 ? json(nullptr) : json(k.second);
    g.push_back(e);
  }
  j["by_grazing"] = g;
  if (!by_sweep.empty()) {
    json s = json::array();
    for (const auto& [k, b] : by_sweep) {
      json e = bucket_json(b);
      e["value"] = k;
      s.push_back(e);
    }
    j["by_sweep"] = {{"name", sweep_name}, {"buckets", s}};
  }
  json w = json::array();
  for (const auto& x : worst_misclassified) w.push_back(x.item);
  for (const auto& x : worst_errors) w.push_back(x.item);
  j["worst"] = w;
  return j;
}

}  // namespace graze
