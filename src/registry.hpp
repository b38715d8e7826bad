// src/registry.hpp — the routines graze measures, by name.
//
// Names read family/variant/type, e.g. sphere/geometric/f32; the variant is
// the function's name in float/ (sphere_geometric in float/quadric.hpp). A
// routine sees the case's inputs rounded to its own type and answers in it;
// answers are carried as long double, which holds every f32, f64 and f80
// value exactly.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "src/case.hpp"

namespace graze {

enum class Scalar { f32, f64, f80 };
std::string_view to_string(Scalar s);
int format_width(Scalar s);

// What a routine answers.
enum class Shape {
  ray,         // first t ≥ 0 or miss (sphere, quadric)
  roots,       // the real roots of a quadratic (quadratic solvers)
  expression,  // one value of a fixed expression (Herbie's quadp, quadm)
  interval,    // miss, hit at t0 (leaving at t1), or inside (leaving at t1) — polyhedra
};

struct Answer {
  bool hit = false;  // ray: a t was returned; roots: at least one root
  long double t = std::numeric_limits<long double>::quiet_NaN();
  int root_count = 0;
  long double roots[2] = {0, 0};
  long double value = std::numeric_limits<long double>::quiet_NaN();  // expression
  bool inside = false;  // interval: the origin is inside (then t is unused)
  long double t1 = std::numeric_limits<long double>::quiet_NaN();  // interval: where it leaves
  bool applicable = true;  // false: the routine does not apply to this case (slabs on a non-box)
  std::vector<int> hit_triangles;  // mesh: every triangle the routine reported a hit on
};

struct Routine {
  std::string name;     // family/variant/type
  Kind family;          // the case kind it answers
  std::string variant;  // "geometric-stable"
  Scalar type;
  Shape shape;
  std::string summary;  // one line: the formula and where it fails
  int expression_sign = 0;  // expression: +1 quadp, −1 quadm
  bool convex_only = false;  // polygon: correct for convex polygons only (others: invalid)
  std::function<Answer(const Case&)> run;
};

const std::vector<Routine>& routines();

// Routines matching a comma-separated list of names or glob patterns
// ('sphere/*', '*/f32', 'quadratic/herbie-*/f64'). Throws
// std::invalid_argument naming a pattern that matches nothing.
std::vector<const Routine*> select_routines(std::string_view patterns);

bool glob_match(std::string_view pattern, std::string_view text);

}  // namespace graze
