// exact/oracle.hpp — the exact oracle's interface: plain structs of doubles.
//
// Every double is a dyadic rational, so each answer here is a theorem about
// the given doubles, not a higher-precision guess. Verdicts come from exact
// signs (GMP rationals, CGAL's Root_of_2 for square roots); rounded values are
// correctly rounded to nearest, ties to even, in each requested format,
// decided by exact comparison with the midpoints of neighbouring values.
// No CGAL or GMP type crosses this header.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace graze::exact {

// Bad input, one way at every entry point: a violated precondition of the
// contract (a NaN or infinite number, a zero direction, radius ≤ 0, a
// halfspace with a zero normal, fewer than 3 polygon vertices, no triangle
// or a vertex index out of range) throws BadInput naming the field. What
// only exact computation can tell (a polygon not planar or not simple, a
// degenerate triangle) is an answer, not a precondition: the result is
// invalid (valid = false) with the reason. And the oracle never guesses: it
// throws std::logic_error if it ever cannot decide, which is a bug.
struct BadInput : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Which exact method answers. Both are exact and must agree on every case
// (tests/exact/test_methods.cpp checks it):
//  - integer: integers on doubles scaled to a common power of two (GMP mpz, no
//    gcds), verdicts from exact signs (Vieta: the signs of a, b, c give the
//    roots' signs), and rounding settled by a proven MPFR enclosure, falling
//    back to exact comparison where the enclosure straddles a midpoint;
//  - reference: GMP rationals throughout, roots as CGAL Root_of_2, signs and
//    every rounding decision by exact comparison;
//  - filtered: a floating-point stage first (exact/filter.hpp: double-word
//    arithmetic with a proven error bound on every value), answering each
//    decision and rounding only where its bound proves the answer, and the
//    integer method wherever it cannot (tests/exact/test_methods.cpp checks
//    all three agree). Families without a filter yet answer by the integer
//    method; reference differs from integer for the quadric families alone.
enum class Method { integer, reference, filtered };
std::string_view to_string(Method m);  // "integer", "reference", "filtered"

// Per decision of the filtered method (a name such as "quadric.signs"), how
// often its filter answered and how often it fell to the exact stage, over
// the whole process. A decision is counted where it is attempted: a case
// that falls to exact at one decision does not attempt the later ones.
struct DecisionCount {
  std::string name;
  unsigned long long filtered = 0, exact = 0;
};
std::vector<DecisionCount> decision_counts();

// How often the integer method's rounding filter decided alone, and how often
// it fell back to exact comparison (process-wide counters).
struct FilterStats {
  unsigned long long filtered = 0, exact = 0;
};
FilterStats filter_stats();

// Which formats to round results to (a bit mask). kNormal also asks a ray
// family's oracle for the world normal at the first hit (in the formats
// asked for), which costs more than t.
// kWorldPath makes a transformed case's oracle compute on the world path
// (see Affine below) rather than the model path.
// kExactT also asks for the first hit's t as an ExactReal (below), which
// orders hits across objects and families exactly.
enum Format : unsigned {
  kF32 = 1u, kF64 = 2u, kF80 = 4u, kAllFormats = 7u, kNormal = 8u, kWorldPath = 16u, kExactT = 32u
};

// One exact real value, correctly rounded to each requested format; the
// formats not requested hold NaN. Beyond a format's range: ±infinity.
struct Rounded {
  float f32 = std::numeric_limits<float>::quiet_NaN();
  double f64 = std::numeric_limits<double>::quiet_NaN();
  long double f80;
  // f80's quiet NaN stored by its bytes: GCC stores a long double constant
  // through the x87 unit (a load and a store of 10 bytes each), which with
  // the six Rounded of a ray's result was a tenth of the filtered sphere's
  // time (perf); two integer stores give the same value.
  Rounded() noexcept {
    static_assert(std::numeric_limits<long double>::digits == 64, "x87 extended precision");
    const std::uint64_t significand = 0xc000000000000000ULL;  // the integer bit and the quiet bit
    const std::uint16_t exponent = 0x7fff;
    std::memcpy(&f80, &significand, 8);
    std::memcpy(reinterpret_cast<unsigned char*>(&f80) + 8, &exponent, 2);
  }
  template <class T> T get() const;
};
template <> inline float Rounded::get<float>() const { return f32; }
template <> inline double Rounded::get<double>() const { return f64; }
template <> inline long double Rounded::get<long double>() const { return f80; }

// An exact real value (a first hit's t), opaque here (exact/real.hpp):
// a rational, or an algebraic number given by an integer polynomial and an
// isolating interval. What the scene family needs to say which object a
// ray meets first, and whether it meets two at once.
struct ExactReal;
using ExactRealPtr = std::shared_ptr<const ExactReal>;
// sign(a − b), exactly: refines copies of the intervals until they part,
// after a gcd has shown the two unequal (equal values answer 0).
int compare(const ExactReal& a, const ExactReal& b);
// sign(a − x) for a double x, exactly.
int compare(const ExactReal& a, double x);
// The value to about 64 bits (for messages and plots; never a decision).
long double approximate(const ExactReal& a);
// Σ a_i b_i exactly, rounded once to the nearest double (a camera's pixel
// direction).
double dot_rounded(const double* a, const double* b, int n);

// ------------------------------------------------------------ transforms

// A modelling transform x ↦ A x + b, row-major [A | b] (12 doubles): the
// object of a case is given in model space, the scene's object is its image
// under the map, and the ray is in world space, with t the world ray's
// parameter (which the map preserves: o + t d = M(o' + t d') for the model
// ray o' = A⁻¹(o − b), d' = A⁻¹ d). Every ray family's input takes one
// (nullptr: the identity) and the path the oracle computes on: the model
// path (the ray mapped into model space by the exact inverse) or the world
// path (the object mapped into world space exactly). The two are exact and
// agree (tests/exact/test_transform_oracle.cpp); the figures (cancellation,
// grazing) are those of the space computed in. exact/affine.hpp says how
// each stays in integers.
struct Affine {
  double m[12];
};
enum class Space { model, world };
// The exact sign of det A; 0 for a singular map (or a non-finite entry).
int determinant_sign(const Affine& M);
// The exact inverse x ↦ A⁻¹ x − A⁻¹ b, each entry correctly rounded (what an
// instancing API that stores both matrices holds). BadInput if singular.
std::array<Rounded, 12> inverse(const Affine& M, unsigned formats = kAllFormats);
// Which side of a planar ring (a polygon, or a triangle of a mesh: ring[index[i]]
// with index, ring[i] without) the ray d meets, by the exact sign of d·n,
// n = Σ v_i × v_{i+1} (for a triangle (v1 − v0) × (v2 − v0)), in world
// space under `transform` (the model ring mapped by it): −1 the front (the
// ray meets the ring against its normal: the winding counter-clockwise seen
// from the ray's origin), +1 the back, 0 edge-on. What a back-face culling
// routine's contract is judged by (GRAZE_CULL_BACK).
int facing(const double d[3], const std::array<double, 3>* ring, const long long* index, int count,
           const Affine* transform = nullptr);

// The world-space normal at a ray family's first hit, as a unit vector with
// each component correctly rounded (to the formats asked for with kNormal):
// the gradient of the quadric or implicit surface, the polygon's or
// triangle's normal (its winding's, by the right hand), the normal of the
// halfspace or plane that decides t, mapped by the inverse transpose of the
// transform. It faces whichever way the surface's own normal does; it is
// absent (has_normal false) for a miss, a ray in a plane, and where the
// normal is undefined (a zero gradient, an edge or vertex of a polyhedron
// where several halfspaces decide t).
struct Normal {
  bool has_normal = false;
  Rounded n[3];
};

// ------------------------------------------------------------ ray × quadric

enum class RayVerdict { miss, hit, tangent, on_surface };
std::string_view to_string(RayVerdict v);  // "miss", "hit", "tangent", "on-surface"
inline bool is_boundary(RayVerdict v) { return v == RayVerdict::tangent || v == RayVerdict::on_surface; }

struct SphereInput {
  double o[3], d[3], center[3], radius;
  const Affine* transform = nullptr;
  Space space = Space::model;
};
struct QuadricInput {
  double o[3], d[3], coef[10];  // A B C D E F G H J K (C is the xz term)
  const Affine* transform = nullptr;
  Space space = Space::model;
};

struct RayQuadricResult {
  RayVerdict verdict = RayVerdict::miss;
  bool has_t = false;  // hit, tangent, on-surface
  Rounded t;           // the first root t ≥ 0 (0 for on-surface)
  ExactRealPtr t_exact;  // with kExactT: t exactly
  // The real roots of the ray's quadratic a t² + b t + c, of any sign,
  // smaller first; a double root once; none when a = b = 0.
  int root_count = 0;
  Rounded roots[2];
  // Exact cancellation of Δ = b² − 4ac, log2(max(b², |4ac|) / |Δ|) bits:
  // +inf when Δ = 0, NaN when a = 0 (no discriminant).
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  // The grazing parameter, signed, 0 at tangency, > 0 on the miss side.
  // Sphere: the relative distance (h − r)/r of the line from the centre.
  // Quadric: −Δ / max(b², |4ac|). NaN when a = 0. (Rounded to double.)
  double grazing = std::numeric_limits<double>::quiet_NaN();
  int discriminant_sign = 0;  // sign of Δ (0 also when a = 0)
  Normal normal;               // with kNormal, at t (hit, tangent)
};

// Preconditions (BadInput otherwise): finite inputs, d ≠ 0, radius > 0; a
// quadric's coefficients not all zero.
RayQuadricResult sphere(const SphereInput& in, unsigned formats = kAllFormats, Method m = Method::integer);
RayQuadricResult quadric(const QuadricInput& in, unsigned formats = kAllFormats, Method m = Method::integer);

// ------------------------------------------------------------ quadratic

enum class QuadraticVerdict { none, one, two, linear, degenerate };
std::string_view to_string(QuadraticVerdict v);

struct QuadraticResult {
  QuadraticVerdict verdict = QuadraticVerdict::none;
  int root_count = 0;  // none/degenerate 0, one/linear 1, two 2
  Rounded roots[2];    // smaller first
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  double grazing = std::numeric_limits<double>::quiet_NaN();  // −Δ / max(b², |4ac|)
};
QuadraticResult quadratic(double a, double b, double c, unsigned formats = kAllFormats,
                          Method m = Method::integer);

// The exact value of (−b + sign·√(b² − 4ac)) / (2a) (Herbie's quadp for
// sign = +1, quadm for −1); nullopt where it is not a real number (a = 0 or
// b² − 4ac < 0).
std::optional<Rounded> herbie_quadratic(double a, double b, double c, int sign,
                                        unsigned formats = kAllFormats, Method m = Method::integer);
// Where b² − 4ac > 0 and a ≠ 0, that value is one of the quadratic's two
// roots: the larger when sign and a agree (sign/(2a) > 0), else the smaller —
// the one rule of every method and of the expression routines' judge, which
// takes it from the family's own roots.
inline bool herbie_is_larger_root(double a, int sign) { return (sign > 0) == (a > 0); }

// ------------------------------------------------------------ polyhedron

// The ray against the intersection of the closed halfspaces
// a x + b y + c z + d ≤ 0. Along the line o + t u each halfspace reads
// N + t D ≤ 0 with N = n·o + d, D = n·u: D < 0 bounds t from below at
// t* = −N/D (the ray enters), D > 0 from above (it leaves), D = 0 with N > 0
// empties it. T0 = max of the lower bounds (−∞ if none), T1 = min of the
// upper bounds (+∞ if none), intersected with t ≥ 0.
enum class PolyVerdict { miss, hit, touch, inside, inside_unbounded };
std::string_view to_string(PolyVerdict v);  // "miss", "hit", "touch", "inside", "inside-unbounded"

// Where the ray crosses the boundary: on one face, an edge (the planes tied
// there have normals of rank 2), or a vertex (rank 3).
enum class Contact { none, face, edge, vertex };
std::string_view to_string(Contact c);

struct PolyhedronInput {
  double o[3], d[3];
  const std::array<double, 4>* halfspaces;  // a, b, c, d each
  int count;
  const Affine* transform = nullptr;
  Space space = Space::model;
};

struct PolyhedronResult {
  PolyVerdict verdict = PolyVerdict::miss;
  // hit, touch: t0 = T0 > 0 (and t1 = T1, +inf when unbounded); inside,
  // inside-unbounded: t1 = T1 (+inf for inside-unbounded).
  bool has_t0 = false, has_t1 = false;
  Rounded t0, t1;
  ExactRealPtr t0_exact, t1_exact;  // with kExactT: t0, t1 (finite) exactly
  // The halfspaces through which the ray enters (at T0 > 0) and leaves (at
  // T1 < ∞), all of them where several tie (an edge or vertex), and the kind
  // of contact there.
  std::vector<int> enter, leave;
  Contact enter_on = Contact::none, leave_on = Contact::none;
  // A boundary case, where a floating-point routine may answer either way:
  // touch; the ray lying in a face plane (D = 0, N = 0) of a polyhedron it
  // meets; the ray meeting it only at its origin (inside with T1 = 0).
  // An origin on the boundary with the ray going in (T0 = 0 < T1) is not
  // one: "inside" and "hit at t0 = 0" are both right there, and t1 is
  // measured (origin_on_boundary says so).
  bool boundary = false;
  bool in_face_plane = false, origin_on_boundary = false;
  // Exact cancellation, in bits, of N = a ox + b oy + c oz + d and of
  // D = a ux + b uy + c uz (log2(max |term| / |sum|)) over the halfspaces
  // that decide t0 and t1; +inf when one of them is exactly 0 with nonzero
  // terms (the ray parallel to a face, the origin on it).
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  // Signed relative gap (T0 − T1) / max(|T0|, |T1|): 0 at a touch, < 0 when
  // the line crosses the polyhedron, > 0 when it misses; NaN when T0 or T1
  // is infinite or the line is cut off by a parallel halfspace.
  double grazing = std::numeric_limits<double>::quiet_NaN();
  Normal normal;  // with kNormal: the halfspace through which the ray enters at t0, when it is one
};

PolyhedronResult polyhedron(const PolyhedronInput& in, unsigned formats = kAllFormats, Method m = Method::integer);

// ------------------------------------------------------------ polygon, mesh

// The ray against a planar polygon (closed: its boundary belongs to it).
// The polygon must be exactly planar, not degenerate and simple; otherwise
// the result is invalid with an error that says why.
enum class PolygonVerdict { miss, hit, edge, vertex, in_plane };
std::string_view to_string(PolygonVerdict v);  // "miss", "hit", "edge", "vertex", "in-plane"
inline bool is_boundary(PolygonVerdict v) {
  return v == PolygonVerdict::edge || v == PolygonVerdict::vertex || v == PolygonVerdict::in_plane;
}

struct PolygonInput {
  double o[3], d[3];
  const std::array<double, 3>* vertices;
  int count;
  const Affine* transform = nullptr;
  Space space = Space::model;
};

struct PolygonResult {
  bool valid = true;
  std::string error;  // "not planar: vertex 3 is off the plane of the others"
  PolygonVerdict verdict = PolygonVerdict::miss;
  bool has_t = false;  // hit, edge, vertex: the plane parameter
  Rounded t;
  ExactRealPtr t_exact;  // with kExactT: t exactly
  int where = -1;      // edge i (v_i to v_i+1) or vertex i
  bool convex = false;
  // Exact cancellation of the plane numerator n·(v0 − o) and of n·u, in
  // bits (n: Newell's normal), the larger of the two.
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  // Signed distance of the plane point from the polygon's boundary,
  // relative to its longest edge (in the dominant-axis projection), < 0
  // inside; NaN for a ray parallel to the plane. Rounded to double.
  double grazing = std::numeric_limits<double>::quiet_NaN();
  Normal normal;  // with kNormal: Newell's normal of the polygon (hit, edge, vertex)
};
PolygonResult polygon(const PolygonInput& in, unsigned formats = kAllFormats, Method m = Method::integer);
// A polygon's validity alone (PolygonResult::valid and error, for any ray),
// decided by exact predicates on the doubles where they can, else by the
// integers; no decision is counted (generators call it, not the oracle).
// Finite vertices (BadInput otherwise).
bool polygon_valid(const std::array<double, 3>* vertices, int count, std::string* error = nullptr);

// An acceleration structure over a mesh's triangles, built once per mesh
// (a mesh file's, when it is read) and shared by every ray, so that the
// oracle's cost per ray grows with the triangles near the ray, not with all
// of them. Its culling is provably conservative: a node's box holds its
// triangles' vertices (min and max of doubles, exact, checked when the
// index is made), and a box is passed over only where the slab test in
// outward-rounded arithmetic proves that the ray (t ≥ 0) misses the closed
// box — so a triangle the ray meets exactly, even at a vertex or in its
// plane, is never passed over. It also lists the triangles at each vertex
// (an edge's uses, a vertex's link, without a walk over the mesh), and what
// the oracle checks of every vertex once (finite, in the filter's range,
// the vertices' common power of two).
struct MeshIndex {
  struct Node {
    double lo[3], hi[3];
    int left = -1, right = -1;  // children (inner nodes)
    int first = 0, count = 0;   // order[first .. first + count) (leaves)
  };
  std::vector<Node> nodes;  // nodes[0] the root
  std::vector<int> order;   // triangle indices, grouped by leaf
  std::vector<int> at_start, at;  // at[at_start[v] .. at_start[v + 1]): the triangles with vertex v, ascending
  // What it indexes (MeshInput's arrays must be these for it to be used).
  const std::array<double, 3>* vertices = nullptr;
  int vertex_count = 0;
  const std::array<long long, 3>* triangles = nullptr;
  int triangle_count = 0;
  bool in_filter_range = false;  // every vertex within filter::all_in_range
  bool any_nonzero = false;      // a nonzero coordinate, and the least exponent of their low bits
  long low_exponent = 0;
};
// The index of a mesh over a tree the caller built (nodes and order: a
// bounding volume hierarchy over the triangles, any shape); the tree is
// checked — every triangle in exactly one leaf, every node's box holding
// its triangles' vertices — and the vertices (finite) and triangles
// (indices in range). A tree or mesh that fails a check gives nullptr and
// `error`, naming what failed.
std::shared_ptr<const MeshIndex> index_mesh(const std::array<double, 3>* vertices, int vertex_count,
                                            const std::array<long long, 3>* triangles, int triangle_count,
                                            std::vector<MeshIndex::Node> nodes, std::vector<int> order,
                                            std::string& error);
// The triangles whose boxes the ray o + t d (t ≥ 0) may meet, ascending:
// every triangle the ray meets is among them (the slab test's arithmetic
// rounded outward, so a box it passes over is missed exactly).
void mesh_candidates(const MeshIndex& index, const double o[3], const double d[3], std::vector<int>& out);

// An indexed triangle mesh; shared vertices are shared by index.
struct MeshInput {
  double o[3], d[3];
  const std::array<double, 3>* vertices;
  int vertex_count;
  const std::array<long long, 3>* triangles;
  int triangle_count;
  // A filter: triangles whose closure the ray's line provably misses
  // (Plücker side products of opposite signs beyond a rigorous error bound,
  // in double) skip the exact work. It never changes an answer; false runs
  // every triangle exactly (tests compare the two).
  bool cull = true;
  // The caller has checked with degenerate_triangles() that no triangle is
  // degenerate (a mesh file, checked once when read): culled triangles then
  // skip their exact check. Unchecked meshes keep it.
  bool checked_nondegenerate = false;
  const Affine* transform = nullptr;  // the cull is off under a transform
  Space space = Space::model;
  // Where given, and made of these very arrays: the triangles the exact
  // stages try are the index's candidates (with the cull, untransformed,
  // checked_nondegenerate), the triangles at a vertex its lists. Answers
  // are the same as without it (tests compare the two).
  const MeshIndex* index = nullptr;
};

// The triangles of a mesh whose three vertices are exactly collinear (zero
// area), in order.
std::vector<int> degenerate_triangles(const std::array<double, 3>* vertices, int vertex_count,
                                      const std::array<long long, 3>* triangles, int triangle_count);

struct MeshResult {
  bool valid = true;
  std::string error;
  bool hit = false;
  Rounded t;                       // the first hit
  ExactRealPtr t_exact;            // with kExactT: t exactly
  Contact on = Contact::none;      // face, edge or vertex of the mesh
  bool border = false;             // that edge or vertex lies on the mesh's open border
  // The ray crosses the surface there. False where it only grazes: an edge
  // whose two triangles lie on the same side of the plane through the edge
  // and the ray (a fold or silhouette), a vertex whose triangles, seen
  // along the ray, do not wind once around it. Missing every triangle is
  // a crack only where the ray crosses.
  bool crossing = true;
  int triangle = -1;               // the first (lowest-index) triangle hit at t
  std::vector<int> first_hits;     // every triangle whose closure holds the first hit point
  bool in_plane = false;           // the ray lies in the plane of a triangle it meets
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  double grazing = std::numeric_limits<double>::quiet_NaN();
  Normal normal;  // with kNormal: the normal of `triangle` (v1 − v0) × (v2 − v0)
};
MeshResult mesh(const MeshInput& in, unsigned formats = kAllFormats, Method m = Method::integer);

// ------------------------------------------------------------ implicit

// A polynomial surface f(x, y, z) = 0 of degree ≤ 6 against a ray o + t d.
// The surface is given as monomials (coefficients exact doubles) or as a
// named shape that is expanded exactly (its coefficients need not be
// doubles: the tanglecube's 59/5, a torus's R² − r²):
//   torus           ((X² + Y² + Z²) + R² − r²)² − 4R² (the two coordinates
//                   across the axis)², X = x − cx, ...; axis 0, 1 or 2; R > r > 0
//   tanglecube      u⁴ − 5u² + v⁴ − 5v² + w⁴ − 5w² + 59/5, u = X/s, v = Y/s,
//                   w = Z/s, s > 0: the classic x⁴ − 5x² + … + 11.8 = 0
//                   scaled by s about c
//   superellipsoid  (X/a)ⁿ + (Y/b)ⁿ + (Z/c)ⁿ − 1, n ∈ {2, 4, 6}
enum class ImplicitShape { terms, torus, tanglecube, superellipsoid };
std::string_view to_string(ImplicitShape s);  // "terms", "torus", "tanglecube", "superellipsoid"

struct ImplicitTerm {
  double coef;
  int i, j, k;  // x^i y^j z^k, i + j + k ≤ 6
};

struct ImplicitInput {
  double o[3], d[3];
  ImplicitShape shape = ImplicitShape::terms;
  const ImplicitTerm* terms = nullptr;  // terms
  int term_count = 0;
  double center[3] = {0, 0, 0};         // the named shapes
  int axis = 2;                         // torus
  double R = 0, r = 0;                  // torus
  double scale = 1;                     // tanglecube
  double radii[3] = {1, 1, 1};          // superellipsoid
  int exponent = 4;                     // superellipsoid
  const Affine* transform = nullptr;
  Space space = Space::model;
};

// p(t) = f(o + t d) is formed exactly (integers); its real roots are found
// by exact square-free decomposition (Yun) and Sturm sequences, each root
// isolated between dyadic rationals and compared with rounding midpoints by
// exact signs of p. Nothing is approximated but the first guess of each
// rounding (MPFR Newton inside the isolating interval), which is checked.
struct ImplicitResult {
  RayVerdict verdict = RayVerdict::miss;  // hit (odd root), tangent (even root), on-surface (p ≡ 0), miss
  bool has_t = false;
  Rounded t;              // the first root t ≥ 0 (0 for on-surface)
  ExactRealPtr t_exact;   // with kExactT: t exactly
  int multiplicity = 0;   // of that root
  // Every distinct real root t ≥ 0 of p, increasing, with its multiplicity.
  std::vector<Rounded> roots;
  std::vector<int> multiplicities;
  int degree = 0;  // of p(t) (−1 for p ≡ 0)
  // log2 of the first root's condition number Σ|p_i| tⁱ / |t p'(t)|: the
  // bits a backward-stable evaluation of p loses there; +inf at a multiple
  // root; NaN for a miss or a root at t = 0. A figure, in MPFR at 192 bits
  // or, where p's integer coefficients are wider, at their width and 64 bits
  // more; at twice that and more while the figure comes within 64 bits of
  // the precision (two roots closer than the guess's error would cap it), up
  // to 65 536 bits; past that it is a lower bound and cancellation_capped
  // says so. The grazing figure below is taken at the same starting precision.
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  bool cancellation_capped = false;
  // The grazing parameter, signed, 0 at tangency, > 0 on the miss side:
  // over the critical points t_c > 0 of p (p'(t_c) = 0) before the second
  // root ≥ 0 (every one for a miss), the smallest |g| of
  //   g = 2 p(t_c) / (p''(t_c) t_c²),
  // the local quadratic's −(z₁ − z₂)² / (z₁ + z₂)² for the pair of roots
  // z₁, z₂ meeting there (two real roots: < 0; a complex pair: > 0). Where
  // p is flatter (p'' = … = p^(k−1) = 0 at t_c, k even, known exactly from
  // the multiplicity of t_c as a root of p'), the same with the local model
  // p(t_c) + p^(k)(t_c)(t − t_c)^k / k!: |g| = (k! |p / p^(k)|)^(2/k) / t_c²;
  // inflections (k odd) meet no pair and are skipped. 0 exactly when the
  // first root is multiple; NaN with no critical point. A figure: t_c found
  // to about 180 bits, p and p^(k) evaluated in MPFR.
  double grazing = std::numeric_limits<double>::quiet_NaN();
  // With kNormal: ∇f at t (hit, tangent), where ∇f ≠ 0. Each ∂f/∂x_i along
  // the line is a polynomial in t formed exactly; its sign and the unit
  // vector's midpoint comparisons at the algebraic t are exact (a Lipschitz
  // bound on a refined isolating interval, and a gcd for a zero).
  Normal normal;
};
// Preconditions (BadInput otherwise): finite inputs, d ≠ 0, degree ≤ 6 and
// exponents ≥ 0, not every coefficient zero; a torus's R > r > 0 and axis
// 0..2; a tanglecube's s > 0; a superellipsoid's radii > 0 and n ∈ {2,4,6}.
ImplicitResult implicit(const ImplicitInput& in, unsigned formats = kAllFormats);
// The coefficients of p(t) exactly, lowest first, as decimal rationals
// ("-59/5"): for replay and for tests that state p independently.
std::vector<std::string> implicit_polynomial(const ImplicitInput& in);

// ------------------------------------------------------------ intermediates

// A named exact intermediate quantity, for `graze replay`: its sign, its
// value correctly rounded to double (±inf or 0 beyond the range) and the
// bits its final subtraction cancels.
struct Quantity {
  std::string name;  // "a", "b", "c", "discriminant", "numerator", "N[3]", …
  int sign = 0;
  double value = 0;
  double cancellation_bits = 0;
};
std::vector<Quantity> sphere_intermediates(const SphereInput& in);
// For each of the given triangles of a mesh ("tri[i] ..."): Möller–Trumbore's
// determinant e1·(d × e2) and barycentrics u, v, and the line's Plücker
// side of each edge, d·(a × b) + (o × d)·(b − a), whose signs decide a hit.
std::vector<Quantity> mesh_intermediates(const MeshInput& in, const std::vector<int>& triangles);
std::vector<Quantity> quadric_intermediates(const QuadricInput& in);
std::vector<Quantity> quadratic_intermediates(double a, double b, double c);
std::vector<Quantity> polygon_intermediates(const PolygonInput& in);      // Newell plane
std::vector<Quantity> polyhedron_intermediates(const PolyhedronInput& in);  // N and D per halfspace
std::vector<Quantity> implicit_intermediates(const ImplicitInput& in);      // p(t)'s coefficients

// ------------------------------------------------------------ numbers

// A hex-float string ("0x1.8p+1", "-0x1p-1074") as the double it denotes,
// only if it denotes one exactly; otherwise an error message.
struct ParsedHex {
  bool ok = false;
  double value = 0;
  std::string error;
};
ParsedHex parse_hex_double(std::string_view text);

}  // namespace graze::exact
