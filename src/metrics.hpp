// src/metrics.hpp — one routine's answer on one case against the exact one,
// and the figures aggregated over a run (DESIGN.md, "Contract: metrics").
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "exact/oracle.hpp"
#include "src/case.hpp"
#include "src/registry.hpp"

namespace graze {

// The exact answer to a case, whatever its kind, rounded to the requested
// formats.
struct Exact {
  bool supported = true;  // false: no oracle for this kind yet
  std::string verdict;
  bool boundary = false;  // tangent, on-surface; the quadratic's one, degenerate
  bool has_t = false;     // ray kinds: hit, tangent, on-surface
  exact::Rounded t;
  int root_count = 0;
  exact::Rounded roots[2];
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  double grazing = std::numeric_limits<double>::quiet_NaN();
  // Polyhedra: t is t0 (hit, touch); inside: the origin is inside, and t1
  // is where the ray leaves (also for hits; +inf when unbounded).
  bool inside = false;
  bool either = false;  // origin on the boundary going in: inside or hit at 0 are both right
  bool has_t1 = false;
  exact::Rounded t1;
  exact::PolyhedronResult poly;  // the whole answer, for classify
  // Polygons and meshes.
  bool valid = true;  // false: the input is not a valid polygon/mesh (error says why)
  std::string error;
  bool convex = true;
  bool seam = false;  // mesh: hit on a shared (non-border) edge or vertex
  exact::PolygonResult polygon;
  exact::MeshResult mesh;
};

// The oracle's plain-struct inputs for a case.
exact::SphereInput sphere_input(const Case& c);
exact::QuadricInput quadric_input(const Case& c);
exact::PolyhedronInput polyhedron_input(const Case& c);
exact::PolygonInput polygon_input(const Case& c);
exact::MeshInput mesh_input(const Case& c);

Exact oracle(const Case& c, unsigned formats, exact::Method method = exact::Method::fast);

// Bits of error log2(1 + ulps) and the ulps, of x against the exact y, both
// of type T. A non-finite x where y is finite is the format's full width.
struct Error {
  double ulps = 0;
  double bits = 0;
};
template <class T> Error error_of(T x, T y);
Error error_of(Scalar s, long double x, long double y);
long double rounded_in(const exact::Rounded& r, Scalar s);
// Hex-float text of a value of the routine's type carried as long double.
std::string hex_in(Scalar s, long double v);

struct Outcome {
  enum Class { invalid, boundary, strict } cls = invalid;
  bool false_hit = false, false_miss = false, wrong_root = false;
  bool has_error = false;  // ulps/bits below are meaningful
  Error err;
  long double routine_t = 0, exact_t = 0;  // the values compared, for reports
  bool boundary_hit = false;  // on a boundary case, the routine answered hit
  bool seam = false;          // mesh: the exact hit is on a shared edge or vertex
  bool crack = false;         // ... and the routine missed every triangle
  bool double_hit = false;    // ... and the routine hit two or more of the triangles there
  bool misclassified() const { return false_hit || false_miss || wrong_root; }
};

// `ex` is the oracle on the inputs rounded to the routine's type;
// `expression` the exact value of a Herbie expression (when the routine is
// one; nullopt where it is not real).
Outcome evaluate(const Routine& r, const Answer& a, const Exact& ex,
                 const std::optional<exact::Rounded>& expression);

// A 95% Wilson score interval for k successes in n trials.
struct Interval {
  double rate = 0, lo = 0, hi = 0;
};
Interval wilson(std::uint64_t k, std::uint64_t n);

// A bounded, mergeable record of a distribution of errors, so that a run of
// any length keeps constant memory and shards merge in any order to the same
// figures. Errors are kept by ulps: exactly below 2^16 ulps, in bins of
// 1/64 bit above (quantiles there are the bin's lower edge, within 1.1%);
// for plain bit counts (cancellation, per-bucket errors), in bins of 1/8
// bit. The mean is a
// fixed-point sum (2^-32 bit), exact under reordering; the max is exact.
class Hist {
 public:
  enum Mode { ulps, bits };
  explicit Hist(Mode m = ulps) : mode_(m) {}
  void add_ulps(double ulps, double bits);  // mode ulps
  void add_bits(double bits);               // mode bits
  void merge(const Hist& h);
  std::uint64_t count() const { return n_; }
  double mean_bits() const;
  double max_bits() const { return max_bits_; }
  double max_ulps() const { return max_ulps_; }
  double quantile_bits(double q) const;
  double quantile_ulps(double q) const;
  // [[bits, count], ...] in bins of `width` bits (lower edges).
  nlohmann::json histogram(double width) const;
  nlohmann::json state() const;
  static Hist from_state(const nlohmann::json& j);

 private:
  std::int64_t key_of(double ulps, double bits) const;
  double ulps_of(std::int64_t key) const;
  double bits_of(std::int64_t key) const;
  std::int64_t quantile_key(double q) const;
  Mode mode_;
  std::map<std::int64_t, std::uint64_t> bins_;
  std::uint64_t n_ = 0;
  __int128 sum_ = 0;  // Σ round(bits · 2^32)
  double max_bits_ = 0, max_ulps_ = 0;
};

// Figures over a run for one routine. Deterministic whatever the order in
// which cases were added (shards merged in any order give the same figures).
struct Bucket {
  std::uint64_t cases = 0, strict = 0, misclassified = 0, false_hit = 0, false_miss = 0, errors = 0;
  std::uint64_t boundary = 0, boundary_hits = 0;
  Hist bits{Hist::bits};  // 1/8-bit bins: a bucket reports mean, p99 and max
  void add(const Outcome& o);
  void merge(const Bucket& b);
};

struct WorstCase {
  std::uint64_t index = 0;  // order of the case in the run: ties go to the first
  double bits = 0;
  std::string reason;  // false_hit, false_miss, wrong_root, error
  nlohmann::json item;
};

struct RoutineStats {
  std::uint64_t cases = 0, strict = 0, boundary = 0, invalid = 0;
  std::uint64_t false_hit = 0, false_miss = 0, wrong_root = 0;
  std::uint64_t boundary_hits = 0;  // boundary cases the routine called a hit
  std::uint64_t seams = 0, cracks = 0, double_hits = 0;  // meshes
  Hist errors{Hist::ulps};
  Hist cancellation{Hist::bits};
  Hist input_ulps{Hist::ulps};  // exact answer moved by rounding the inputs to the type
  std::uint64_t input_verdict_changes = 0, input_compared = 0;
  std::map<std::pair<int, int>, Bucket> by_grazing;  // (side, floor(log2|g|))
  std::map<double, Bucket> by_sweep;
  std::string sweep_name;
  std::vector<WorstCase> worst_errors, worst_misclassified;

  void add(std::uint64_t index, const Case& c, const Outcome& o, const Exact& ex, const Routine& r);
  void merge(RoutineStats&& other);
  nlohmann::json summary(const Routine& r) const;
  // The whole state (for a findings store), and back.
  nlohmann::json state() const;
  static RoutineStats from_state(const nlohmann::json& j);
};

inline constexpr std::size_t kWorstKept = 5;

}  // namespace graze
