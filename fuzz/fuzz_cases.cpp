// fuzz/fuzz_cases.cpp — the case reader under libFuzzer: any line gets a
// case or an error naming the line (never a crash), and a case read back
// from its own serialisation is the same case, bit for bit.
#include <string>

#include "fuzz/harness.hpp"
#include "src/case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  if (line.find('\n') != std::string::npos) return 0;  // one line at a time
  const auto p = graze::parse_case_line(line, 7);
  if (p.blank) return 0;
  if (!p.c) {
    graze::fuzz::check(p.error.rfind("line 7: ", 0) == 0, "an error that does not name its line: " + p.error);
    return 0;
  }
  const std::string once = graze::to_json_line(*p.c);
  const auto q = graze::parse_case_line(once, 1);
  graze::fuzz::check(q.c.has_value(), "a case's own serialisation does not read back: " + once + " — " + q.error);
  graze::fuzz::check(graze::to_json_line(*q.c) == once, "a case does not round-trip: " + once);
  return 0;
}
