// cli/main.cpp — the graze command line.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <new>
#include <set>
#include <sstream>
#include <thread>

#include "gen/generators.hpp"
#include "gen/transforms.hpp"
#include "cli/render.hpp"
#include "src/families/strategies.hpp"
#include "src/case.hpp"
#include "src/reasons.hpp"
#include "src/registry.hpp"
#include "campaign/replay.hpp"
#include "campaign/diff.hpp"
#include "reports/overview.hpp"
#include "campaign/shard.hpp"
#include "campaign/reproducers.hpp"
#include "campaign/store.hpp"
#include "reports/report.hpp"

#include <sys/stat.h>
#include <unistd.h>
#include "gen/search.hpp"
#include "host/plugin.hpp"
#include "campaign/runner.hpp"

namespace {

using nlohmann::json;

// Exit statuses: 0 all fine, 1 some input lines had errors, 2 usage error.
constexpr int kOk = 0, kSomeErrors = 1, kUsage = 2;

struct Input {
  std::ifstream file;
  std::istream* in = nullptr;
};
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

json classify_json(const graze::Case& c, graze::exact::Method method) {
  const graze::ExactAnswer e = graze::oracle(c, graze::exact::kF64 | graze::exact::kNormal, method);
  json j;
  if (!c.id.empty()) j["id"] = c.id;
  if (!e.valid) {
    j["error"] = e.error;
    return j;
  }
  j["kind"] = std::string(c.family->name());
  j["verdict"] = e.verdict;
  c.family->classify(e, j);
  j["cancellation_bits"] = std::isnan(e.cancellation_bits) ? json(nullptr)
                           : std::isinf(e.cancellation_bits) ? json("inf")
                                                             : json(e.cancellation_bits);
  if (e.cancellation_capped) j["cancellation_capped"] = true;  // cancellation_bits is a lower bound
  j["grazing"] = std::isnan(e.grazing) ? json(nullptr) : json(e.grazing);
  return j;
}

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
    graze::ParsedLine p = graze::parse_case_line(line, ++n);
    if (p.blank) continue;
    if (!p.c) {
      if (!on_error(n, p)) break;
      continue;
    }
    if (!on_case(n, *p.c)) break;
  }
  return true;
}

// An output file, opened before the work (a path that cannot be written
// fails at once, not after an hour's campaign) and checked when closed (a
// full disk is an error, not a quietly short file). A regular file (or a new
// one) is written beside itself and renamed into place when whole, so that a
// command that fails midway leaves the earlier file as it was; anything else
// (/dev/stdout, a pipe) is written in place.
class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {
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
  ~OutputFile() {
    if (!temp_.empty()) std::remove(temp_.c_str());
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  bool wanted() const { return !path_.empty(); }
  bool opened() const { return path_.empty() || out_.is_open(); }
  // Empty on success, else the message.
  std::string write_and_close(const std::string& text) {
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
  const std::string& path() const { return path_; }

 private:
  std::string path_, temp_;
  std::ofstream out_;
};

int cmd_classify(const std::string& file, graze::exact::Method method) {
  bool errors = false;
  const bool opened = each_case_line(
      file,
      [&](long n, const graze::Case& c) {
        json out;
        try {
          out = classify_json(c, method);
          if (out.contains("error")) {
            out["error"] = "line " + std::to_string(n) + ": " + out["error"].get<std::string>();
            errors = true;
          }
        } catch (const std::exception& e) {
          // The oracle never guesses; if it could not decide, that is a bug.
          out = json::object();
          if (!c.id.empty()) out["id"] = c.id;
          out["error"] = "line " + std::to_string(n) + ": internal error in the exact oracle (a bug): " + e.what();
          errors = true;
        }
        std::cout << graze::dump_json(out) << '\n' << std::flush;  // a line is out before the next is read
        return true;
      },
      [&](long, const graze::ParsedLine& p) {
        json out;
        if (!p.id.empty()) out["id"] = p.id;
        out["error"] = p.error;
        errors = true;
        std::cout << graze::dump_json(out) << '\n' << std::flush;  // a line is out before the next is read
        return true;
      });
  if (!opened) {
    std::cerr << "graze classify: cannot open '" << file << "'\n";
    return kUsage;
  }
  std::cout.flush();
  return errors ? kSomeErrors : kOk;
}

int cmd_list() {
  std::cout << "routines (family/variant/type; each variant for f32, f64, f80):\n";
  std::string last;
  const graze::Family* family = nullptr;
  auto strategies_of = [&](const graze::Family* f) {
    if (!f || !f->transformable()) return;
    for (const auto& [suffix, summary] : graze::strategies()) {
      if (suffix == "@world" && !f->world_strategy()) continue;
      const std::string fv = std::string(f->name()) + "/*" + suffix;
      std::printf("  %-28s %s (each routine above, on transformed cases)\n", fv.c_str(), summary.c_str());
    }
  };
  for (const auto& r : graze::routines()) {
    if (r.variant.find('@') != std::string::npos) continue;  // listed once per family below
    if (r.family != family && r.plugin.empty()) strategies_of(family), family = r.family;
    std::string fv = std::string(r.family->name()) + "/" + r.variant;
    if (fv == last) continue;
    last = fv;
    std::printf("  %-28s %s\n", fv.c_str(), r.summary.c_str());
  }
  strategies_of(family);
  std::cout << "generators:\n";
  for (const auto& g : graze::gen::generators()) std::printf("  %-28s %s\n", g.name.c_str(), g.summary.c_str());
  std::printf("  %-28s %s\n", "NAME@KIND",
              ("any ray family's generator NAME under a transform; KIND is " + graze::gen::transform_kind_names() +
               " (gen/transforms.hpp)").c_str());
  std::cout << "transformed generators the audits run:\n";
  for (const auto& g : graze::gen::audited_transforms()) std::printf("  %s\n", g.c_str());
  std::cout << "scenes (graze render builtin:NAME):\n";
  for (const auto& [name, summary] : graze::builtin_scene_names())
    std::printf("  %-28s %s\n", name.c_str(), summary.c_str());
  return kOk;
}

int cmd_render(const std::string& scene, const graze::RenderOptions& o, int scale, const std::string& js) {
  try {
    std::error_code ec;
    std::filesystem::create_directories(o.png_dir, ec);  // before --json, which may be in it
    OutputFile out_js(js);
    if (!out_js.opened()) throw graze::RenderError("cannot write '" + out_js.path() + "'");
    const auto s = graze::load_render_scene(scene, scale >= 0 ? std::optional<int>(scale) : std::nullopt);
    std::cerr << "graze render: " << s.name << ", " << s.camera.width << " x " << s.camera.height << " pixels\n";
    const json r = graze::render(s, o, std::cout);
    if (out_js.wanted())
      if (std::string e = out_js.write_and_close(graze::dump_json(r, 1) + "\n"); !e.empty()) throw graze::RenderError(e);
  } catch (const graze::RenderError& e) {
    std::cerr << "graze render: " << e.what() << '\n';
    return kUsage;
  }
  return kOk;
}

// A case from the command line: a JSON object, or a file whose line N
// (default: the first case line) is taken.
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

// graze cases: a generator's cases as JSON Lines (what `classify`, `run
// --cases` and `replay` read), the same as a campaign makes them.
int cmd_cases(const std::string& name, std::uint64_t count, std::uint64_t start, std::uint64_t seed) {
  const auto* g = graze::gen::find_generator(name);
  if (!g) {
    std::cerr << "graze cases: " << graze::gen::generator_error() << '\n';
    return kUsage;
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    if (start > std::numeric_limits<std::uint64_t>::max() - i) break;
    std::cout << graze::dump_json(graze::to_json(graze::gen::generate(*g, seed, start + i))) << '\n';
    if (!std::cout) break;
  }
  return kOk;
}

int cmd_replay(const std::string& arg, long line_no, const std::string& routines, bool as_json,
               const std::string& db) {
  graze::Case c;
  std::string error;
  if (!db.empty()) {  // arg is a finding's id in the campaign file
    try {
      graze::Store store(db, false);
      auto f = store.finding(arg);
      if (!f) {
        std::cerr << "graze replay: no finding '" << arg << "' in " << db << '\n';
        return kSomeErrors;
      }
      auto p = graze::parse_case_json(f->case_json);
      if (!p.c) {
        std::cerr << "graze replay: " << p.error << '\n';
        return kSomeErrors;
      }
      c = *p.c;
    } catch (const graze::StoreError& e) {
      std::cerr << "graze replay: " << e.what() << '\n';
      return kUsage;
    }
  } else if (!read_case_arg(arg, line_no, c, error)) {
    std::cerr << "graze replay: " << error << '\n';
    return kSomeErrors;
  }
  std::vector<const graze::Routine*> rs;
  try {
    rs = graze::select_routines(routines);
  } catch (const std::exception& e) {
    std::cerr << "graze replay: " << e.what() << '\n';
    return kUsage;
  }
  const json r = graze::replay(c, rs);
  if (as_json) std::cout << graze::dump_json(r, 1) << '\n';
  else graze::print_replay(r, std::cout);
  return kOk;
}

json scored_json(const graze::gen::Scored& s) {
  json j = {{"score", s.score}, {"case", graze::to_json(s.c)}};
  if (s.outcome.has_error) j["bits"] = s.outcome.err.bits;
  if (s.outcome.misclassified()) j["misclassified"] = true;
  return j;
}

int cmd_search(const std::string& routine, const std::string& generator, std::uint64_t budget, std::uint64_t seed,
               const std::string& objective, bool compare, const std::string& json_out) {
  const graze::Routine* r = graze::find_routine(routine);
  const auto* g = graze::gen::find_generator(generator);
  if (!g && !graze::gen::generator_error().empty() &&
      graze::gen::generator_error().find("unknown generator") == std::string::npos) {
    std::cerr << "graze search: " << graze::gen::generator_error() << '\n';
    return kUsage;
  }
  if (!r || !g || r->family != g->family) {
    std::cerr << "graze search: need one routine and a generator of its family (see 'graze list')\n";
    return kUsage;
  }
  const auto obj = objective == "misclassify" ? graze::gen::Objective::misclassify : graze::gen::Objective::bits;
  const auto s = graze::gen::search(*r, *g, seed, budget, obj);
  json j = {{"routine", routine}, {"generator", generator}, {"seed", seed}, {"budget", budget}, {"objective", objective}};
  j["search"] = scored_json(s.best);
  j["search"]["trace"] = s.trace;
  std::printf("search   (%llu evaluations): best score %.2f%s\n", static_cast<unsigned long long>(s.evaluations),
              s.best.score, s.best.outcome.misclassified() ? " (misclassified)" : "");
  if (compare) {
    const auto b = graze::gen::sample(*r, *g, seed, budget, obj);
    j["sampling"] = scored_json(b.best);
    std::printf("sampling (%llu evaluations): best score %.2f%s\n", static_cast<unsigned long long>(b.evaluations),
                b.best.score, b.best.outcome.misclassified() ? " (misclassified)" : "");
  }
  std::cout << graze::to_json_line(s.best.c) << '\n';
  if (!json_out.empty()) {
    OutputFile f(json_out);
    const std::string e = f.opened() ? f.write_and_close(graze::dump_json(j, 1) + "\n") : "cannot write '" + json_out + "'";
    if (!e.empty()) {
      std::cerr << "graze search: " << e << '\n';
      return kUsage;
    }
  }
  return kOk;
}

// graze shrink --db: every failure mode's reproducer the store lacks
// (campaign/reproducers.hpp), written into it for the reports.
int cmd_shrink_db(const std::string& db) {
  try {
    std::error_code ec;
    if (!std::filesystem::exists(db, ec)) throw graze::StoreError(db + ": no such store");
    graze::Store store(db, true);  // written: its reproducers
    const auto t = graze::shrink_reproducers(store, std::cerr);
    std::fprintf(stderr,
                 "graze shrink: %zu failure modes in %s: %zu shrunk, %zu kept as found, %zu made before, %zu not "
                 "loaded here (a plugin's routine: give --plugin)\n",
                 t.modes, db.c_str(), t.shrunk, t.as_found, t.kept, t.skipped);
    return kOk;
  } catch (const graze::StoreError& e) {
    std::cerr << "graze shrink: " << e.what() << '\n';
    return kSomeErrors;
  }
}

int cmd_shrink(const std::string& routine, const std::string& arg, long line_no, double min_bits) {
  const graze::Routine* r = graze::find_routine(routine);
  if (!r) {
    std::cerr << "graze shrink: unknown routine '" << routine << "'\n";
    return kUsage;
  }
  graze::Case c;
  std::string error;
  if (!read_case_arg(arg, line_no, c, error)) {
    std::cerr << "graze shrink: " << error << '\n';
    return kSomeErrors;
  }
  const auto s = graze::gen::shrink(c, *r, min_bits);
  if (!s.failed_initially) {
    std::cerr << "graze shrink: the case does not fail for " << routine << " (nothing to shrink)\n";
    return kSomeErrors;
  }
  std::printf("failure %s; complexity %.0f -> %.0f (%llu evaluations)\n", s.failure.c_str(), s.before, s.after,
              static_cast<unsigned long long>(s.evaluations));
  std::cout << graze::to_json_line(s.shrunk) << '\n';
  return kOk;
}

int cmd_diff(const std::string& old_file, const std::string& new_file, const std::string& fail_if) {
  json s[2];
  const std::string files[2] = {old_file, new_file};
  for (int i = 0; i < 2; ++i) {
    std::ifstream in(files[i]);
    if (!in) {
      std::cerr << "graze diff: cannot open '" << files[i] << "'\n";
      return kUsage;
    }
    try {
      s[i] = json::parse(in);
    } catch (const std::exception& e) {
      std::cerr << "graze diff: '" << files[i] << "' is not JSON: " << e.what() << '\n';
      return kUsage;
    }
    if (!s[i].is_object() || !s[i].contains("schema") || s[i]["schema"] != "graze.run/1" || !s[i].contains("routines") ||
        !s[i]["routines"].is_array()) {
      std::cerr << "graze diff: '" << files[i] << "' is not a graze run summary (schema graze.run/1)\n";
      return kUsage;
    }
    const auto& rs = s[i]["routines"];
    for (std::size_t k = 0; k < rs.size(); ++k)
      if (!rs[k].is_object() || !rs[k].contains("routine") || !rs[k]["routine"].is_string()) {
        std::cerr << "graze diff: '" << files[i] << "': routines[" << k << "] is not an object with a \"routine\" name\n";
        return kUsage;
      }
  }
  std::vector<graze::Condition> conds;
  try {
    conds = graze::parse_conditions(fail_if);
  } catch (const std::exception& e) {
    std::cerr << "graze diff: --fail-if: " << e.what() << '\n';
    return kUsage;
  }
  const auto r = graze::diff(s[0], s[1], conds, std::cout);
  for (const auto& e : r.errors) std::cerr << "graze diff: " << e << '\n';
  if (!r.errors.empty()) return kUsage;
  for (const auto& v : r.violations) std::cout << "FAIL " << v << '\n';
  return r.violations.empty() ? kOk : kSomeErrors;
}

int cmd_merge(const std::vector<std::string>& inputs, const std::string& into) {
  try {
    graze::Store out(into, true);
    out.merge_from(inputs);  // all or nothing
    std::cout << "graze merge: " << inputs.size() << " campaign files into " << into << ", " << out.runs().size()
              << " runs, " << out.finding_count() << " findings\n";
  } catch (const graze::StoreError& e) {
    std::cerr << "graze merge: " << e.what() << '\n';
    return kUsage;
  }
  return kOk;
}

int cmd_report(const std::string& db, const std::string& html, const std::string& md, const std::string& js,
               const std::string& csv, const std::string& baseline, const std::string& renders) {
  try {
    OutputFile out_js(js), out_md(md), out_html(html), out_csv(csv);
    for (const OutputFile* o : {&out_js, &out_md, &out_html, &out_csv})
      if (!o->opened()) throw graze::StoreError("cannot write '" + o->path() + "'");
    graze::Store store(db, false);
    json r = graze::report_json(store);
    if (!baseline.empty()) {
      graze::Store old(baseline, false);
      r["comparison"] = graze::compare_reports(r, graze::report_json(old));
      r["comparison"]["baseline"] = baseline;
    }
    // Routines the stores name that this graze cannot describe: said, and
    // kept in the report by name.
    auto warn_unknown = [](const json& rep, const std::string& which) {
      for (const auto& c : rep["campaigns"])
        if (c["summary"].contains("unknown_routines"))
          for (const auto& u : c["summary"]["unknown_routines"])
            std::cerr << "graze report: " << which << ": routine '" << u["routine"].get<std::string>() << "' on "
                      << c["generator"].get<std::string>() << ": " << u["why"].get<std::string>()
                      << "; kept by name, not ranked\n";
    };
    warn_unknown(r, db);
    if (r.contains("comparison")) {
      graze::Store old(baseline, false);
      warn_unknown(graze::report_json(old), baseline);
    }
    std::vector<std::string> problems;
    if (!renders.empty()) r["renders"] = graze::load_renders(renders, false, problems);
    for (const auto& p : problems) std::cerr << "graze report: --render: " << p << '\n';
    std::string e;
    if (e.empty() && out_csv.wanted()) e = out_csv.write_and_close(graze::report_csv(r));
    if (e.empty() && out_js.wanted()) e = out_js.write_and_close(graze::dump_json(r, 1) + "\n");
    if (e.empty() && out_md.wanted()) e = out_md.write_and_close(graze::report_markdown(r));
    if (e.empty() && out_html.wanted()) {
      if (!renders.empty()) {  // the images too, for the HTML alone
        std::vector<std::string> again;
        r["renders"] = graze::load_renders(renders, true, again);
      }
      e = out_html.write_and_close(graze::report_html(r));
    }
    if (!e.empty()) throw graze::StoreError(e);
    if (js.empty() && md.empty() && html.empty() && csv.empty()) std::cout << graze::report_markdown(r);
    std::cerr << "graze report: " << r["campaigns"].size() << " campaigns, " << r["findings"].size() << " findings\n";
  } catch (const graze::StoreError& e) {
    std::cerr << "graze report: " << e.what() << '\n';
    return kUsage;
  }
  return kOk;
}

// --plugin, --in-process, --case-timeout: the same on every command that
// runs routines.
struct PluginArgs {
  std::vector<std::string> paths;
  bool in_process = false;
  double case_timeout = 1.0;
  void add_to(CLI::App* app) {
    app->add_option("--plugin", paths, "a plugin (a shared library, include/graze/plugin.h) whose routines to add; "
                                       "repeatable")
        ->type_name("LIB");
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
  bool load(const char* command) const {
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
};

struct RunArgs {
  std::string routines = "*";
  std::string generator;
  std::string cases;
  std::string count = "10000";
  std::uint64_t seed = 1;
  std::string json_out;
  unsigned threads = 0;
  bool quiet = false;
  std::string oracle = "filtered";
  std::string db, shard;
  unsigned shards = 0;  // --shards N, for --shard auto under a Kubernetes Indexed Job
  bool resume = false;
  double time_budget = 0, finding_bits = 20;
  double case_budget = 120;
  std::uint64_t chunk = 5000;
  std::string fail_if;
};

constexpr const char* kOracleHelp =
    "exact method: filtered (default: floating-point filters with proven error bounds, the fast method where they "
    "cannot decide), fast (GMP integers) or reference (CGAL/mpq, every decision exact); all give the same answers";

graze::exact::Method method_of(const std::string& s) {
  if (s == "reference") return graze::exact::Method::reference;
  return s == "fast" ? graze::exact::Method::fast : graze::exact::Method::filtered;
}

int cmd_run(const RunArgs& a) {
  graze::RunOptions opt;
  // A gate on this run's own figures (graze diff's language; relative
  // values compare against 0): checked before any case runs.
  std::vector<graze::Condition> gate;
  try {
    if (!a.fail_if.empty()) gate = graze::parse_conditions(a.fail_if);
  } catch (const std::exception& e) {
    std::cerr << "graze run: --fail-if: " << e.what() << '\n';
    return kUsage;
  }
  try {
    opt.routines = graze::select_routines(a.routines);
  } catch (const std::exception& e) {
    std::cerr << "graze run: " << e.what() << '\n';
    return kUsage;
  }
  if (a.generator.empty() == a.cases.empty()) {
    std::cerr << "graze run: give exactly one of --generator NAME and --cases FILE\n";
    return kUsage;
  }
  bool input_errors = false;
  if (!a.generator.empty()) {
    opt.generator = graze::gen::find_generator(a.generator);
    if (!opt.generator) {
      std::cerr << "graze run: " << graze::gen::generator_error() << '\n';
      return kUsage;
    }
    double n = 0;
    try {
      std::size_t used = 0;
      n = std::stod(a.count, &used);
      if (used != a.count.size() || !(n >= 1) || n > 1e12 || n != std::floor(n)) throw std::invalid_argument("");
    } catch (...) {
      std::cerr << "graze run: --count must be a whole number from 1 to 10^12 (e.g. 10000 or 1e6), got '" << a.count
                << "'\n";
      return kUsage;
    }
    opt.count = static_cast<std::uint64_t>(n);
  } else {
    opt.cases_source = a.cases;
    const bool opened = each_case_line(
        a.cases,
        [&](long, const graze::Case& c) {
          opt.cases.push_back(c);
          return true;
        },
        [&](long, const graze::ParsedLine& p) {
          std::cerr << a.cases << ": " << p.error << '\n';
          input_errors = true;
          return true;
        });
    if (!opened) {
      std::cerr << "graze run: cannot open '" << a.cases << "'\n";
      return kUsage;
    }
  }
  opt.seed = a.seed;
  opt.method = method_of(a.oracle);
  opt.routine_patterns = a.routines;
  opt.db = a.db;
  opt.resume = a.resume;
  opt.time_budget = a.time_budget;
  graze::set_case_budget(a.case_budget);
  opt.finding_bits = a.finding_bits;
  opt.chunk = std::max<std::uint64_t>(1, a.chunk);
  opt.progress = isatty(2) != 0;
  if (!a.shard.empty()) {
    try {
      const auto c = graze::choose_shard(a.shard, a.shards ? std::optional<unsigned>(a.shards) : std::nullopt,
                                         [](const char* name) -> const char* { return std::getenv(name); });
      opt.shard = c.index;
      opt.shards = c.count;
      if (a.shard == "auto")
        std::cerr << "graze run: shard " << c.index << "/" << c.count << " (from the " << c.source << ")\n";
    } catch (const std::invalid_argument& e) {
      std::cerr << "graze run: " << e.what() << '\n';
      return kUsage;
    }
  } else if (a.shards) {
    std::cerr << "graze run: --shards needs --shard auto (or give --shard i/N)\n";
    return kUsage;
  }
  if (opt.shards > 1 && !opt.generator) {
    std::cerr << "graze run: --shard needs --generator\n";
    return kUsage;
  }
  if (opt.resume && !opt.generator && opt.db.empty()) {
    std::cerr << "graze run: --resume needs --db\n";
    return kUsage;
  }
  opt.threads = a.threads ? a.threads : std::max(1u, std::thread::hardware_concurrency());
  OutputFile json_file(a.json_out);
  if (!json_file.opened()) {
    std::cerr << "graze run: cannot write '" << a.json_out << "' (" << std::strerror(errno) << ")\n";
    return kUsage;
  }
  json summary;
  try {
    summary = graze::run(opt, std::cerr);
  } catch (const graze::StoreError& e) {
    std::cerr << "graze run: " << e.what() << '\n';
    return kUsage;
  }
  if (const std::string e = json_file.write_and_close(graze::dump_json(summary, 1) + "\n"); !e.empty()) {
    std::cerr << "graze run: " << e << '\n';
    return kUsage;
  }
  if (!a.quiet) graze::print_table(summary, std::cout);
  if (!gate.empty()) {
    std::ostringstream ignored;
    const auto r = graze::diff(json{{"schema", "graze.run/1"}, {"routines", json::array()}}, summary, gate, ignored);
    for (const auto& e : r.errors) std::cerr << "graze run: " << e << '\n';
    if (!r.errors.empty()) return kUsage;
    for (const auto& v : r.violations) std::cout << "FAIL " << v << '\n';
    if (!r.violations.empty()) return kSomeErrors;
  }
  return input_errors ? kSomeErrors : kOk;
}

}  // namespace

// Argument checks CLI11 does not make: a finite number in a range (NaN
// passes CLI::Range), and an unsigned 64-bit integer given as digits (a
// negative or too large one would wrap or saturate).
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

// graze audit: a user's routines (their plugins) on every generator of their
// families, beside the built-in routines, into one campaign, one report and
// a gate (the per-generator summaries, the baseline `graze diff --fail-if`
// reads, and the conditions to give it).
struct AuditArgs {
  std::string routines;  // default: every plugin routine (every routine without plugins)
  std::string out = "graze-audit";
  std::uint64_t count = 2000, seed = 1;
  std::vector<std::string> meshes;
  bool quiet = false;
};

int cmd_audit(const AuditArgs& a, const std::vector<std::string>& plugins) {
  namespace fs = std::filesystem;
  std::vector<const graze::Routine*> mine;
  try {
    if (!a.routines.empty()) {
      mine = graze::select_routines(a.routines);
    } else {
      for (const auto& r : graze::routines())
        if ((!r.plugin.empty() || plugins.empty()) && r.variant.find('@') == std::string::npos) mine.push_back(&r);
    }
  } catch (const std::exception& e) {
    std::cerr << "graze audit: --routines: " << e.what() << '\n';
    return kUsage;
  }
  if (mine.empty()) {
    std::cerr << "graze audit: no routine to audit (give --plugin LIB, or --routines)\n";
    return kUsage;
  }
  // The families audited and, per family, the routines: the user's and the
  // family's built-in ones beside them (variants under a strategy aside).
  std::vector<const graze::Family*> families;
  for (const auto* r : mine)
    if (std::find(families.begin(), families.end(), r->family) == families.end()) families.push_back(r->family);
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) {
    std::cerr << "graze audit: cannot make '" << a.out << "': " << ec.message() << '\n';
    return kUsage;
  }
  const std::string db = (fs::path(a.out) / "campaign.db").string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix, ec);
  std::vector<std::string> gens;
  for (const auto* f : families) {
    for (const auto& g : graze::gen::generators())
      if (g.family == f) gens.push_back(g.name);
    if (f->name() == std::string_view("mesh"))
      for (const auto& m : a.meshes) gens.push_back("mesh/file:" + m);
    // Under a transform too: the routines beside the built-ins, each under
    // every strategy (src/families/strategies.hpp).
    for (const auto& t : graze::gen::audited_transforms())
      if (t.compare(0, f->name().size() + 1, std::string(f->name()) + "/") == 0) gens.push_back(t);
  }
  std::string patterns;
  for (const auto* r : mine) patterns += (patterns.empty() ? "" : ",") + r->name;
  int status = kOk;
  std::size_t k = 0;
  for (const auto& g : gens) {
    ++k;
    const graze::gen::Generator* gen = graze::gen::find_generator(g);
    if (!gen) {
      std::cerr << "graze audit: " << graze::gen::generator_error() << '\n';
      status = kUsage;
      continue;
    }
    const std::string fam(gen->family->name());
    // Implicit surfaces, scenes and spawned rays cost the oracle more a case.
    const bool heavy = fam == "implicit" || fam == "scene" || fam == "spawn";
    RunArgs r;
    r.routines = patterns + "," + fam + "/*";
    if (g.find('@') != std::string::npos) {
      // Each routine under every strategy: "family/variant@*/type" beside the name.
      for (const auto* m : mine)
        if (m->family == gen->family)
          r.routines += "," + std::string(m->family->name()) + "/" + m->variant + "@*/" + std::string(graze::to_string(m->type));
      r.routines += "," + fam + "/*@*";
    }
    r.generator = g;
    r.count = std::to_string(heavy ? std::max<std::uint64_t>(1, a.count / 4) : a.count);
    r.seed = a.seed;
    r.db = db;
    r.chunk = 1000;
    r.quiet = true;
    std::string file = g;
    for (auto& c : file)
      if (c == '/' || c == ':' || c == '@') c = '-';
    r.json_out = (fs::path(a.out) / (file + ".json")).string();
    if (!a.quiet) std::cerr << "graze audit: [" << k << "/" << gens.size() << "] " << g << ", " << r.count << " cases\n";
    if (const int rc = cmd_run(r); rc == kUsage) status = kUsage;
  }
  // The failure modes' reproducers, shrunk into the store for the report.
  if (!a.quiet) std::cerr << "graze audit: shrinking each failure mode's example\n";
  if (cmd_shrink_db(db) != kOk) return kUsage;
  const std::string html = (fs::path(a.out) / "report.html").string(), md = (fs::path(a.out) / "report.md").string(),
                    js = (fs::path(a.out) / "report.json").string();
  if (cmd_report(db, html, md, js, "", "", "") != kOk) return kUsage;
  // The gate: these summaries are the baseline; the conditions fail a later
  // audit that misclassifies more, crashes or hangs.
  {
    std::ofstream gate(fs::path(a.out) / "gate.txt");
    gate << "misclassified>+0,crashes>0,timeouts>0,bits.max>+1\n";
  }
  // The worst findings of the user's routines, each with the command that
  // replays it as pasted.
  try {
    graze::Store store(db, false);
    auto fs_ = store.findings();
    std::set<std::string> names;
    for (const auto* r : mine) names.insert(r->name);
    std::vector<graze::Finding> own;
    for (auto& f : fs_)
      if (names.count(f.routine)) own.push_back(std::move(f));
    std::stable_sort(own.begin(), own.end(), [](const graze::Finding& x, const graze::Finding& y) {
      const int rx = graze::reason_rank(x.reason), ry = graze::reason_rank(y.reason);
      return rx != ry ? rx < ry : x.bits > y.bits;
    });
    std::string plugin_args;
    for (const auto& p : plugins) plugin_args += " --plugin " + graze::shell_quote(p);
    std::cout << "graze audit: " << gens.size() << " generators, " << own.size() << " findings of the audited routines; "
              << "report " << html << "\n";
    // The worst of each routine and reason first (three of one kind say less
    // than three kinds), in rank order, then the next worst.
    std::set<std::pair<std::string, std::string>> kinds;
    std::vector<std::size_t> picks;
    for (std::size_t i = 0; i < own.size() && picks.size() < 3; ++i)
      if (kinds.insert({own[i].routine, own[i].reason}).second) picks.push_back(i);
    for (std::size_t i = 0; i < own.size() && picks.size() < 3; ++i)
      if (std::find(picks.begin(), picks.end(), i) == picks.end()) picks.push_back(i);
    for (std::size_t i : picks)
      std::cout << "  " << own[i].routine << ": " << graze::reason_label(own[i].reason) << " on " << own[i].generator
                << "\n    graze replay" << plugin_args << " --db " << graze::shell_quote(db) << " "
                << graze::finding_signature(own[i]) << "\n";
    std::cout << "gate: graze diff " << graze::shell_quote(a.out) << "/GENERATOR.json NEW/GENERATOR.json --fail-if \"$(cat "
              << graze::shell_quote((fs::path(a.out) / "gate.txt").string()) << ")\"\n";
  } catch (const graze::StoreError& e) {
    std::cerr << "graze audit: " << e.what() << '\n';
    return kUsage;
  }
  return status;
}

int main(int argc, char** argv) {
  // A worker for out-of-process plugin routines (host/plugin.hpp), started by
  // graze itself: graze __worker PLUGIN TIMEOUT_MS PARENT_PID.
  if (argc == 5 && std::string(argv[1]) == "__worker")
    return graze::plugins::worker_main(argv[2], std::atof(argv[3]) / 1000.0, std::atol(argv[4]));
  // A failed allocation is std::bad_alloc, an error graze can name, never an
  // abort: mimalloc, the campaigns' allocator, aborts on a failed `new`
  // unless a new-handler is installed.
  std::set_new_handler([] { throw std::bad_alloc(); });
  CLI::App app{"graze: an exact-arithmetic robustness testbed for ray-intersection code"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "graze 0.1.0");

  auto* list = app.add_subcommand("list", "routines and generators, by family");
  PluginArgs list_plugins, run_plugins, replay_plugins, search_plugins, shrink_plugins;
  list_plugins.add_to(list);

  std::string classify_file, classify_oracle = "filtered";
  auto* classify = app.add_subcommand("classify", "exact verdicts of cases (JSON Lines) as JSON Lines");
  classify->add_option("cases", classify_file, "a JSON Lines file of cases, or - for standard input")->required();
  classify->add_option("--oracle", classify_oracle,
                       kOracleHelp)
      ->check(CLI::IsMember({"filtered", "fast", "reference"}));

  RunArgs ra;
  auto* run = app.add_subcommand("run", "routines beside the exact oracle on generated or given cases");
  run->add_option("--routines", ra.routines, "comma-separated names or glob patterns (default: all)");
  run->add_option("--generator", ra.generator, "a generator name (see 'graze list')");
  run->add_option("--cases", ra.cases, "a JSON Lines file of cases instead of a generator");
  run->add_option("--count", ra.count, "number of generated cases (e.g. 1e6)");
  run->add_option("--seed", ra.seed, "generator seed")->check(unsigned_64());
  run->add_option("--json", ra.json_out, "write the JSON summary here");
  run->add_option("--threads", ra.threads, "worker threads (default: all cores; at most 256)")->check(CLI::Range(1u, 256u));
  run->add_flag("--quiet", ra.quiet, "no table on standard output");
  run->add_option("--oracle", ra.oracle, kOracleHelp)
      ->check(CLI::IsMember({"filtered", "fast", "reference"}));
  run->add_option("--db", ra.db, "commit figures and findings to this campaign file (SQLite) chunk by chunk");
  run->add_flag("--resume", ra.resume, "continue the campaign in --db, skipping its committed chunks");
  run->add_option("--shard", ra.shard,
                  "i/N: only the cases whose index is i mod N (shards merge into one run); auto: i and N from a Slurm "
                  "job array or a Kubernetes Indexed Job");
  run->add_option("--shards", ra.shards, "N, the shard count for --shard auto where the scheduler does not say it")
      ->check(CLI::Range(1u, 1000000u));
  run->add_option("--time-budget", ra.time_budget, "seconds; stop taking new chunks after it (resumable)")
      ->check(finite_in(0, 1e9, false));
  run->add_option("--case-budget", ra.case_budget,
                  "seconds the exact oracle may take on one case before it is given up as undecided within the "
                  "budget (counted as over_budget, a finding; never guessed); default 120")
      ->check(finite_in(0.001, 1e6, false));
  run->add_option("--finding-bits", ra.finding_bits, "an error of at least this many bits is a finding (default 20)")
      ->check(finite_in(0, 128, true));
  run->add_option("--chunk", ra.chunk, "cases per committed chunk (default 5000; 1 to 10^7)")
      ->check(unsigned_64())
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}));
  run->add_option("--fail-if", ra.fail_if, "exit 1 when a condition holds for a routine of this run, e.g. "
                                           "'crashes>0,misclassified>0' (graze diff's language). Names: a routine's "
                                           "numbers in the summary, dotted: misclassified, false_hit, false_miss, "
                                           "wrong_root, strict, crashes, timeouts, bad_returns, fpenv, over_budget, "
                                           "outside_contract, bits.mean, bits.p99, bits.max, misclassified_rate.rate, "
                                           "and a family's figures (meshes: cracks, crack_rate.rate, double_hits, "
                                           "double_reports; spawned rays: leaks, leak_rate.rate, self_hits); "
                                           "docs/reference.md lists every one");
  run_plugins.add_to(run);

  AuditArgs audit_args;
  PluginArgs audit_plugins;
  auto* auditc = app.add_subcommand("audit", "your routines (--plugin) on every generator of their families, beside "
                                             "the built-in routines: one campaign, one report, a gate");
  audit_plugins.add_to(auditc);
  auditc->add_option("--routines", audit_args.routines, "the routines audited (default: every routine of the plugins)");
  auditc->add_option("--out", audit_args.out, "the folder written: campaign.db, report.html/.md/.json, one summary "
                                              "per generator, gate.txt (default graze-audit)");
  auditc->add_option("--count", audit_args.count, "cases a generator (default 2000; a quarter for implicit surfaces, "
                                                  "scenes and spawned rays)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100'000'000}));
  auditc->add_option("--seed", audit_args.seed, "the seed (default 1)");
  auditc->add_option("--mesh", audit_args.meshes, "a mesh file of yours (OFF, PLY, OBJ, STL) as a generator too; repeatable");
  auditc->add_flag("--quiet", audit_args.quiet, "no progress lines");

  std::string cases_generator;
  std::uint64_t cases_count = 10, cases_start = 0, cases_seed = 1;
  auto* casesc = app.add_subcommand("cases", "a generator's cases as JSON Lines (for classify, run --cases, replay)");
  casesc->add_option("generator", cases_generator, "a generator name (see 'graze list')")->required();
  casesc->add_option("--count", cases_count, "how many (default 10)")->check(CLI::Range(std::uint64_t{0}, std::uint64_t{100'000'000}));
  casesc->add_option("--start", cases_start, "the first case's index (default 0)");
  casesc->add_option("--seed", cases_seed, "the seed (default 1)");

  std::string replay_case, replay_routines = "*";
  long replay_line = 0;
  bool replay_json = false;
  auto* replay = app.add_subcommand("replay", "one case: every routine's answer beside the exact one, and the "
                                              "intermediate quantities in each type");
  std::string replay_db;
  replay->add_option("case", replay_case, "a case as JSON, a JSON Lines file (its first case, or --line), a generated "
                                         "case's id (GENERATOR:SEED:INDEX, as campaigns name them), or with "
                                          "--db a finding's id")
      ->required();
  replay->add_option("--db", replay_db, "the campaign file whose finding `case` names");
  replay->add_option("--line", replay_line, "the line of the file to replay");
  replay->add_option("--routines", replay_routines, "routines to show (default: all of the case's family)");
  replay->add_flag("--json", replay_json, "JSON instead of the tables");
  replay_plugins.add_to(replay);

  std::string render_scene, render_json, render_oracle = "filtered";
  graze::RenderOptions render_opts;
  int render_scale = -1;
  auto* renderc = app.add_subcommand("render", "a scene drawn pixel by pixel: the exact view beside each routine's "
                                               "error map and bits of error, as PNG images");
  renderc->add_option("scene", render_scene, "builtin:NAME (see 'graze list') or a scene file "
                                             "{\"objects\":[...],\"camera\":{...}}")
      ->required();
  renderc->add_option("--routines", render_opts.routines, "scene routines (default scene/*)");
  renderc->add_option("--png", render_opts.png_dir, "the folder the images are written to")->required();
  renderc->add_option("--scale", render_scale, "K: a built-in scene 2^K from the origin (0 to 600)")
      ->check(CLI::Range(0, 600));
  renderc->add_option("--threads", render_opts.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 256));
  renderc->add_option("--json", render_json, "write the summary here (schema graze.render/1)");
  renderc->add_option("--oracle", render_oracle, kOracleHelp)
      ->check(CLI::IsMember({"filtered", "fast", "reference"}));

  std::string search_routine, search_generator, search_objective = "bits", search_json;
  std::uint64_t search_budget = 2000, search_seed = 1;
  bool search_compare = false;
  auto* search = app.add_subcommand("search", "error-maximising search from a generator's cases (mutations of "
                                              "their inputs), for one routine");
  search->add_option("--routine", search_routine, "one routine, e.g. sphere/textbook/f64")->required();
  search->add_option("--generator", search_generator, "a generator of the routine's family")->required();
  search->add_option("--budget", search_budget, "evaluations (default 2000; 1 to 10^9)")
      ->check(unsigned_64())
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000'000}));
  search->add_option("--seed", search_seed, "seed")->check(unsigned_64());
  search->add_option("--objective", search_objective, "bits (bits of error) or misclassify (closeness to a wrong "
                                                      "verdict)")
      ->check(CLI::IsMember({"bits", "misclassify"}));
  search->add_flag("--compare", search_compare, "also spend the same budget on sampling, and report both");
  search->add_option("--json", search_json, "write the result here");
  search_plugins.add_to(search);

  std::string shrink_routine, shrink_case;
  long shrink_line = 0;
  double shrink_min_bits = -1;
  std::string shrink_db;
  auto* shrinkc = app.add_subcommand("shrink", "reduce a failing case to a simpler one that fails the same way; with "
                                               "--db, every failure mode's example in a store (for its report)");
  shrinkc->add_option("--routine", shrink_routine, "the routine it fails for");
  shrinkc->add_option("--db", shrink_db, "a campaign store: shrink each failure mode's example into it");
  shrinkc->add_option("case", shrink_case, "a case as JSON, or a JSON Lines file (its first case, or --line)");
  shrinkc->add_option("--line", shrink_line, "the line of the file");
  shrinkc->add_option("--min-bits", shrink_min_bits, "for an error (not a misclassification): keep at least this "
                                                     "many bits of error (default: half of the case's)")
      ->check(finite_in(0, 128, false));
  shrink_plugins.add_to(shrinkc);

  std::string diff_old, diff_new, diff_fail_if;
  auto* diffc = app.add_subcommand("diff", "compare two run summaries; with --fail-if, exit 1 when a condition "
                                           "holds (a CI gate)");
  diffc->add_option("old", diff_old, "the earlier summary (graze run --json)")->required();
  diffc->add_option("new", diff_new, "the later summary")->required();
  diffc->add_option("--fail-if", diff_fail_if,
                    "comma-separated conditions, e.g. 'misclassified>0,bits.p99>+2' (+/- values: new − old); the "
                    "names are a routine's numbers in the summary, as graze run --fail-if lists them");

  std::vector<std::string> merge_inputs;
  std::string merge_into;
  auto* merge = app.add_subcommand("merge", "combine campaign files (e.g. shards) into one");
  merge->add_option("inputs", merge_inputs, "campaign files")->required();
  merge->add_option("--into", merge_into, "the combined file (created if absent)")->required();

  std::string report_db, report_html, report_md, report_js, report_csv, report_baseline, report_render;
  auto* report = app.add_subcommand("report", "a campaign file as HTML (with plots), Markdown and JSON");
  report->add_option("db", report_db, "the campaign file (graze run --db)")->required();
  report->add_option("--html", report_html, "one self-contained HTML file");
  report->add_option("--md", report_md, "Markdown, for a bug tracker");
  report->add_option("--json", report_js, "JSON (schema graze.report/1)");
  report->add_option("--csv", report_csv, "the figures as one tidy table: a row per generator x routine x bucket");
  report->add_option("--render", report_render,
                     "a folder of graze render's images and --json summaries: the HTML shows the images, JSON and "
                     "Markdown their figures");
  report->add_option("--baseline", report_baseline,
                     "an earlier campaign file: what changed, with 95% intervals, regressions first");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (argc >= 2 && argv[1][0] != '-') {  // "graze bogus": say so, not "A subcommand is required"
      std::string names;
      bool known = false;
      for (const CLI::App* sc : app.get_subcommands([](CLI::App*) { return true; })) {
        known = known || sc->get_name() == argv[1];
        names += (names.empty() ? "" : ", ") + sc->get_name();
      }
      if (!known) {
        std::cerr << "graze: unknown command '" << graze::valid_utf8(argv[1]) << "' (commands: " << names << ")\n";
        return kUsage;
      }
    }
    app.exit(e);
    return kUsage;
  }
  auto dispatch = [&]() -> int {
    if (*list) return list_plugins.load("list") ? cmd_list() : kUsage;
    if (*classify) return cmd_classify(classify_file, method_of(classify_oracle));
    if (*run) return run_plugins.load("run") ? cmd_run(ra) : kUsage;
    if (*search)
      return !search_plugins.load("search") ? kUsage : cmd_search(search_routine, search_generator, search_budget, search_seed, search_objective, search_compare,
                        search_json);
    if (*shrinkc) {
      if (!shrink_plugins.load("shrink")) return kUsage;
      if (!shrink_db.empty()) {
        if (!shrink_routine.empty() || !shrink_case.empty()) {
          std::cerr << "graze shrink: --db shrinks a store's findings; it takes no --routine or case\n";
          return kUsage;
        }
        return cmd_shrink_db(shrink_db);
      }
      if (shrink_routine.empty() || shrink_case.empty()) {
        std::cerr << "graze shrink: give --routine and a case, or --db STORE\n";
        return kUsage;
      }
      return cmd_shrink(shrink_routine, shrink_case, shrink_line, shrink_min_bits);
    }
    if (*report) return cmd_report(report_db, report_html, report_md, report_js, report_csv, report_baseline, report_render);
    if (*merge) return cmd_merge(merge_inputs, merge_into);
    if (*renderc) {
      render_opts.method = method_of(render_oracle);
      return cmd_render(render_scene, render_opts, render_scale, render_json);
    }
    if (*diffc) return cmd_diff(diff_old, diff_new, diff_fail_if);
    if (*auditc) return audit_plugins.load("audit") ? cmd_audit(audit_args, audit_plugins.paths) : kUsage;
    if (*casesc) return cmd_cases(cases_generator, cases_count, cases_start, cases_seed);
    if (*replay) return !replay_plugins.load("replay") ? kUsage : cmd_replay(replay_case, replay_line, replay_routines, replay_json, replay_db);
    return kUsage;
  };
  int status = kUsage;
  try {
    status = dispatch();
  } catch (const std::bad_alloc&) {
    std::cerr << "graze: out of memory (a limit, or an input asking for more than the machine has)\n";
    return kUsage;
  } catch (const std::exception& e) {  // a bug: said, not std::terminate
    std::cerr << "graze: internal error (a bug): " << e.what() << '\n';
    return kUsage;
  }
  // Standard output that could not be written (a full disk, a closed pipe)
  // is an error too: `graze classify > /dev/full` must not exit 0.
  std::cout.flush();
  if (!std::cout.good()) {
    std::cerr << "graze: cannot write to standard output\n";
    return kUsage;
  }
  return status;
}


