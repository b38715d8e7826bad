// cli/common.cpp — what the subcommands share (cli/common.hpp).
#include "cli/common.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <sys/stat.h>
#include <unistd.h>

#include "gen/generators.hpp"
#include "host/plugin.hpp"
#include "src/reasons.hpp"

namespace graze::cli {

bool open_input(const std::string& name, Input& input) {
  if (name == "-") {
    input.in = &std::cin;
    return true;
  }
  input.file.open(name);
  if (!input.file) return false;
  input.in = &input.file;
  return true;
}

namespace {

// A generated case's id, GENERATOR:SEED:INDEX (mesh/seams:1:1267; the
// generator's name may hold colons of its own, mesh/file:model.off:1:5):
// the case, made again, or nullopt (with the reason in error when the form
// matched but the generator or numbers did not).
std::optional<graze::Case> generated_case(const std::string& id, std::string& error) {
  const auto b = id.rfind(':');
  if (b == std::string::npos || b == 0) return std::nullopt;
  const auto a = id.rfind(':', b - 1);
  if (a == std::string::npos || a == 0) return std::nullopt;
  const std::string name = id.substr(0, a), seed = id.substr(a + 1, b - a - 1), index = id.substr(b + 1);
  auto number = [](const std::string& t, std::uint64_t& v) {
    if (t.empty() || t.size() > 19 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    v = std::stoull(t);
    return true;
  };
  std::uint64_t s = 0, i = 0;
  if (!number(seed, s) || !number(index, i)) return std::nullopt;
  const auto* g = graze::gen::find_generator(name);
  if (!g) {
    error = "'" + graze::valid_utf8(id) + "': " + graze::gen::generator_error();
    return std::nullopt;
  }
  return graze::gen::generate(*g, s, i);
}

}  // namespace

bool read_case_arg(const std::string& arg, long line_no, graze::Case& out, std::string& error) {
  if (!arg.empty() && arg.front() != '{' && !std::filesystem::exists(arg)) {
    std::string why;
    if (auto c = generated_case(arg, why)) {
      out = std::move(*c);
      return true;
    }
    if (!why.empty()) {
      error = why;
      return false;
    }
  }
  if (!arg.empty() && arg.front() == '{') {
    auto p = graze::parse_case_line(arg, 1);
    if (!p.c) {
      error = p.error;
      return false;
    }
    out = *p.c;
    return true;
  }
  bool found = false;
  const bool opened = each_case_line(
      arg,
      [&](long n, const graze::Case& c) {
        if (line_no > 0 && n != line_no) return true;
        out = c;
        found = true;
        return false;
      },
      [&](long n, const graze::ParsedLine& p) {
        if (line_no > 0 && n != line_no) return true;
        error = arg + ": " + p.error;
        return false;
      });
  if (!opened) {
    error = "cannot open '" + arg + "'";
    return false;
  }
  if (found) return true;
  if (error.empty()) error = arg + ": no case" + (line_no > 0 ? " at line " + std::to_string(line_no) : std::string(""));
  return false;
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) return;
  std::error_code ec;
  const auto st = std::filesystem::status(path_, ec);
  const bool in_place = !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st);
  if (in_place) {
    out_.open(path_, std::ios::binary | std::ios::trunc);
    return;
  }
  std::string t = path_ + ".tmp-XXXXXX";
  const int fd = mkstemp(t.data());
  if (fd < 0) return;
  ::close(fd);
  temp_ = t;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
}

OutputFile::~OutputFile() {
  if (!temp_.empty()) std::remove(temp_.c_str());
}

std::string OutputFile::write_and_close(const std::string& text) {
  if (path_.empty()) return {};
  out_ << text;
  out_.flush();
  out_.close();
  if (out_.fail()) return "cannot write '" + path_ + "' (" + std::strerror(errno) + ")";
  if (!temp_.empty()) {
    // mkstemp's file is the user's only (0600): the output gets the mode a
    // new file would have.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(temp_.c_str(), 0666 & ~mask);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
      return "cannot write '" + path_ + "' (" + std::strerror(errno) + ")";
    temp_.clear();
  }
  return {};
}

void PluginArgs::add_to(CLI::App* app) {
  app->add_option("--plugin", paths, "a plugin (a shared library, include/graze/plugin.h) whose routines to add; "
                                     "repeatable")
      ->type_name("LIB")
      // One path an occurrence: a case or scene given after it is not a second plugin.
      ->allow_extra_args(false);
  app->add_flag("--in-process", in_process, "run plugin routines inside graze (trusted code: faster, but a crash "
                                            "ends graze) instead of in worker processes");
  app->add_option("--case-timeout", case_timeout,
                  "seconds a plugin routine may take on one case (default 1; more than 0, at most 86400)")
      ->check([](const std::string& v) -> std::string {
        double x = 0;
        std::size_t used = 0;
        try {
          x = std::stod(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != v.size()) return "not a number of seconds: '" + v + "'";
        try {
          graze::plugins::checked_case_timeout(x);  // the one range, the loader's
        } catch (const graze::plugins::PluginError& e) {
          return e.what();
        }
        return {};
      });
}
// Loads the plugins; false (with the message on stderr) when one is refused.
bool PluginArgs::load(const char* command) const {
  for (const auto& p : paths) {
    try {
      graze::plugins::Options o;
      o.in_process = in_process;
      o.case_timeout = case_timeout;
      graze::plugins::load(p, o);
    } catch (const graze::plugins::PluginError& e) {
      std::cerr << "graze " << command << ": --plugin: " << e.what() << '\n';
      return false;
    }
  }
  return true;
}

bool read_run_summary(const std::string& file, nlohmann::json& out, std::string& error) {
  std::ifstream in(file);
  if (!in) {
    error = "cannot open '" + file + "'";
    return false;
  }
  try {
    out = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    error = "'" + file + "' is not JSON: " + e.what();
    return false;
  }
  if (!out.is_object() || !out.contains("schema") || out["schema"] != "graze.run/1" || !out.contains("routines") ||
      !out["routines"].is_array()) {
    error = "'" + file + "' is not a graze run summary (schema graze.run/1)";
    return false;
  }
  const auto& rs = out["routines"];
  for (std::size_t k = 0; k < rs.size(); ++k)
    if (!rs[k].is_object() || !rs[k].contains("routine") || !rs[k]["routine"].is_string()) {
      error = "'" + file + "': routines[" + std::to_string(k) + "] is not an object with a \"routine\" name";
      return false;
    }
  return true;
}

void add_oracle_option(CLI::App* app, std::string& value) {
  app->add_option("--oracle", value,
                  "exact method: filtered (default: floating-point filters with proven error bounds, the integer "
                  "method where they cannot decide), integer (GMP integers; also spelled fast) or reference (CGAL's "
                  "mpq and Root_of_2 for the quadric families, the integer method elsewhere); all give the same "
                  "answers")
      ->check(CLI::IsMember({"filtered", "integer", "fast", "reference"}));
}

exact::Method method_of(const std::string& s) {
  if (s == "reference") return exact::Method::reference;
  return s == "integer" || s == "fast" ? exact::Method::integer : exact::Method::filtered;
}

CLI::Validator finite_in(double lo, double hi, bool lo_included) {
  return CLI::Validator(
      [=](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0' || !std::isfinite(x) || x > hi || (lo_included ? x < lo : x <= lo))
          return "'" + v + "' is not a number in " + (lo_included ? "[" : "(") + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]";
        return {};
      },
      "NUMBER");
}
CLI::Validator unsigned_64() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
          return "'" + v + "' is not a non-negative integer";
        errno = 0;
        std::strtoull(v.c_str(), nullptr, 10);
        if (errno == ERANGE) return "'" + v + "' is beyond 2^64 - 1";
        return {};
      },
      "UINT");
}
}  // namespace graze::cli
