// src/routines.hpp — the routines graze measures, by name.
//
// Names read family/variant/type, e.g. sphere/geometric/f32; the variant is
// the function's name in float/ (sphere_geometric in float/quadric.hpp). A
// routine sees the case's inputs rounded to its own type and answers in it;
// answers are carried as long double, which holds every f32, f64 and f80
// value exactly. Each family registers its own routines
// (Family::add_routines); this is the list of all of them.
#pragma once

#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/case.hpp"

namespace graze {

std::string_view to_string(Scalar s);
std::optional<Scalar> scalar_from_string(std::string_view s);  // "f32", "f64", "f80"
int format_width(Scalar s);
template <class T> constexpr Scalar scalar_of();
template <> constexpr Scalar scalar_of<float>() { return Scalar::f32; }
template <> constexpr Scalar scalar_of<double>() { return Scalar::f64; }
template <> constexpr Scalar scalar_of<long double>() { return Scalar::f80; }

// What a routine answers.
enum class Shape {
  ray,         // first t ≥ 0 or miss (sphere, quadric, polygon, mesh)
  roots,       // the real roots of a quadratic (quadratic solvers)
  expression,  // one value of a fixed expression (Herbie's quadp, quadm)
  interval,    // miss, hit at t0 (leaving at t1), or inside (leaving at t1) — polyhedra
  region,      // where a point lies: inside (hit), outside, or on the boundary (on_boundary) — point in polygon
};

struct Answer {
  bool hit = false;  // ray: a t was returned; roots: at least one root
  long double t = std::numeric_limits<long double>::quiet_NaN();
  int root_count = 0;
  long double roots[2] = {0, 0};
  long double value = std::numeric_limits<long double>::quiet_NaN();  // expression
  bool inside = false;  // interval: the origin is inside (then t is unused)
  bool on_boundary = false;  // region: the routine says the point is on the boundary (three-valued tests)
  long double t1 = std::numeric_limits<long double>::quiet_NaN();  // interval: where it leaves
  bool applicable = true;  // false: the routine does not apply to this case (slabs on a non-box)
  bool outside_range = false;  // the input is outside the routine's stated working range (GRAZE_OUTSIDE_RANGE)
  std::vector<int> hit_triangles;  // meshes: every triangle the routine reported a hit on
  int triangle = -1;               // meshes: the triangle of the first hit, where the routine says
  int object = -1;                 // scenes: the object of the first hit
  // Spawned rays (the spawn family): the secondary ray the routine made, in
  // its type (f32 and f64 values, exact as doubles), the nearest parameter
  // it accepts (t_min), the object its primary ray hit (and left) and the
  // object its secondary query skipped (−1: none).
  bool spawned = false;
  double spawn_o[3] = {0, 0, 0}, spawn_d[3] = {0, 0, 0};
  double spawn_tmin = 0;
  int spawn_left = -1, spawn_skip = -1;
  // Under a transform: the world normal the routine's strategy forms at its
  // hit (unit, in its type), for the normal figures.
  bool has_normal = false;
  long double normal[3] = {0, 0, 0};
  // Iterative routines (implicit surfaces): evaluations of f the answer
  // took; −1 for a routine that does not count them.
  long iterations = -1;
  // Audited code (plugins): "crash:SIGSEGV", "timeout", "return:7" when the
  // routine gave no answer; empty when it answered.
  std::string fault;
  // Bits of kFpenv*: how the call left the floating-point environment
  // changed (it is restored before the next call).
  unsigned fpenv = 0;
};

inline constexpr unsigned kFpenvRounding = 1, kFpenvFtz = 2, kFpenvDaz = 4, kFpenvOther = 8;
// "fpenv:ftz", "fpenv:rounding,ftz", ...
std::string fpenv_reason(unsigned bits);

// A batch's answers (one a case, in order), and the routine's own time over
// them as its worker measured it: the calls alone, the clock's own cost taken
// off, no decoding, encoding or pipe (docs/protocol.md, "timed").
struct BatchAnswers {
  std::vector<Answer> answers;
  std::uint64_t routine_ns = 0;  // inside the routine's calls, over `timed` cases
  std::uint64_t timed = 0;       // 0: the worker did not say (version 1.0, or it died in the batch)
};

struct Routine {
  std::string name;     // family/variant/type
  const Family* family = nullptr;
  std::string variant;  // "geometric-stable"
  Scalar type = Scalar::f64;
  Shape shape = Shape::ray;
  std::string summary;  // one line: the formula and where it fails
  // A number the family's judgement reads: a Herbie expression's sign (+1
  // quadp, −1 quadm); 1 for a polygon routine correct on convex polygons only.
  int param = 0;
  bool reports_hits = false;  // the answer lists every triangle hit (hit_triangles)
  // Polyhedra (plugins with GRAZE_FIRST_SURFACE): t is the first surface
  // point on the ray, entry or exit; inside and t1 are not answered.
  bool first_surface = false;
  // Contracts the routine states (plugin flags GRAZE_NO_INSIDE, GRAZE_PARITY,
  // GRAZE_CULL_BACK): no answer from inside a solid; each crossing reported
  // once; back faces culled.
  bool no_inside = false, parity = false, cull_back = false;
  std::function<Answer(const Case&)> run;
  // The same on a case without a transform, where `run` (under the model
  // strategy, src/families/strategies.cpp) calls it and nothing else: the
  // runner calls it directly there (one call and one answer's move fewer
  // per routine and case). Empty where there is no such shortcut.
  std::function<Answer(const Case&)> run_untransformed;
  // The routine's answer on c: by run_untransformed where it applies.
  Answer answer(const Case& c) const { return !c.transform && run_untransformed ? run_untransformed(c) : run(c); }
  // Plugins: a batch of cases at once (out of process, one round trip); the
  // runner uses it when set.
  std::function<BatchAnswers(const std::vector<const Case*>&)> run_batch;
  std::string plugin;  // the plugin's file, for plugin routines
  // A BVH routine (mesh/bvh-BOX+TRIANGLE): its triangle test alone on one
  // triangle of the case (its t, NaN for a miss), so that the judgement can
  // tell a traversal miss — the test would have hit the first triangle, a
  // box on the ray's path rejected the ray — from the test's own.
  std::function<long double(const Case&, int)> leaf_test;
  // The routine can take its family's world-space object (Family::world_view)
  // under the @world strategy (a sphere routine cannot take a quadric).
  bool takes_world_object = true;
};

// Every routine: the families' own, then the plugins' (add_routines). The
// references stay valid as routines are added.
const std::deque<Routine>& routines();
// Adds routines (a plugin's); throws std::invalid_argument for a name that
// is already registered.
void add_routines(std::vector<Routine> rs);

// Routines matching a comma-separated list of names or glob patterns
// ('sphere/*', '*/f32', 'quadratic/herbie-*/f64'). Throws
// std::invalid_argument naming a pattern that matches nothing.
std::vector<const Routine*> select_routines(std::string_view patterns);
const Routine* find_routine(std::string_view name);

bool glob_match(std::string_view pattern, std::string_view text);

// Whether a plugin's name is one of the library adapters graze ships
// (plugins/, plugins/js): the report lists their routines as the libraries
// people link, and every other plugin's as "your routines".
bool is_shipped_library(std::string_view plugin_name);

// Registering routines (for the families): one function template, three
// types. `make<T>()` returns the Routine's run function for T.
template <class F>
void each_type(F&& f) {
  f.template operator()<float>();
  f.template operator()<double>();
  f.template operator()<long double>();
}

template <class T>
Routine make_routine(const Family& fam, const std::string& variant, Shape shape, const std::string& summary,
                     std::function<Answer(const Case&)> run, int param = 0) {
  Routine r;
  r.family = &fam;
  r.variant = variant;
  r.type = scalar_of<T>();
  r.shape = shape;
  r.summary = summary;
  r.param = param;
  r.name = std::string(fam.name()) + "/" + variant + "/" + std::string(to_string(r.type));
  r.run = std::move(run);
  return r;
}

}  // namespace graze
