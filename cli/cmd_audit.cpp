// cli/cmd_audit.cpp — graze audit: your routines on every generator of their families beside the built-in ones: one campaign, one report, a gate
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "campaign/store.hpp"
#include "gen/generators.hpp"
#include "gen/transforms.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

// graze audit: a user's routines (their plugins) on every generator of their
// families, beside the built-in routines, into one campaign, one report and
// a gate (the per-generator summaries, the baseline `graze diff --fail-if`
// reads, and the conditions to give it).
struct AuditArgs {
  std::string routines;  // default: every plugin routine (every routine without plugins)
  std::string out = "graze-audit";
  std::uint64_t count = 2000, seed = 1;
  double budget = 0;  // seconds for the whole audit, shared out among its generators (0: --count alone)
  std::vector<std::string> meshes;
  std::vector<std::string> cases;  // case files of the user's (JSON Lines), each a campaign of its own
  bool quiet = false;
};

int cmd_audit(const AuditArgs& a, const std::vector<std::string>& plugins) {
  namespace fs = std::filesystem;
  std::vector<const Routine*> mine;
  try {
    if (!a.routines.empty()) {
      mine = select_routines(a.routines);
    } else {
      for (const auto& r : routines())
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
  std::vector<const Family*> families;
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
    for (const auto& g : gen::generators())
      if (g.family == f) gens.push_back(g.name);
    if (f->name() == std::string_view("mesh"))
      for (const auto& m : a.meshes) gens.push_back("mesh/file:" + m);
    // Under a transform too: the routines beside the built-ins, each under
    // every strategy (src/families/strategies.hpp).
    for (const auto& t : gen::audited_transforms())
      if (t.compare(0, f->name().size() + 1, std::string(f->name()) + "/") == 0) gens.push_back(t);
  }
  std::string patterns;
  for (const auto* r : mine) patterns += (patterns.empty() ? "" : ",") + r->name;
  int status = kOk;
  std::size_t k = 0;
  for (const auto& g : gens) {
    ++k;
    const gen::Generator* gen = gen::find_generator(g);
    if (!gen) {
      std::cerr << "graze audit: " << gen::generator_error() << '\n';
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
          r.routines += "," + std::string(m->family->name()) + "/" + m->variant + "@*/" + std::string(to_string(m->type));
      r.routines += "," + fam + "/*@*";
    }
    r.generator = g;
    r.count = std::to_string(heavy ? std::max<std::uint64_t>(1, a.count / 4) : a.count);
    // A budget: each generator its share of the time, --count cases at most
    // (a generator cut short is an incomplete campaign; --resume continues it).
    if (a.budget > 0) r.time_budget = a.budget / static_cast<double>(gens.size() + a.cases.size());
    r.seed = a.seed;
    r.db = db;
    r.chunk = 1000;
    r.quiet = true;
    r.silent = a.quiet;
    std::string file = g;
    for (auto& c : file)
      if (c == '/' || c == ':' || c == '@') c = '-';
    r.json_out = (fs::path(a.out) / (file + ".json")).string();
    if (!a.quiet) std::cerr << "graze audit: [" << k << "/" << gens.size() << "] " << g << ", " << r.count << " cases\n";
    if (const int rc = run_campaign(r); rc == kUsage) status = kUsage;
  }
  // The user's case files: each a campaign named by its file (run --cases
  // --db), the audited routines beside every built-in of the cases' families.
  for (const auto& f : a.cases) {
    RunArgs r;
    r.routines = patterns + ",*";
    r.cases = f;
    r.db = db;
    r.chunk = 1000;
    r.quiet = true;
    r.silent = a.quiet;
    r.json_out = (fs::path(a.out) / ("cases-" + fs::path(f).stem().string() + ".json")).string();
    if (!a.quiet) std::cerr << "graze audit: [cases] " << f << "\n";
    const int rc = run_campaign(r);
    if (rc == kUsage) status = kUsage;
    else if (rc == kSomeErrors && status == kOk) status = kSomeErrors;  // bad lines, said on stderr; the rest ran
  }
  // The failure modes' reproducers, shrunk into the store for the report.
  if (!a.quiet) std::cerr << "graze audit: shrinking each failure mode's example\n";
  if (shrink_store(db) != kOk) return kUsage;
  const std::string html = (fs::path(a.out) / "report.html").string(), md = (fs::path(a.out) / "report.md").string(),
                    js = (fs::path(a.out) / "report.json").string();
  if (write_report(ReportArgs{db, html, md, js, "", "", ""}) != kOk) return kUsage;
  // The gate: these summaries are the baseline; the conditions fail a later
  // audit that misclassifies more, crashes or hangs.
  {
    std::ofstream gate(fs::path(a.out) / "gate.txt");
    gate << "misclassified>+0,crashes>0,timeouts>0,bits.max>+1\n";
  }
  // The worst findings of the user's routines, each with the command that
  // replays it as pasted.
  try {
    Store store(db, false);
    auto fs_ = store.findings();
    std::set<std::string> names;
    for (const auto* r : mine) names.insert(r->name);
    std::vector<Finding> own;
    for (auto& f : fs_)
      if (names.count(f.routine)) own.push_back(std::move(f));
    std::stable_sort(own.begin(), own.end(), [](const Finding& x, const Finding& y) {
      const int rx = reason_rank(x.reason), ry = reason_rank(y.reason);
      return rx != ry ? rx < ry : x.bits > y.bits;
    });
    std::string plugin_args;
    for (const auto& p : plugins) plugin_args += " --plugin " + shell_quote(p);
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
      std::cout << "  " << own[i].routine << ": " << reason_label(own[i].reason) << " on " << own[i].generator
                << "\n    graze replay" << plugin_args << " --db " << shell_quote(db) << " "
                << finding_signature(own[i]) << "\n";
    std::cout << "gate: graze diff " << shell_quote(a.out) << "/GENERATOR.json NEW/GENERATOR.json --fail-if \"$(cat "
              << shell_quote((fs::path(a.out) / "gate.txt").string()) << ")\"\n";
  } catch (const StoreError& e) {
    std::cerr << "graze audit: " << e.what() << '\n';
    return kUsage;
  }
  return status;
}

class Audit : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* auditc = app.add_subcommand("audit", "your routines (--plugin) on every generator of their families, beside "
                                               "the built-in routines: one campaign, one report, a gate");
    plugins_.add_to(auditc);
    auditc->add_option("--routines", audit_args.routines, "the routines audited (default: every routine of the plugins)");
    auditc->add_option("--out", audit_args.out, "the folder written: campaign.db, report.html/.md/.json, one summary "
                                                "per generator, gate.txt (default graze-audit)");
    auditc->add_option("--count", audit_args.count, "cases a generator (default 2000; a quarter for implicit surfaces, "
                                                    "scenes and spawned rays)")
        ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100'000'000}));
    auditc->add_option("--budget", audit_args.budget,
                       "seconds for the audit's campaigns (shrinking and the report come after), shared equally among "
                       "its generators, each stopping at its share or at --count cases (a generator cut short is "
                       "marked incomplete in the report); default: --count alone")
        ->check(finite_in(0, 1e7, false));
    auditc->add_option("--seed", audit_args.seed, "the seed (default 1)");
    auditc->add_option("--mesh", audit_args.meshes, "a mesh file of yours (OFF, PLY, OBJ, STL) as a generator too; repeatable");
    auditc->add_option("--cases", audit_args.cases, "a JSON Lines file of your cases (graze cases, or your own) as a "
                                                    "campaign of its own, named by the file; repeatable")
        ->type_name("FILE");
    auditc->add_flag("--quiet", audit_args.quiet, "no progress lines");
    return auditc;
  }
  int run() override {
    return plugins_.load("audit") ? cmd_audit(audit_args, plugins_.paths) : kUsage;
  }

 private:
  AuditArgs audit_args;
  PluginArgs plugins_;
};

}  // namespace

std::unique_ptr<Command> audit_command() { return std::make_unique<Audit>(); }

}  // namespace graze::cli
