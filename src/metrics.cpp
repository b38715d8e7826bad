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
  Exact e;  // not reached: every kind is handled above
  e.supported = false;
  e.verdict = "unsupported";
  return e;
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

std::string hex_in(Scalar s, long double v) {
  switch (s) {
    case Scalar::f32: return hex(static_cast<float>(v));
    case Scalar::f64: return hex(static_cast<double>(v));
    case Scalar::f80: return hex(v);
  }
  return "";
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

// ---------------------------------------------------------------- Hist

namespace {
constexpr double kExactUlps = 65536;  // below: one bin per ulp count
constexpr double kBinsPerBit = 64;     // errors (mode ulps, above 2^16 ulps)
constexpr double kCoarseBinsPerBit = 8;  // plain bit counts: cancellation, per-bucket errors
constexpr double kFixed = 4294967296.0;  // 2^32
}  // namespace

std::int64_t Hist::key_of(double ulps, double bits) const {
  if (mode_ == Hist::ulps && ulps < kExactUlps) return static_cast<std::int64_t>(ulps);
  const double base = mode_ == Hist::ulps ? 16.0 : 0.0;
  const double per = mode_ == Hist::ulps ? kBinsPerBit : kCoarseBinsPerBit;
  const std::int64_t k = static_cast<std::int64_t>(std::floor((bits - base) * per));
  return (mode_ == Hist::ulps ? static_cast<std::int64_t>(kExactUlps) : 0) + std::max<std::int64_t>(k, 0);
}
double Hist::bits_of(std::int64_t key) const {
  if (mode_ == Hist::ulps) {
    if (key < static_cast<std::int64_t>(kExactUlps)) return std::log2(1.0 + static_cast<double>(key));
    return 16.0 + static_cast<double>(key - static_cast<std::int64_t>(kExactUlps)) / kBinsPerBit;
  }
  return static_cast<double>(key) / kCoarseBinsPerBit;
}
double Hist::ulps_of(std::int64_t key) const {
  if (key < static_cast<std::int64_t>(kExactUlps)) return static_cast<double>(key);
  return std::exp2(bits_of(key)) - 1;
}
void Hist::add_ulps(double ulps, double bits) {
  ++bins_[key_of(ulps, bits)];
  ++n_;
  sum_ += static_cast<__int128>(std::llround(bits * kFixed));
  max_bits_ = std::max(max_bits_, bits);
  max_ulps_ = std::max(max_ulps_, ulps);
}
void Hist::add_bits(double bits) { add_ulps(0, bits); }
void Hist::merge(const Hist& h) {
  for (const auto& [k, c] : h.bins_) bins_[k] += c;
  n_ += h.n_;
  sum_ += h.sum_;
  max_bits_ = std::max(max_bits_, h.max_bits_);
  max_ulps_ = std::max(max_ulps_, h.max_ulps_);
}
double Hist::mean_bits() const {
  return n_ == 0 ? 0.0 : static_cast<double>(static_cast<long double>(sum_) / kFixed / static_cast<long double>(n_));
}
// Nearest rank: the key holding the ceil(q n)-th value.
std::int64_t Hist::quantile_key(double q) const {
  std::uint64_t rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n_)));
  rank = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  for (const auto& [k, c] : bins_) {
    seen += c;
    if (seen >= rank) return k;
  }
  return bins_.empty() ? 0 : bins_.rbegin()->first;
}
double Hist::quantile_bits(double q) const {
  if (n_ == 0) return 0;
  const std::int64_t k = quantile_key(q);
  return mode_ == Hist::ulps && k < static_cast<std::int64_t>(kExactUlps) ? bits_of(k) : std::min(bits_of(k), max_bits_);
}
nlohmann::json Hist::histogram(double width) const {
  std::map<std::int64_t, std::uint64_t> coarse;
  for (const auto& [k, c] : bins_) coarse[static_cast<std::int64_t>(std::floor(bits_of(k) / width))] += c;
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [k, c] : coarse) a.push_back({static_cast<double>(k) * width, c});
  return a;
}

double Hist::quantile_ulps(double q) const {
  if (n_ == 0) return 0;
  return std::min(ulps_of(quantile_key(q)), max_ulps_);
}
nlohmann::json Hist::state() const {
  nlohmann::json b = nlohmann::json::array();
  for (const auto& [k, c] : bins_) b.push_back({k, c});
  // The sum as two 64-bit halves (JSON has no 128-bit integers).
  const unsigned __int128 u = static_cast<unsigned __int128>(sum_);
  return {{"mode", mode_ == Hist::ulps ? "ulps" : "bits"}, {"n", n_}, {"sum_hi", static_cast<std::uint64_t>(u >> 64)},
          {"sum_lo", static_cast<std::uint64_t>(u)}, {"max_bits", max_bits_}, {"max_ulps", max_ulps_}, {"bins", b}};
}
Hist Hist::from_state(const nlohmann::json& j) {
  Hist h(j.at("mode") == "ulps" ? Hist::ulps : Hist::bits);
  h.n_ = j.at("n").get<std::uint64_t>();
  const unsigned __int128 u = (static_cast<unsigned __int128>(j.at("sum_hi").get<std::uint64_t>()) << 64) |
                              j.at("sum_lo").get<std::uint64_t>();
  h.sum_ = static_cast<__int128>(u);
  h.max_bits_ = j.at("max_bits").get<double>();
  h.max_ulps_ = j.at("max_ulps").get<double>();
  for (const auto& kc : j.at("bins")) h.bins_[kc[0].get<std::int64_t>()] = kc[1].get<std::uint64_t>();
  return h;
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
    bits.add_bits(o.err.bits);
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
  bits.merge(b.bits);
}

namespace {

bool worse(const WorstCase& a, const WorstCase& b) {
  if (a.bits != b.bits) return a.bits > b.bits;
  return a.index < b.index;
}

// The first kWorstKept of each reason (by case index), so that rare
// reasons (cracks) are not crowded out by common ones (false hits).
void keep_first_per_reason(std::vector<WorstCase>& v, WorstCase w) {
  v.push_back(std::move(w));
  std::stable_sort(v.begin(), v.end(), [](const WorstCase& a, const WorstCase& b) {
    return a.reason != b.reason ? a.reason < b.reason : a.index < b.index;
  });
  std::vector<WorstCase> out;
  std::size_t run = 0;
  std::string previous;
  for (std::size_t i = 0; i < v.size(); ++i) {
    run = (i > 0 && v[i].reason == previous) ? run + 1 : 0;
    previous = v[i].reason;  // before v[i] is moved from
    if (run < kWorstKept) out.push_back(std::move(v[i]));
  }
  v = std::move(out);
}

// Whether keep_first_per_reason would keep a case of this reason and index.
bool would_keep_first(const std::vector<WorstCase>& v, const std::string& reason, std::uint64_t index) {
  std::size_t n = 0;
  std::uint64_t last = 0;
  for (const auto& w : v)
    if (w.reason == reason) ++n, last = std::max(last, w.index);
  return n < kWorstKept || index < last;
}

template <class Less>
void keep(std::vector<WorstCase>& v, WorstCase w, Less less) {
  v.push_back(std::move(w));
  std::sort(v.begin(), v.end(), less);
  if (v.size() > kWorstKept) v.resize(kWorstKept);
}


nlohmann::json bucket_json(const Bucket& b) {
  nlohmann::json j = {{"cases", b.cases}, {"strict", b.strict}, {"misclassified", b.misclassified},
                      {"false_hit", b.false_hit}, {"false_miss", b.false_miss},
                      {"boundary", b.boundary}, {"boundary_hits", b.boundary_hits}};
  const Interval iv = wilson(b.misclassified, b.strict);
  j["misclassified_rate"] = {{"rate", iv.rate}, {"lo", iv.lo}, {"hi", iv.hi}};
  j["bits"] = {{"mean", b.bits.mean_bits()}, {"max", b.bits.max_bits()}, {"p99", b.bits.quantile_bits(0.99)}};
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
  if (o.cls == Outcome::strict && std::isfinite(ex.cancellation_bits)) cancellation.add_bits(ex.cancellation_bits);
  if (o.has_error) errors.add_ulps(o.err.ulps, o.err.bits);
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
      why["routine_t"] = hex_in(r.type, o.routine_t);
      why["exact_t"] = hex_in(r.type, o.exact_t);
    }
    if (std::isfinite(ex.cancellation_bits)) why["cancellation_bits"] = ex.cancellation_bits;
    if (!std::isnan(ex.grazing)) why["grazing"] = ex.grazing;
    w.item["graze"] = why;
    return w;
  };
  // The case's JSON is built only when it will be kept (a third of the cases
  // can be misclassified; the cap keeps five of each reason).
  const char* reason = o.crack ? "crack"
                       : o.false_hit ? "false_hit"
                       : o.false_miss ? "false_miss"
                       : o.wrong_root ? "wrong_root"
                       : o.double_hit ? "double_hit"
                                      : nullptr;
  if (reason) {
    if (would_keep_first(worst_misclassified, reason, index)) keep_first_per_reason(worst_misclassified, item(reason));
  }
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
  errors.merge(b.errors);
  cancellation.merge(b.cancellation);
  input_ulps.merge(b.input_ulps);
  input_verdict_changes += b.input_verdict_changes;
  input_compared += b.input_compared;
  for (auto& [k, v] : b.by_grazing) by_grazing[k].merge(v);
  for (auto& [k, v] : b.by_sweep) by_sweep[k].merge(v);
  if (sweep_name.empty()) sweep_name = b.sweep_name;
  for (auto& w : b.worst_errors) keep(worst_errors, std::move(w), worse);
  for (auto& w : b.worst_misclassified) keep_first_per_reason(worst_misclassified, std::move(w));
}

nlohmann::json RoutineStats::summary(const Routine& r) const {
  using nlohmann::json;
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
  j["errors_measured"] = errors.count();
  j["ulps"] = {{"max", errors.max_ulps()}, {"median", errors.quantile_ulps(0.5)}, {"p99", errors.quantile_ulps(0.99)}};
  j["bits"] = {{"mean", errors.mean_bits()}, {"max", errors.max_bits()}, {"p99", errors.quantile_bits(0.99)},
               {"median", errors.quantile_bits(0.5)}};
  j["cancellation_bits"] = {{"max", cancellation.max_bits()}, {"mean", cancellation.mean_bits()},
                            {"p99", cancellation.quantile_bits(0.99)}};
  j["cancellation_histogram"] = cancellation.histogram(1.0);
  j["input_rounding"] = {{"compared", input_compared},
                         {"verdict_changes", input_verdict_changes},
                         {"ulps", {{"max", input_ulps.max_ulps()}, {"median", input_ulps.quantile_ulps(0.5)},
                                   {"p99", input_ulps.quantile_ulps(0.99)}}}};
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

// ---------------------------------------------------------------- state

namespace {
nlohmann::json bucket_state(const Bucket& b) {
  return {{"c", {b.cases, b.strict, b.misclassified, b.false_hit, b.false_miss, b.errors, b.boundary, b.boundary_hits}},
          {"bits", b.bits.state()}};
}
Bucket bucket_from(const nlohmann::json& j) {
  Bucket b;
  const auto& c = j.at("c");
  b.cases = c[0], b.strict = c[1], b.misclassified = c[2], b.false_hit = c[3], b.false_miss = c[4], b.errors = c[5];
  b.boundary = c[6], b.boundary_hits = c[7];
  b.bits = Hist::from_state(j.at("bits"));
  return b;
}
nlohmann::json worst_state(const std::vector<WorstCase>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& w : v) a.push_back({{"index", w.index}, {"bits", w.bits}, {"reason", w.reason}, {"item", w.item}});
  return a;
}
std::vector<WorstCase> worst_from(const nlohmann::json& a) {
  std::vector<WorstCase> v;
  for (const auto& w : a) v.push_back({w.at("index"), w.at("bits"), w.at("reason"), w.at("item")});
  return v;
}
}  // namespace

nlohmann::json RoutineStats::state() const {
  nlohmann::json j;
  j["c"] = {cases, strict, boundary, invalid, false_hit, false_miss, wrong_root, boundary_hits, seams, cracks,
            double_hits, input_verdict_changes, input_compared};
  j["errors"] = errors.state();
  j["cancellation"] = cancellation.state();
  j["input_ulps"] = input_ulps.state();
  nlohmann::json g = nlohmann::json::array();
  for (const auto& [k, b] : by_grazing) g.push_back({k.first, k.second, bucket_state(b)});
  j["by_grazing"] = g;
  nlohmann::json sw = nlohmann::json::array();
  for (const auto& [k, b] : by_sweep) sw.push_back({k, bucket_state(b)});
  j["by_sweep"] = sw;
  j["sweep_name"] = sweep_name;
  j["worst_errors"] = worst_state(worst_errors);
  j["worst_misclassified"] = worst_state(worst_misclassified);
  return j;
}

RoutineStats RoutineStats::from_state(const nlohmann::json& j) {
  RoutineStats s;
  const auto& c = j.at("c");
  s.cases = c[0], s.strict = c[1], s.boundary = c[2], s.invalid = c[3], s.false_hit = c[4], s.false_miss = c[5];
  s.wrong_root = c[6], s.boundary_hits = c[7], s.seams = c[8], s.cracks = c[9], s.double_hits = c[10];
  s.input_verdict_changes = c[11], s.input_compared = c[12];
  s.errors = Hist::from_state(j.at("errors"));
  s.cancellation = Hist::from_state(j.at("cancellation"));
  s.input_ulps = Hist::from_state(j.at("input_ulps"));
  for (const auto& e : j.at("by_grazing")) s.by_grazing[{e[0].get<int>(), e[1].get<int>()}] = bucket_from(e[2]);
  for (const auto& e : j.at("by_sweep")) s.by_sweep[e[0].get<double>()] = bucket_from(e[1]);
  s.sweep_name = j.at("sweep_name").get<std::string>();
  s.worst_errors = worst_from(j.at("worst_errors"));
  s.worst_misclassified = worst_from(j.at("worst_misclassified"));
  return s;
}

}  // namespace graze
