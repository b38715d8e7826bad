// cli/cmd_ulpmap.cpp — graze ulpmap: a case's two inputs over the grid of adjacent floating-point numbers around it, each routine's answers beside the exact ones, as PNG images
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "campaign/store.hpp"
#include "cli/ulpmap.hpp"
#include "src/case.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

// The findings --db maps: each routine's first misclassification (the
// reasons a map shows: an answer on the wrong side, or a boundary wrongly
// said or not said), one image per routine.
bool mapped_reason(const std::string& r) {
  return r == "false_hit" || r == "false_miss" || r == "missed_boundary" || r == "false_boundary";
}

int cmd_ulpmap(const std::string& arg, long line_no, const std::string& routines, const std::string& db,
               const UlpmapOptions& o, const std::string& js) {
  std::vector<const Routine*> rs;
  try {
    rs = select_routines(routines);
  } catch (const std::exception& e) {
    std::cerr << "graze ulpmap: --routines: " << e.what() << '\n';
    return kUsage;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.png_dir, ec);  // before --json, which may be in it
  OutputFile out_js(js);
  if (!out_js.opened()) {
    std::cerr << "graze ulpmap: cannot write '" << out_js.path() << "'\n";
    return kUsage;
  }
  // What to map: the case given, for every routine; or with --db each
  // selected routine's first mapped finding, for that routine alone.
  std::vector<std::pair<Case, std::string>> cases;
  std::vector<std::vector<const Routine*>> whose;
  int status = kOk;
  if (!db.empty()) {
    std::map<std::string, const Routine*> by_name;
    for (const Routine* r : rs) by_name[r->name] = r;
    std::set<std::string> done;
    std::map<std::string, std::size_t> by_case;
    try {
      Store store(db, false);
      for (const Finding& f : store.findings()) {
        const auto it = by_name.find(f.routine);
        if (it == by_name.end() || done.count(f.routine) || !mapped_reason(f.reason)) continue;
        auto p = parse_case_json(f.case_json);
        if (!p.c) {
          std::cerr << "graze ulpmap: " << db << ": finding " << finding_signature(f) << ": " << p.error << "; left out\n";
          status = kSomeErrors;
          continue;
        }
        try {
          ulpmap_axes(*p.c);
        } catch (const UlpmapError&) {
          continue;  // a family without a point or ray to step
        }
        done.insert(f.routine);
        // Routines whose first finding is the same case share its map (and
        // its exact answers).
        const std::string key = dump_json(f.case_json);
        if (const auto at = by_case.find(key); at != by_case.end()) {
          whose[at->second].push_back(it->second);
          continue;
        }
        by_case[key] = cases.size();
        const std::string id = p.c->id.empty() ? finding_signature(f) : p.c->id;
        cases.emplace_back(*p.c, id);
        whose.push_back({it->second});
      }
    } catch (const StoreError& e) {
      std::cerr << "graze ulpmap: " << e.what() << '\n';
      return kUsage;
    }
    if (cases.empty()) std::cerr << "graze ulpmap: " << db << " has no misclassification of these routines to map\n";
  } else {
    Case c;
    std::string error;
    if (!read_case_arg(arg, line_no, c, error)) {
      std::cerr << "graze ulpmap: " << error << '\n';
      return kSomeErrors;
    }
    const std::string id = c.id.empty() ? "case" : c.id;
    cases.emplace_back(std::move(c), id);
    whose.push_back(rs);
  }
  json all = {{"schema", "graze.ulpmaps/1"}, {"maps", json::array()}};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    try {
      const UlpmapAxes ax = ulpmap_axes(cases[k].first);
      std::cerr << "graze ulpmap: " << cases[k].second << ", " << ax.name_a << " and " << ax.name_b << ", " << o.size
                << " x " << o.size << "\n";
      all["maps"].push_back(ulpmap(cases[k].first, cases[k].second, whose[k], o, std::cout));
    } catch (const UlpmapError& e) {
      std::cerr << "graze ulpmap: " << cases[k].second << ": " << e.what() << '\n';
      status = db.empty() ? kUsage : kSomeErrors;
    }
  }
  if (out_js.wanted())
    if (std::string e = out_js.write_and_close(dump_json(all, 1) + "\n"); !e.empty()) {
      std::cerr << "graze ulpmap: " << e << '\n';
      return kUsage;
    }
  return status;
}

class Ulpmap : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* u = app.add_subcommand("ulpmap", "a case's two inputs (a point's x and y, a ray origin across its "
                                           "direction) over the grid of adjacent floating-point numbers around it: "
                                           "the exact answers beside each routine's, as PNG images");
    u->add_option("case", ulpmap_case, "a case as JSON, a JSON Lines file (its first case, or --line) or a generated "
                                       "case's id (GENERATOR:SEED:INDEX); or none, with --db");
    u->add_option("--db", ulpmap_db, "map each selected routine's first misclassification in this campaign file");
    u->add_option("--line", ulpmap_line, "the line of the file to map");
    u->add_option("--routines", ulpmap_routines, "routines to map (default: all of the case's family)");
    u->add_option("--png", opts.png_dir, "the folder the images are written to")->required();
    u->add_option("--size", opts.size, "N: the grid is N x N adjacent numbers, the case in its middle (default 64)")
        ->check(CLI::Range(2, 1024));
    u->add_option("--threads", opts.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 256));
    u->add_option("--json", ulpmap_json, "write the summary here (schema graze.ulpmaps/1)");
    add_oracle_option(u, ulpmap_oracle);
    plugins_.add_to(u);
    return u;
  }
  int run() override {
    if (ulpmap_case.empty() == ulpmap_db.empty()) {
      std::cerr << "graze ulpmap: give a case, or --db and no case\n";
      return kUsage;
    }
    opts.method = method_of(ulpmap_oracle);
    return !plugins_.load("ulpmap") ? kUsage
                                    : cmd_ulpmap(ulpmap_case, ulpmap_line, ulpmap_routines, ulpmap_db, opts, ulpmap_json);
  }

 private:
  std::string ulpmap_case, ulpmap_db, ulpmap_routines = "*", ulpmap_json, ulpmap_oracle = "filtered";
  long ulpmap_line = 0;
  UlpmapOptions opts;
  PluginArgs plugins_;
};

}  // namespace

std::unique_ptr<Command> ulpmap_command() { return std::make_unique<Ulpmap>(); }

}  // namespace graze::cli
