// src/case.hpp — cases and their JSON Lines format (docs/reference.md, "Contract:
// cases"). The family's own fields are read and written by its Family
// (src/family.hpp); this is the line format around them.
//
// Numbers are JSON numbers (the nearest double) or hex-float strings (exact,
// and rejected unless exactly a double). A reader never stops at a bad line:
// it returns an error naming the line, the field and the problem.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "src/family.hpp"

namespace graze {

// One line of input: a case, or an error message (with the id when the line
// had one that could be read).
struct ParsedLine {
  std::optional<Case> c;
  std::string id;
  std::string error;  // "line 3: field \"radius\": must be > 0"
  bool blank = false;  // an empty or all-space line: skipped, not an error
};

ParsedLine parse_case_line(std::string_view line, long line_number);
// A case from a JSON object (as parse_case_line, without the line number).
ParsedLine parse_case_json(const nlohmann::json& obj);

// The contract's preconditions of a case (its family's). Empty when valid.
std::string validate(const Case& c);

// The case as a JSON object, every number a hex-float string (exact).
nlohmann::json to_json(const Case& c);
std::string to_json_line(const Case& c);

// The case with every input rounded to float and back.
Case rounded_to_float(const Case& c);

// Text made valid UTF-8: each byte that does not start or continue a valid
// sequence becomes U+FFFD (error messages quote untrusted input).
std::string valid_utf8(std::string_view s);
// s as one word of a POSIX shell command line: in single quotes, a quote
// inside as '\'' (nothing in it is expanded).
std::string shell_quote(std::string_view s);
// JSON text for output: never throws on invalid UTF-8 in a string (replaced
// by U+FFFD), whatever the input held.
std::string dump_json(const nlohmann::json& j, int indent = -1);

// Hex-float text of a value: "0x1.8p+1", "-0x0p+0", "inf", "-inf", "nan".
std::string hex(double x);
std::string hex(long double x);
std::string hex(float x);

}  // namespace graze
