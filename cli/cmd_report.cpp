// cli/cmd_report.cpp — graze report: a campaign file as HTML (with plots), Markdown, JSON and CSV
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

#include "campaign/store.hpp"
#include "reports/overview.hpp"
#include "reports/report.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

class Report : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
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
    return report;
  }
  int run() override {
    return write_report(ReportArgs{report_db, report_html, report_md, report_js, report_csv, report_baseline, report_render});
  }

 private:
  std::string report_db, report_html, report_md, report_js, report_csv, report_baseline, report_render;
};

}  // namespace

int write_report(const ReportArgs& a) {
  const std::string &db = a.db, &html = a.html, &md = a.md, &js = a.json, &csv = a.csv, &baseline = a.baseline,
                    &renders = a.renders;
  try {
    OutputFile out_js(js), out_md(md), out_html(html), out_csv(csv);
    for (const OutputFile* o : {&out_js, &out_md, &out_html, &out_csv})
      if (!o->opened()) throw StoreError("cannot write '" + o->path() + "'");
    Store store(db, false);
    json r = report_json(store);
    if (!baseline.empty()) {
      Store old(baseline, false);
      r["comparison"] = compare_reports(r, report_json(old));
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
      Store old(baseline, false);
      warn_unknown(report_json(old), baseline);
    }
    std::vector<std::string> problems;
    if (!renders.empty()) r["renders"] = load_renders(renders, false, problems);
    if (!renders.empty()) {
      json maps = load_ulpmaps(renders, false, problems);
      if (!maps.empty()) r["ulpmaps"] = std::move(maps);
    }
    for (const auto& p : problems) std::cerr << "graze report: --render: " << p << '\n';
    std::string e;
    if (e.empty() && out_csv.wanted()) e = out_csv.write_and_close(report_csv(r));
    if (e.empty() && out_js.wanted()) e = out_js.write_and_close(dump_json(r) + "\n");  // compact: a record, not a page
    if (e.empty() && out_md.wanted()) e = out_md.write_and_close(report_markdown(r));
    if (e.empty() && out_html.wanted()) {
      if (!renders.empty()) {  // the images too, for the HTML alone
        std::vector<std::string> again;
        r["renders"] = load_renders(renders, true, again);
        if (r.contains("ulpmaps")) r["ulpmaps"] = load_ulpmaps(renders, true, again);
      }
      e = out_html.write_and_close(report_html(r));
    }
    if (!e.empty()) throw StoreError(e);
    if (js.empty() && md.empty() && html.empty() && csv.empty()) std::cout << report_markdown(r);
    std::cerr << "graze report: " << r["campaigns"].size() << " campaigns, " << r["findings_total"] << " findings (" << r["findings"].size()
              << " shown)\n";
  } catch (const StoreError& e) {
    std::cerr << "graze report: " << e.what() << '\n';
    return kUsage;
  }
  return kOk;
}

std::unique_ptr<Command> report_command() { return std::make_unique<Report>(); }

}  // namespace graze::cli
