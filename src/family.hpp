// src/family.hpp — what a family of cases is, once.
//
// graze's pipeline (case → oracle ∥ routine → judgement → statistics →
// store → report) never names a family: it asks the case's Family. A family
// (sphere, polygon, mesh, ...) implements this interface once, in
// src/families/<name>.cpp, which is where a reader sees it whole: its case
// struct and schema, its oracle adapter (exact/), its routines (float/), its
// judgement and figures, its replay quantities (its generators register
// under its name from the generation layer, gen/) and
// its search moves. src/families/family_list.cpp holds the one list of them.
// docs/adding-a-family.md, is the checklist.
#pragma once

#include <any>
#include <memory>
#include <optional>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include <nlohmann/json.hpp>

#include "exact/oracle.hpp"
#include "graze/plugin.h"

namespace graze {

class Family;
struct Routine;
struct Answer;
struct Outcome;

using Vec3d = std::array<double, 3>;

struct Ray {
  Vec3d o{}, d{};
};

// What a transform strategy (src/families/strategies.cpp) gives a routine
// in place of the case's own numbers, computed in the routine's type and
// held exactly as long double: the model-space ray, or the object carried
// into world space. Never read or written; empty parts are the case's own.
struct TypedView {
  bool has_ray = false;
  std::array<long double, 3> o{}, d{};
  std::vector<std::array<long double, 3>> points;  // world vertices (polygon, mesh)
  std::vector<std::array<long double, 4>> planes;  // world planes or halfspaces (plane, polyhedron)
  bool has_quadric = false;
  std::array<long double, 10> quadric{};           // a world quadric (quadric)
  int det_sign = 1;  // of the transform in the routine's type: a mirror reverses a world winding
};

// One case: what every family has (id, the generator's annotations) and the
// family's own struct, held by value in `data` (SphereCase, MeshCase, ...).
struct Case {
  std::string id;  // optional in the input; echoed back
  const Family* family = nullptr;
  std::any data;
  // The generator's nominal grazing parameter, when it has one (the exact
  // one comes from the oracle); NaN when absent.
  double grazing = std::numeric_limits<double>::quiet_NaN();
  // The generator's sweep coordinate, when it sweeps one ("log2_L_over_r",
  // 20): what error is plotted against besides the grazing parameter.
  std::string sweep_name;
  double sweep = std::numeric_limits<double>::quiet_NaN();
  // A ray family's modelling transform (exact/oracle.hpp's Affine): the
  // family's object is in model space, the ray in world space. Read,
  // checked, written and rounded to float here, for every family that
  // takes one (Family::transformable).
  std::optional<exact::Affine> transform;
  // Set only while a strategy runs a routine on a copy of the case.
  std::shared_ptr<const TypedView> view;

  // A case of the family whose struct T is (T::family() names it).
  template <class T> static Case of(T data) {
    Case c;
    c.family = &T::family();
    c.data = std::move(data);
    return c;
  }
  template <class T> const T& as() const {
    if (const T* p = std::any_cast<T>(&data)) return *p;
    throw std::logic_error(std::string("a case read as ") + typeid(T).name() + " that is not one");
  }
  template <class T> T& as() {
    if (T* p = std::any_cast<T>(&data)) return *p;
    throw std::logic_error(std::string("a case read as ") + typeid(T).name() + " that is not one");
  }
  template <class T> bool is() const { return std::any_cast<T>(&data) != nullptr; }
};

// The exact answer to a case, in the terms every family shares, with the
// family's whole oracle result in `detail` (PolyhedronResult, MeshResult,
// ...) for its own judgement and output.
struct ExactAnswer {
  std::string verdict;
  bool valid = true;  // false: not a valid input for this family (error says why: a polygon not planar, ...)
  std::string error;
  bool boundary = false;  // a case where either answer is right (tangent, on an edge, ...)
  bool has_t = false;     // ray families: the first hit's t
  exact::Rounded t;
  exact::Normal normal;   // ray families, when asked for (exact::kNormal): the world normal at t
  // Ray families, with exact::kExactT: the first point of the surface along
  // the ray, t ≥ 0 (the first hit; a solid's exit where the origin is
  // inside it), rounded and exactly. The scene family orders objects by it.
  bool has_surface = false;
  exact::Rounded surface_t;
  exact::ExactRealPtr surface_exact;
  int root_count = 0;  // the real roots of the underlying quadratic, smaller first
  exact::Rounded roots[2];
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  // cancellation_bits is a lower bound only: the figure reached the largest
  // precision the oracle evaluates it at (`graze classify` says so).
  bool cancellation_capped = false;
  double grazing = std::numeric_limits<double>::quiet_NaN();
  std::any detail;
  template <class T> const T& as() const {
    if (const T* p = std::any_cast<T>(&detail)) return *p;
    throw std::logic_error(std::string("an exact answer read as ") + typeid(T).name() + " that is not one");
  }
};

// A figure a family counts beyond the common ones (mesh: seams, cracks,
// double hits). One that is a failure has a rank among the failure reasons
// (src/reasons.hpp) and may be a misclassification; one with `rate_of` is
// reported as a rate over another figure's count (cracks per seam).
struct Figure {
  std::string name;       // the reason or flag: "crack"
  std::string count_key;  // the summary's count: "cracks"
  std::string label;      // for people: "cracks"
  int rank = -1;          // as a failure reason (lower is reported first); −1: a count, not a failure
  bool misclassification = false;
  std::string rate_of;    // a figure's name: the rate's denominator ("seam"); empty: no rate
  std::string rate_key;   // "crack_rate"
};

// A quantity of replay's table computed in a floating-point type.
struct FloatQuantity {
  std::string name;
  long double value;
};

enum class Scalar { f32, f64, f80 };

// A case as a plugin routine's family reads it (include/graze/plugin.h):
// its numbers in the ABI's order, and its integers (a mesh's triangles).
struct PluginCase {
  std::vector<double> reals;
  std::vector<long long> ints;
  // Set where the caller knows that everything after the ray (reals past
  // the first six, and the integers) is the previous call's for this
  // routine (a worker's ray-only record): a prepared mesh is then not
  // compared again.
  bool same_body = false;
};
// What a plugin routine keeps between calls in one process: a mesh's
// prepared handle, rebuilt only when the mesh changes.
struct PluginScratch {
  std::vector<double> mesh_reals;
  std::vector<long long> mesh_ints;
  void* handle = nullptr;
  void (*release)(void*) = nullptr;
  bool prepared = false;
  std::vector<int> hits;  // the every-hit buffer, kept between calls
  void reset() {
    if (handle && release) release(handle);
    handle = nullptr;
    prepared = false;
  }
  ~PluginScratch() { reset(); }
};

// Thrown by Family::read for a bad field; the path names it ("ray.d[2]").
struct FieldError : std::runtime_error {
  FieldError(const std::string& path, const std::string& what)
      : std::runtime_error("field \"" + path + "\": " + what) {}
};

class Family {
 public:
  virtual ~Family() = default;
  // The case kind, the routines' and generators' prefix: "sphere".
  virtual std::string_view name() const = 0;
  // Whether a case may carry "transform" (the ray families), and the
  // case's world-space ray (nullptr for a family without one).
  virtual bool transformable() const { return false; }
  virtual Ray* ray(Case&) const { return nullptr; }
  // The same, read-only (judgement reads the ray without copying the case).
  const Ray* ray(const Case& c) const { return ray(const_cast<Case&>(c)); }
  // The surface normal at p (any orientation the family defines: the
  // gradient, the winding's, the halfspace's outward one), computed in the
  // type s from the object as a routine of that type sees it (c.view's
  // world object when set); the answer says where a family needs more (a
  // mesh's triangle). nullopt: no normal there. Families with a normal get
  // the transform strategies (src/families/strategies.cpp).
  virtual std::optional<std::array<long double, 3>> float_normal(const Case&, Scalar, const std::array<long double, 3>&,
                                                                const Answer&) const {
    return std::nullopt;
  }
  // The object carried into world space in type s, for the @world
  // strategy; nullptr: the family has none (its routines cannot take the
  // world object: an implicit surface, a sphere becoming a quadric).
  virtual std::shared_ptr<const TypedView> world_view(const Case&, Scalar) const { return nullptr; }
  virtual bool world_strategy() const { return false; }  // world_view is implemented
  // What the grazing parameter is for this family, as a plot's axis says it.
  virtual std::string grazing_axis() const { return "|grazing parameter|"; }

  // ---- the case schema (docs/reference.md, "Contract: cases")
  // The family's struct from a JSON object (the kind already checked);
  // throws FieldError naming the field.
  virtual std::any read(const nlohmann::json& obj) const = 0;
  // The contract's preconditions (finite numbers, d ≠ 0, ...): empty when
  // valid, else "field \"radius\": must be > 0".
  virtual std::string validate(const Case& c) const = 0;
  // The family's fields, every number a hex-float string (exact).
  virtual void write(const Case& c, nlohmann::json& j) const = 0;
  // Every input rounded to float and back (what an f32 routine sees).
  virtual Case rounded_to_float(const Case& c) const = 0;

  // ---- the exact oracle (exact/oracle.hpp)
  // Preconditions: validate(c) is empty. Throws std::logic_error only if the
  // oracle cannot decide, which is a bug.
  virtual ExactAnswer oracle(const Case& c, unsigned formats, exact::Method m) const = 0;
  // `graze classify`'s fields beyond id, kind, verdict, cancellation_bits and
  // grazing (t, roots, edge, triangle, ...); t in f64.
  virtual void classify(const ExactAnswer& e, nlohmann::json& out) const = 0;
  // Replay's header beyond verdict, t and roots (a polyhedron's t1).
  virtual void describe_exact(const ExactAnswer&, nlohmann::json&) const {}

  // ---- routines and their judgement
  virtual void add_routines(std::vector<Routine>& out) const = 0;
  // One routine's answer against the exact one. `seen` is the case as the
  // routine saw it (rounded to f32 for f32 routines) and `ex` the oracle on it.
  virtual Outcome judge(const Routine& r, const Case& seen, const Answer& a, const ExactAnswer& ex,
                        exact::Method m) const = 0;
  // Figures beyond the common ones; Outcome::figures has bit i for figures()[i].
  virtual const std::vector<Figure>& figures() const;

  // ---- replay: the quantities where bits are lost (`exact`: the oracle's
  // answer on the case, for a family whose quantities depend on it)
  virtual std::vector<exact::Quantity> exact_intermediates(const Case&, const ExactAnswer&) const { return {}; }
  virtual std::vector<FloatQuantity> float_intermediates(const Case&, Scalar, const ExactAnswer&) const { return {}; }


  // ---- plugins (include/graze/plugin.h): families with a C ABI
  // The case's numbers as the family's ABI function reads them; false: the
  // family has no plugin ABI.
  virtual bool plugin_encode(const Case&, PluginCase&) const { return false; }
  // An identity of everything plugin_encode gives after the ray, where the
  // case holds it in an object that never changes (a mesh file's arrays),
  // with the ray's six reals in `ray`; nullptr otherwise. Cases of one key
  // encode alike past the ray, so that the host sends a batch's later ones
  // as their rays alone without encoding the rest again.
  virtual const void* plugin_body_key(const Case&, double /*ray*/[6]) const { return nullptr; }
  // One call of a plugin routine of this family, in the process that loaded
  // it: the numbers rounded to the routine's type, its function called, its
  // answer (a return value outside the ABI's is the fault "return:N").
  virtual Answer plugin_call(const graze_routine& r, const PluginCase& in, PluginScratch& scratch) const;
  // The answer's shape of the family's plugin routines, a Shape (src/routines.hpp);
  // −1: the family has no plugin ABI.
  virtual int plugin_shape() const { return -1; }
  // Whether the family's ABI is prepare/intersect/release (an object built
  // once, then many rays: meshes) rather than one function.
  virtual bool plugin_prepares() const { return false; }
  // Solids whose exact answer says whether the ray starts inside (a routine's
  // GRAZE_NO_INSIDE contract is checked against it): sphere, quadric, polyhedron.
  virtual bool has_inside() const { return false; }
  virtual bool origin_inside(const ExactAnswer&) const { return false; }
  // Families with faces that have a front and a back (mesh, polygon: the
  // GRAZE_CULL_BACK contract), and whether the exact first hit is anywhere
  // but on front faces (a back face, edge-on, or a point shared with one):
  // a back-face culling routine is not judged there.
  virtual bool has_faces() const { return false; }
  // Whether routine r counts figure f (a summary carries only those): every
  // figure for every routine, but a family's may say otherwise (a mesh
  // routine without a BVH has no traversal to miss).
  virtual bool counts(const Routine&, const Figure&) const { return true; }
  virtual bool hit_not_on_front(const Case&, const ExactAnswer&) const { return false; }
  // The sign of a correctly rounded value, from the first format it holds
  // (0: none held, or it rounded to zero).
  static int sign_of(const exact::Rounded& r) {
    const long double v = !std::isnan(r.f64) ? r.f64 : !std::isnan(r.f32) ? r.f32 : r.f80;
    return v > 0 ? 1 : v < 0 ? -1 : 0;
  }
  // A ray between the two crossings of its quadratic: roots of opposite sign.
  static bool between_roots(const ExactAnswer& e) {
    return e.root_count == 2 && sign_of(e.roots[0]) < 0 && sign_of(e.roots[1]) > 0;
  }

  // ---- search and shrink
  // The numbers a mutation or a shrink step may change.
  virtual std::vector<double*> numbers(Case& c) const = 0;
  // The numbers that shrink's whole-case move "scale by 2^k" multiplies,
  // each once (a polygon's vertices too, which numbers() leaves alone). The
  // move is a candidate, kept only if the case still fails; where the family
  // can, it keeps the geometry (a plane scales o, u and d, not its normal).
  virtual std::vector<double*> geometry(Case& c) const { return numbers(c); }
  // Whole-case shrink moves tried before the number-by-number passes (a
  // sphere re-centred at the origin).
  virtual std::vector<Case> shrink_moves(const Case&) const { return {}; }
};

// Every registered family, in the order `graze list` shows them.
const std::vector<const Family*>& families();
const Family* find_family(std::string_view name);
// "quadratic, sphere, ... or mesh", for messages.
std::string family_names();

}  // namespace graze
