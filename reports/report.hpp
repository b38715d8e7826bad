// reports/report.hpp — graze report: a campaign file rendered for people
// and scripts.
//
//   JSON      schema graze.report/1: every campaign's summary (graze.run/1
//             per generator, shards merged) and every finding
//   Markdown  for a bug tracker: the tables and the worst findings with
//             the command that replays each
//   HTML      one self-contained file: the tables (misclassification rates
//             with 95% intervals, bits of error mean/p99/max, cancellation),
//             plots drawn by gnuplot (SVG, inlined) of bits of error and of
//             misclassification against the grazing parameter, cancellation
//             histograms, and the worst cases with their hex-float inputs,
//             the exact answer, every routine's answer and the replay command
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace graze {

class Store;

// The report's data (schema graze.report/1). Campaigns: the runs of one
// generator, seed, count, routine selection and oracle, with their shards
// merged.
nlohmann::json report_json(Store& store);
std::string report_markdown(const nlohmann::json& report);
// gnuplot is looked up on PATH; without it the HTML says the plots are
// missing rather than failing.
std::string report_html(const nlohmann::json& report);

// The summaries `graze render --json` wrote into a folder (schema
// graze.render/1), for report["renders"]: checked as untrusted input (an
// image is a plain file name in the folder that begins as a PNG does, at
// most 16 MiB), each problem a line in `problems` and the summary left out.
// With images, each image is carried as base64 ("png_base64") for the HTML
// report, which shows them; JSON and Markdown take the figures alone.
nlohmann::json load_renders(const std::string& dir, bool with_images, std::vector<std::string>& problems);
// The ulp maps of the same folder (graze ulpmap's --json, schema
// graze.ulpmaps/1), for report["ulpmaps"], checked alike.
nlohmann::json load_ulpmaps(const std::string& dir, bool with_images, std::vector<std::string>& problems);

}  // namespace graze
