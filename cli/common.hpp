// cli/common.hpp — what the subcommands share: exit statuses, reading case
// files and case arguments, output files written whole, the plugin options
// and argument checks CLI11 does not make.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "exact/oracle.hpp"
#include "src/case.hpp"

namespace graze::cli {

// Exit statuses: 0 all fine, 1 some input lines had errors, 2 usage error.
constexpr int kOk = 0, kSomeErrors = 1, kUsage = 2;

// A file, or standard input for "-".
struct Input {
  std::ifstream file;
  std::istream* in = nullptr;
};
bool open_input(const std::string& name, Input& input);

// The one reading loop over a case file: each case, or each bad line's
// error (with its id where it had one), in order. Returns false when the
// file cannot be opened.
template <class OnCase, class OnError>
bool each_case_line(const std::string& file, OnCase on_case, OnError on_error) {
  Input input;
  if (!open_input(file, input)) return false;
  std::string line;
  long n = 0;
  while (std::getline(*input.in, line)) {
    ParsedLine p = parse_case_line(line, ++n);
    if (p.blank) continue;
    if (!p.c) {
      if (!on_error(n, p)) break;
      continue;
    }
    if (!on_case(n, *p.c)) break;
  }
  return true;
}

// A case from the command line: a JSON object, a generated case's id
// (GENERATOR:SEED:INDEX), or a file whose line N (default: the first case
// line) is taken. False with the reason in error.
bool read_case_arg(const std::string& arg, long line_no, Case& out, std::string& error);

// An output file, opened before the work (a path that cannot be written
// fails at once, not after an hour's campaign) and checked when closed (a
// full disk is an error, not a quietly short file). A regular file (or a new
// one) is written beside itself and renamed into place when whole, so that a
// command that fails midway leaves the earlier file as it was; anything else
// (/dev/stdout, a pipe) is written in place.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  bool wanted() const { return !path_.empty(); }
  bool opened() const { return path_.empty() || out_.is_open(); }
  // Empty on success, else the message.
  std::string write_and_close(const std::string& text);
  const std::string& path() const { return path_; }

 private:
  std::string path_, temp_;
  std::ofstream out_;
};

// --plugin, --in-process, --case-timeout: the same on every command that
// runs routines.
struct PluginArgs {
  std::vector<std::string> paths;
  bool in_process = false;
  double case_timeout = 1.0;
  void add_to(CLI::App* app);
  // Loads the plugins; false (with the message on stderr) when one is refused.
  bool load(const char* command) const;
};

// A run summary (schema graze.run/1) read from a file, checked as far as
// graze diff needs it; false with the message (naming the file) in error.
bool read_run_summary(const std::string& file, nlohmann::json& out, std::string& error);

// --oracle: the exact method. "integer" was called "fast" before, and is
// still accepted so (stores name it so too).
void add_oracle_option(CLI::App* app, std::string& value);
exact::Method method_of(const std::string& s);

// Argument checks CLI11 does not make: a finite number in a range (NaN
// passes CLI::Range), and an unsigned 64-bit integer given as digits (a
// negative or too large one would wrap or saturate).
CLI::Validator finite_in(double lo, double hi, bool lo_included);
CLI::Validator unsigned_64();

}  // namespace graze::cli
