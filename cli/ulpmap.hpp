// cli/ulpmap.hpp — `graze ulpmap`: a case's two inputs stepped over the
// N × N grid of adjacent floating-point numbers around it, each grid point
// judged as a case — the exact answer beside each routine's answer and its
// errors, as PNG images (Kettner et al.'s "Classroom examples of robustness
// problems in geometric computations" draw an orientation predicate so).
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "exact/oracle.hpp"
#include "src/case.hpp"
#include "src/routines.hpp"

namespace graze {

struct UlpmapError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct UlpmapOptions {
  std::string png_dir;
  int size = 64;  // N: the grid is N × N, the case at (N/2, N/2)
  unsigned threads = 0;
  exact::Method method = exact::Method::filtered;
};

// The two inputs a map steps, and their names: a point in a polygon's x and
// y; a ray family's origin along the two axes the direction has least of
// (the plane the ray crosses, whose edges the map then shows as the ray
// test's 2D projection). Throws UlpmapError for a family with neither.
struct UlpmapAxes {
  int a = 0, b = 1;
  std::string name_a, name_b;
};
UlpmapAxes ulpmap_axes(const Case& c);

// Maps case `c` (named `id` in the images and the summary) for each routine
// of rs (of the case's family; others are refused) into png_dir: per routine
// <id>__<routine>.png with three panels — the exact map, the routine's
// answers, its errors over the exact map in grey. An f32 routine's grid is
// the adjacent floats around the case's values rounded to float (its inputs
// are floats; the exact answer is computed on them), an f64 or f80
// routine's the adjacent doubles (a case's numbers are doubles). Returns the
// summary (schema graze.ulpmap/1): per routine its grid's pixels of each
// class and its image.
nlohmann::json ulpmap(const Case& c, const std::string& id, const std::vector<const Routine*>& rs,
                      const UlpmapOptions& opt, std::ostream& log);

}  // namespace graze
