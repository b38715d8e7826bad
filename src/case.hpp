// src/case.hpp — the case model and its JSON Lines format (DESIGN.md,
// "Contract: cases").
//
// Numbers are JSON numbers (the nearest double) or hex-float strings (exact,
// and rejected unless exactly a double). A reader never stops at a bad line:
// it returns an error naming the line, the field and the problem.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace graze {

enum class Kind { quadratic, sphere, quadric, polygon, polyhedron, mesh };
std::string_view to_string(Kind k);
std::optional<Kind> kind_from_string(std::string_view s);

using Vec3d = std::array<double, 3>;

struct Ray {
  Vec3d o{}, d{};
};

struct Case {
  std::string id;  // optional in the input; echoed back
  Kind kind = Kind::quadratic;
  Ray ray;                                // all but quadratic
  Vec3d center{};                         // sphere
  double radius = 0;                      // sphere
  std::array<double, 10> quadric{};       // quadric: A B C D E F G H J K
  std::array<double, 3> quadratic{};      // quadratic: a b c
  std::vector<Vec3d> vertices;            // polygon, mesh
  std::vector<std::array<long long, 3>> triangles;  // mesh
  std::vector<std::array<double, 4>> halfspaces;    // polyhedron
  // The generator's nominal grazing parameter, when it has one (the exact
  // one comes from the oracle); NaN when absent.
  double grazing = std::numeric_limits<double>::quiet_NaN();
  // The generator's sweep coordinate, when it sweeps one ("log2_L_over_r",
  // 20): what error is plotted against besides the grazing parameter.
  std::string sweep_name;
  double sweep = std::numeric_limits<double>::quiet_NaN();
};

// One line of input: a case, or an error message (with the id when the line
// had one that could be read).
struct ParsedLine {
  std::optional<Case> c;
  std::string id;
  std::string error;  // "line 3: field \"radius\": must be > 0"
  bool blank = false;  // an empty or all-space line: skipped, not an error
};

ParsedLine parse_case_line(std::string_view line, long line_number);

// Checks the contract's preconditions of a case (finite numbers, d ≠ 0,
// radius > 0, ...). Empty string when valid.
std::string validate(const Case& c);

// The case as a JSON object, every number a hex-float string (exact).
nlohmann::json to_json(const Case& c);
std::string to_json_line(const Case& c);

// The case with every input rounded to T and back (what a routine of type T
// sees; exact in double for T = float, the identity for double and long
// double).
Case rounded_to_float(const Case& c);

// Hex-float text of a value: "0x1.8p+1", "-0x0p+0", "inf", "-inf", "nan".
std::string hex(double x);
std::string hex(long double x);
std::string hex(float x);

}  // namespace graze
