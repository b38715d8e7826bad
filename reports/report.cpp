// reports/report.cpp
#include "reports/report.hpp"

#include "reports/overview.hpp"
#include "reports/report_css.hpp"
#include "reports/table.hpp"  // generated from reports/resources/report.css

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "src/case.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"
#include "campaign/replay.hpp"
#include "campaign/runner.hpp"
#include "campaign/shard.hpp"
#include "campaign/store.hpp"

namespace graze {

using nlohmann::json;

namespace {

// The findings worth showing first: misclassifications and cracks, then the
// largest errors; a few per routine.
std::vector<json> top_findings(const json& report, const std::string& generator, std::size_t limit) {
  std::vector<json> v;
  for (const auto& f : report["findings"])
    if (f["generator"] == generator) v.push_back(f);
  auto rank = [](const json& f) { return reason_rank(f["reason"].get<std::string>()); };
  std::stable_sort(v.begin(), v.end(), [&](const json& a, const json& b) {
    if (rank(a) != rank(b)) return rank(a) < rank(b);
    return a["bits"].get<double>() > b["bits"].get<double>();
  });
  std::vector<json> out;
  std::map<std::string, int> per_routine;
  for (const auto& f : v) {
    if (out.size() >= limit) break;
    if (per_routine[f["routine"].get<std::string>()]++ >= 2) continue;
    out.push_back(f);
  }
  return out;
}

constexpr std::size_t kTopFindings = 8;  // per generator, as the report shows them

}  // namespace

json report_json(Store& store) {
  // Group the runs of a campaign: everything but the shard.
  std::map<std::string, std::vector<std::int64_t>> groups;
  std::map<std::string, Store::RunRow> first;
  std::map<std::string, unsigned> shards;
  // Per campaign, the shards present: index → (done chunks, chunks).
  std::map<std::string, std::map<unsigned, std::pair<std::uint64_t, std::uint64_t>>> present;
  for (const auto& r : store.runs()) {
    const std::string key = r.key.generator + "|" + std::to_string(r.key.seed) + "|" + std::to_string(r.key.count) +
                            "|" + r.key.routines + "|" + r.key.oracle + "|" + std::to_string(r.key.chunk);
    groups[key].push_back(r.id);
    first.emplace(key, r);
    shards[key] = std::max(shards[key], r.key.shards);
    const std::uint64_t positions = shard_positions(r.key.count, r.key.shard, std::max(1u, r.key.shards));
    present[key][r.key.shard] = {store.done_chunks(r.id).size(),
                                 chunks_of(positions, std::max<std::uint64_t>(1, r.key.chunk))};
  }
  json campaigns = json::array();
  for (const auto& [key, ids] : groups) {
    const auto& row = first.at(key);
    json s = summarize(store, ids, /*worst_cases=*/false);
    json c = {{"generator", row.key.generator}, {"seed", row.key.seed}, {"count", row.key.count},
              {"routines", row.key.routines}, {"oracle", row.key.oracle}, {"runs", ids.size()},
              {"shards", shards[key]}};
    std::uint64_t cases = 0;
    for (const auto& r : s["routines"]) cases = std::max<std::uint64_t>(cases, r["cases"].get<std::uint64_t>());
    c["cases_done"] = cases;
    c["complete"] = ids.size() == shards[key] && cases == row.key.count;
    // A shard that never reached the store, or stopped part-way, is named.
    json missing = json::array(), incomplete = json::array();
    for (unsigned i = 0; i < shards[key]; ++i) {
      auto it = present[key].find(i);
      if (it == present[key].end()) missing.push_back(i);
      else if (it->second.first < it->second.second)
        incomplete.push_back({{"shard", i}, {"chunks_done", it->second.first}, {"chunks", it->second.second}});
    }
    c["shards_missing"] = missing;
    c["shards_incomplete"] = incomplete;
    c["summary"] = s;
    campaigns.push_back(c);
  }
  json findings = json::array();
  const auto reproducers = store.reproducers();
  for (const auto& f : store.findings()) {
    const std::string id = finding_signature(f);
    findings.push_back({{"id", id}, {"routine", f.routine}, {"generator", f.generator}, {"reason", f.reason},
                        {"bits", f.bits}, {"case_index", f.case_index}, {"case", f.case_json}});
    if (auto it = reproducers.find(id); it != reproducers.end())
      findings.back()["reproducer"] = {{"case", it->second.case_json}, {"shrunk", it->second.shrunk}};
  }
  // The report is the record of what it shows; the store keeps everything.
  // So each summary without its worst cases (every run summary and the
  // store keep them), the failure modes counted over every finding, and of
  // the findings those the report shows: each routine's most telling one,
  // each generator's worst, each failure mode's example.
  for (auto& c : campaigns)
    for (auto& r : c["summary"]["routines"]) r.erase("worst");  // empty: summarize kept none
  json rep = {{"schema", "graze.report/1"}, {"campaigns", campaigns}, {"findings", findings}};
  std::set<std::string> shown;
  json modes = json::array();
  for (const auto& m : failure_modes(rep)) {
    modes.push_back({{"family", m.family}, {"variant", m.variant}, {"reason", m.reason}, {"routines", m.routines},
                     {"generators", m.generators}, {"findings", m.findings}, {"example", m.example}});
    shown.insert(m.example["id"].get<std::string>());
  }
  for (const auto& f : overview(rep))
    for (const auto& r : f.routines)
      if (!r.finding.empty()) shown.insert(r.finding);
  for (const auto& c : campaigns)
    for (const auto& f : top_findings(rep, c["generator"].get<std::string>(), kTopFindings))
      shown.insert(f["id"].get<std::string>());
  json kept = json::array();
  for (auto& f : rep["findings"])
    if (shown.count(f["id"].get<std::string>())) kept.push_back(std::move(f));
  rep["findings_total"] = findings.size();
  rep["findings"] = std::move(kept);
  rep["failure_modes"] = std::move(modes);
  return rep;
}

namespace {

// "shards 2, 5 of 8 missing; shard 3 incomplete (4 of 10 chunks)", or ""
// for a campaign whose shards are all there and done.
std::string shard_status(const json& c) {
  std::string out;
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t k = 0; k < v.size() && k < 20; ++k) s += (k ? ", " : "") + v[k];
    if (v.size() > 20) s += ", … (" + std::to_string(v.size() - 20) + " more)";
    return s;
  };
  const auto shards = c.value("shards", 1u);
  if (const auto& m = c.value("shards_missing", json::array()); !m.empty()) {
    std::vector<std::string> v;
    for (const auto& x : m) v.push_back(std::to_string(x.get<unsigned>()));
    out = std::to_string(m.size()) + " of " + std::to_string(shards) + " shards missing (" + list(v) + ")";
  }
  if (const auto& inc = c.value("shards_incomplete", json::array()); !inc.empty()) {
    std::vector<std::string> v;
    for (const auto& x : inc)
      v.push_back(std::to_string(x["shard"].get<unsigned>()) + ": " + std::to_string(x["chunks_done"].get<std::uint64_t>()) +
                  " of " + std::to_string(x["chunks"].get<std::uint64_t>()) + " chunks");
    out += std::string(out.empty() ? "" : "; ") + std::to_string(inc.size()) + " of " + std::to_string(shards) +
           " shards incomplete (" + list(v) + ")";
  }
  return out;
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string pct(const json& rate) {
  return fmt("%.3g%%", 100 * rate["rate"].get<double>()) + " [" + fmt("%.3g", 100 * rate["lo"].get<double>()) + ", " +
         fmt("%.3g", 100 * rate["hi"].get<double>()) + "]";
}

std::string case_for_shell(const json& c) {
  json x = c;
  x.erase("graze");
  return shell_quote(dump_json(x));
}

// The family of a campaign's routines (nullptr when unknown: the report
// then shows only the common figures).
const Family* campaign_family(const json& c) {
  const json& rs = c["summary"]["routines"];
  if (!rs.is_array() || rs.empty() || !rs[0].contains("family") || !rs[0]["family"].is_string()) return nullptr;
  return find_family(rs[0]["family"].get<std::string>());
}

// A family figure's cell: its count, and its rate with the 95% interval.
// A routine's bits of error, or "—" where none was measured (a family
// without a t, as the point-in-polygon test, or no hit judged): not 0.00.
std::string bits_cell(const json& r, const char* k) {
  if (r.contains("errors_measured") && r["errors_measured"] == 0) return "\u2014";
  return fmt("%.2f", r["bits"][k]);
}

std::string figure_cell(const json& r, const Figure& f) {
  std::string s = r.contains(f.count_key) ? dump_json(r[f.count_key]) : "";
  if (!f.rate_key.empty() && r.contains(f.rate_key)) s += " · " + pct(r[f.rate_key]);
  return s;
}
std::string figure_heading(const Figure& f) { return f.label + (f.rate_key.empty() ? "" : " (95% CI)"); }

using report_table::html_escape;
using report_table::md_cell;

// ---- error images (graze render's summaries)

const char* const kPixelClasses[] = {"false_hit", "false_miss", "wrong_object", "wrong_root", "boundary", "fault", "invalid"};
// A BVH routine's class, in a summary only for the routines that count it:
// its column only where one of the scene's routines does.
constexpr const char* kTraversalMiss = "traversal_miss";
bool has_traversal(const json& render) {
  for (const auto& x : render["routines"])
    if (x["pixels"].contains(kTraversalMiss)) return true;
  return false;
}
std::string pixel_cell(const json& x, const char* c, const char* absent) {
  return x["pixels"].contains(c) ? std::to_string(x["pixels"].value(c, 0L)) : std::string(absent);
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    o += t[v >> 18], o += t[(v >> 12) & 63], o += t[(v >> 6) & 63], o += t[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    o += t[v >> 18], o += t[(v >> 12) & 63];
    o += i + 1 < bytes.size() ? t[(v >> 6) & 63] : '=';
    o += '=';
  }
  return o;
}

// ---- ulp maps (graze ulpmap's summaries)

const char* const kUlpCells[] = {"correct", "false_hit", "false_miss", "wrong_boundary", "boundary", "fault", "invalid"};

void ulpmaps_html(std::ostream& h, const json& maps) {
  h << "<h2 id='ulpmaps'>ULP maps</h2>\n<p class='note'>Each routine's first misclassification (<code>graze ulpmap "
       "--db</code>), its two inputs — a point's x and y, or a ray origin across its direction — stepped over the grid "
       "of adjacent floating-point numbers around it (floats for an f32 routine, doubles otherwise), the case in the "
       "middle (white ticks). Per routine: the exact answers (inside or hit blue, outside or miss dark, boundary white), "
       "the routine's answers, and its errors over the exact map in grey (false hit red, false miss blue, a wrong "
       "boundary magenta, boundary points a two-valued routine is not judged on grey).</p>\n";
  for (const auto& m : maps) {
    h << "<h3>" << html_escape(m.value("case", std::string())) << "</h3>\n<p class='note'>";
    for (const auto& a : m["axes"])
      h << html_escape(a.value("name", std::string())) << " around <code>" << html_escape(a.value("center", std::string()))
        << "</code>; ";
    h << m.value("size", 0) << " × " << m.value("size", 0) << " grid points</p>\n<table><tr><th>routine</th><th>grid</th>";
    for (const char* c : kUlpCells) h << "<th>" << c << "</th>";
    h << "</tr>\n";
    for (const auto& x : m["routines"]) {
      h << "<tr><td class='l'>" << html_escape(x.value("routine", std::string())) << "</td><td>"
        << html_escape(x.value("grid", std::string())) << "</td>";
      for (const char* c : kUlpCells) h << "<td>" << x["pixels"].value(c, 0L) << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n<div style='display:flex;flex-wrap:wrap;gap:8px;margin:1em 0'>\n";
    for (const auto& x : m["routines"])
      if (x.contains("png_base64"))
        h << "<img alt='" << html_escape(x.value("routine", std::string())) << " around "
          << html_escape(m.value("case", std::string())) << "' src='data:image/png;base64,"
          << x["png_base64"].get<std::string>() << "'>\n";
    h << "</div>\n";
  }
}

void ulpmaps_markdown(std::ostream& md, const json& maps) {
  md << "## ULP maps\n\nEach routine's first misclassification, its inputs over the grid of adjacent numbers around it "
        "(`graze ulpmap --db`; the images are in the HTML report).\n\n| case | routine | grid |";
  for (const char* c : kUlpCells) md << " " << c << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < std::size(kUlpCells); ++i) md << "---|";
  md << "\n";
  for (const auto& m : maps)
    for (const auto& x : m["routines"]) {
      md << "| `" << md_cell(m.value("case", std::string())) << "` | `" << md_cell(x.value("routine", std::string()))
         << "` | " << md_cell(x.value("grid", std::string())) << " |";
      for (const char* c : kUlpCells) md << " " << x["pixels"].value(c, 0L) << " |";
      md << "\n";
    }
  md << "\n";
}

// Text for a Markdown table cell: no pipes, backquotes or line breaks.
void renders_html(std::ostream& h, const json& renders) {
  h << "<h2 id='images'>Error images</h2>\n<p class='note'>Built-in scenes drawn by <code>graze render</code>, one "
       "pixel ray each: per routine, the exact view (each object its colour, shaded by the exact normal; ties and "
       "boundaries white), the routine's error map (false hit red, false miss blue, wrong object magenta, wrong root "
       "yellow, boundary grey, over the exact view in grey where it is right; for a BVH routine, a traversal miss cyan: "
       "a box on the ray's path rejected it where the triangle test alone hits) and its bits of error on the hits it "
       "got right (dark is good; the bar runs from 0 to the type's precision).</p>\n";
  for (const auto& r : renders) {
    h << "<h3>" << html_escape(r.value("scene", std::string())) << "</h3>\n<p class='note'>"
      << html_escape(r.value("summary", std::string())) << " (" << r.value("width", 0) << " × " << r.value("height", 0)
      << " pixels)</p>\n<table><tr><th>routine</th>";
    const bool traversal = has_traversal(r);
    if (traversal) h << "<th>" << kTraversalMiss << "</th>";
    for (const char* c : kPixelClasses) h << "<th>" << html_escape(std::string(c)) << "</th>";
    h << "<th>bits mean</th><th>bits max</th></tr>\n";
    for (const auto& x : r["routines"]) {
      h << "<tr><td class='l'>" << html_escape(x.value("routine", std::string())) << "</td>";
      if (traversal) h << "<td>" << pixel_cell(x, kTraversalMiss, "—") << "</td>";
      for (const char* c : kPixelClasses) h << "<td>" << x["pixels"].value(c, 0L) << "</td>";
      const json& b = x["bits"];
      h << "<td>" << (b["mean"].is_number() ? fmt("%.2f", b["mean"].get<double>()) : "—") << "</td><td>"
        << (b["max"].is_number() ? fmt("%.2f", b["max"].get<double>()) : "—") << "</td></tr>\n";
    }
    h << "</table>\n<div style='display:flex;flex-wrap:wrap;gap:8px;margin:1em 0'>\n";
    for (const auto& x : r["routines"])
      if (x.contains("png_base64"))
        h << "<img alt='" << html_escape(x.value("routine", std::string())) << " on "
          << html_escape(r.value("scene", std::string())) << "' src='data:image/png;base64,"
          << x["png_base64"].get<std::string>() << "'>\n";
    h << "</div>\n";
  }
}

void renders_markdown(std::ostream& md, const json& renders) {
  md << "## Error images\n\nPixels of each class per routine (`graze render`; the images are in the HTML report).\n\n";
  for (const auto& r : renders) {
    md << "### " << md_cell(r.value("scene", std::string())) << "\n\n| routine |";
    const bool traversal = has_traversal(r);
    if (traversal) md << " " << kTraversalMiss << " |";
    for (const char* c : kPixelClasses) md << " " << c << " |";
    md << " bits mean |\n|---|";
    for (std::size_t i = 0; i < std::size(kPixelClasses) + traversal; ++i) md << "---|";
    md << "---|\n";
    for (const auto& x : r["routines"]) {
      md << "| `" << md_cell(x.value("routine", std::string())) << "` |";
      if (traversal) md << " " << pixel_cell(x, kTraversalMiss, "—") << " |";
      for (const char* c : kPixelClasses) md << " " << x["pixels"].value(c, 0L) << " |";
      const json& b = x["bits"];
      md << " " << (b["mean"].is_number() ? fmt("%.2f", b["mean"].get<double>()) : "—") << " |\n";
    }
    md << "\n";
  }
}

// A gnuplot string literal of untrusted text (a generator or routine name
// read from a store): single-quoted, with every character outside a plain
// set (letters, digits, space, . _ / : + - ( ) | , = < > [ ] % #) replaced
// by '?', so that nothing can close the quote, start a command (system(),
// backquotes) or a new line.
std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (unsigned char c : s) {
    const bool plain = std::isalnum(c) || std::strchr(" ._/:+-()|,=<>[]%#", c) != nullptr;
    if (c == '@') q += "\\@";  // a strategy's name (sphere/far@translate); '@' alone is enhanced text's phantom box
    else q += plain && c != 0 ? static_cast<char>(c) : '?';
  }
  return q + "'";
}

// gnuplot's SVG without what draws nothing: its empty groups (a style set
// and unset per element) and the indentation — a quarter of the report's
// plots' bytes.
std::string compact_svg(const std::string& svg) {
  std::string out;
  out.reserve(svg.size());
  for (std::size_t i = 0; i < svg.size();) {
    if (svg.compare(i, 3, "<g ") == 0) {  // an empty group: "<g ...>", blanks, "</g>"
      const std::size_t close = svg.find('>', i);
      std::size_t j = close == std::string::npos ? close : close + 1;
      while (j < svg.size() && std::isspace(static_cast<unsigned char>(svg[j]))) ++j;
      if (j != std::string::npos && svg.compare(j, 4, "</g>") == 0) {
        i = j + 4;
        while (i < svg.size() && svg[i] == '\n') ++i;
        continue;
      }
    }
    if (svg[i] == '\n') {  // a line's indentation
      out += '\n';
      ++i;
      while (i < svg.size() && (svg[i] == ' ' || svg[i] == '\t')) ++i;
      continue;
    }
    out += svg[i++];
  }
  return out;
}

// gnuplot run on a script that `write` puts in a fresh folder (its data
// files beside it): the SVG it drew, or "" when gnuplot is missing or fails.
std::string gnuplot_svg(const std::function<void(const std::filesystem::path& dir, std::ostream& script)>& write,
                        const std::string& size = "820,420", int font = 10) {
  namespace fs = std::filesystem;
  char tmpl[] = "/tmp/graze-plot-XXXXXX";
  if (!mkdtemp(tmpl)) return "";
  const fs::path dir(tmpl);
  {
    std::ofstream script(dir / "plot.gp");
    script << "set terminal svg size " << size << " dynamic font 'sans," << font << "' background rgb 'white'\n"
           << "set output '" << (dir / "plot.svg").string() << "'\n";
    write(dir, script);
  }
  const std::string cmd = "gnuplot " + (dir / "plot.gp").string() + " 2>/dev/null";
  std::string svg;
  if (std::system(cmd.c_str()) == 0) {
    std::ifstream in(dir / "plot.svg");
    std::stringstream ss;
    ss << in.rdbuf();
    svg = ss.str();
    if (auto p = svg.find("<svg"); p != std::string::npos) svg = svg.substr(p);  // drop the XML prolog
    svg = compact_svg(svg);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return svg;
}

// The series as lines and points, on a log-2 x axis by default.
// series: name → [(x, y)].
std::string plot_svg(const std::string& title, const std::string& ylabel, bool logy,
                     const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>& series,
                     bool logx = true, const std::string& xlabel = "|grazing parameter|") {
  if (series.empty()) return "";
  return gnuplot_svg([&](const std::filesystem::path& dir, std::ostream& script) {
    script << "set title " << gnuplot_quote(title) << "\nset xlabel " << gnuplot_quote(xlabel) << "\nset ylabel "
           << gnuplot_quote(ylabel) << "\n"
           << "set key outside right top\nset grid\n";
    if (logx) script << "set logscale x 2\nset format x '2^{%L}'\n";
    if (logy) script << "set logscale y 10\n";
    script << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i) {
      const auto data = dir / (std::string("s") + std::to_string(i) + ".dat");
      std::ofstream d(data);
      for (const auto& [x, y] : series[i].second) d << x << ' ' << y << '\n';
      script << (i ? ", " : "") << "'" << data.string() << "' using 1:2 with linespoints lc rgb '"
             << type_colour(series[i].first) << "' title " << gnuplot_quote(series[i].first);
    }
    script << "\n";
  });
}

// Labelled points (one per routine) on log-log axes: accuracy against cost.
struct LabelledPoint {
  std::string label;
  double x, y;
  bool bad;
};
std::string plot_points_svg(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                            const std::vector<LabelledPoint>& points) {
  if (points.size() < 2) return "";
  return gnuplot_svg([&](const std::filesystem::path& dir, std::ostream& script) {
    script << "set title " << gnuplot_quote(title) << "\nset xlabel " << gnuplot_quote(xlabel) << "\nset ylabel "
           << gnuplot_quote(ylabel) << "\nset grid\nset key off\nset logscale x 2\nset logscale y 10\nset format y '10^{%L}'\n"
           << "set offsets graph 0.05, graph 0.25, graph 0.1, graph 0.1\n";
    const auto data = dir / "points.dat";
    std::ofstream d(data);
    for (const auto& p : points) {
      // A label is one data column: no blanks or quotes (names come from a store).
      std::string l;
      for (char ch : p.label) l += (std::isspace(static_cast<unsigned char>(ch)) || ch == '"' || ch == '\'') ? '_' : ch;
      d << p.x << ' ' << p.y << ' ' << (p.bad ? 1 : 0) << " \"" << l << "\"\n";
    }
    script << "plot '" << data.string() << "' using 1:2:($3 > 0.5 ? 0xD55E00 : 0x0072B2) with points pt 7 ps 0.8 lc rgb "
              "variable, '' using 1:2:4 with labels noenhanced left offset char 0.6,0 font 'sans,8'\n";
  });
}

// Series from by_grazing: (|grazing| = 2^e, value) per routine; both sides.
std::string small_multiples_svg(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                                bool logy, const std::vector<Panel>& panels) {
  if (panels.empty()) return "";
  const std::size_t cols = std::min<std::size_t>(3, panels.size()), rows = (panels.size() + cols - 1) / cols;
  return gnuplot_svg([&](const std::filesystem::path& dir, std::ostream& script) {
    script << "set multiplot layout " << rows << "," << cols << " title " << gnuplot_quote(title) << "\n"
           << "set logscale x 2\nset format x '2^{%L}'\nset grid\nset key top left font 'sans,8'\n"
           << "set xlabel " << gnuplot_quote(xlabel) << " font 'sans,8'\nset ylabel " << gnuplot_quote(ylabel)
           << " font 'sans,8'\n";
    if (logy) script << "set logscale y 10\nset format y '10^{%L}'\n";
    for (std::size_t p = 0; p < panels.size(); ++p) {
      script << "set title " << gnuplot_quote(panels[p].title) << "\nplot ";
      for (std::size_t k = 0; k < panels[p].curves.size(); ++k) {
        const Curve& c = panels[p].curves[k];
        const auto data = dir / std::string("p").append(std::to_string(p)).append("c").append(std::to_string(k)).append(".dat");
        std::ofstream d(data);
        for (std::size_t i = 0; i < c.pts.size(); ++i) {
          if (c.gap_before[i]) d << '\n';  // gnuplot breaks the line at a blank line
          d << c.pts[i].first << ' ' << c.pts[i].second << '\n';
        }
        script << (k ? ", " : "") << "'" << data.string() << "' using 1:2 with linespoints pt 7 ps 0.4 lw 1.5 lc rgb '"
               << c.colour << "' title " << gnuplot_quote(c.name);
      }
      script << "\n";
    }
    script << "unset multiplot\n";
  }, "1240," + std::to_string(60 + 250 * rows), 9);
}

// A plugin's routine: its variant is <plugin>.<name> (built-in names have no '.').
bool is_plugin_routine(const json& r) {
  return r.contains("variant") && r["variant"].is_string() && r["variant"].get<std::string>().find('.') != std::string::npos;
}

// The libraries section: per campaign with plugin routines, those routines
// and, beside them, the built-in routines of the same types. Each row:
// routine, strict, misclassified, false hit, false miss, the family's own
// figures, bits mean and max, crashes, timeouts, fp environment.
struct LibraryRows {
  std::string generator;
  const Family* family = nullptr;
  std::vector<json> plugin, builtin;
};
// The shipped libraries' routines (libraries = true) or the user's plugins'.
bool of_group(const json& r, bool libraries) {
  if (!is_plugin_routine(r)) return false;
  const std::string v = r["variant"].get<std::string>();
  return is_shipped_library(v.substr(0, v.find('.'))) == libraries;
}
std::vector<LibraryRows> library_rows(const json& report, bool libraries = true) {
  std::vector<LibraryRows> out;
  for (const auto& c : report["campaigns"]) {
    LibraryRows lr;
    lr.generator = c["generator"].get<std::string>();
    lr.family = campaign_family(c);
    std::set<std::string> types;
    for (const auto& r : c["summary"]["routines"])
      if (of_group(r, libraries)) {
        lr.plugin.push_back(r);
        types.insert(r.value("type", std::string()));
      }
    if (lr.plugin.empty()) continue;
    for (const auto& r : c["summary"]["routines"])
      if (!is_plugin_routine(r) && types.count(r.value("type", std::string()))) lr.builtin.push_back(r);
    out.push_back(std::move(lr));
  }
  return out;
}
std::string count_of(const json& r, const char* k) { return r.contains(k) ? dump_json(r[k]) : "0"; }

// The campaigns in reading order: by family, the hardest generator first;
// campaigns of no known family last.
std::vector<std::size_t> reading_order(const json& report, const std::vector<FamilyOverview>& ov) {
  std::vector<std::size_t> order;
  std::vector<bool> seen(report["campaigns"].size());
  for (const auto& f : ov)
    for (std::size_t i : f.campaigns) {
      order.push_back(i);
      seen[i] = true;
    }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i]) order.push_back(i);
  return order;
}

std::string ns_cell(double ns) {
  if (std::isnan(ns)) return "—";
  return ns < 1000 ? fmt("%.0f ns", ns) : fmt("%.2f µs", ns / 1000);
}

std::string rate_cell(std::uint64_t k, std::uint64_t n) {
  const Interval w = wilson(k, n);
  return std::to_string(k) + " of " + std::to_string(n) + " (" + fmt("%.3g%%", 100 * w.rate) + ", ≤ " +
         fmt("%.3g%%", 100 * w.hi) + ")";
}

// One failure mode's reproducer: the one the store keeps for its example
// (campaign/reproducers.hpp, made by `graze shrink --db`), or the example's
// case as found. A report computes nothing: a reproducer that does not read
// as a case (the store is untrusted input) is not shown.
struct Reproducer {
  json case_json;
  bool shrunk = false;
};
Reproducer reproducer(const FailureMode& m) {
  Reproducer out{m.example["case"], false};
  const auto it = m.example.find("reproducer");
  if (it == m.example.end() || !it->is_object() || !it->contains("case")) return out;
  if (!parse_case_json((*it)["case"]).c) return out;
  out.case_json = (*it)["case"];
  out.shrunk = it->value("shrunk", false) == true;
  return out;
}

// The headline failure modes with their reproducers, at most `limit`.
// At most `limit` modes, shared out among the families that have any (at
// least 4 each), in failure_modes' order: the last family in the list
// (implicit surfaces) is not crowded out by the first ones.
std::vector<std::pair<FailureMode, Reproducer>> headline_modes(const json& report, std::size_t limit) {
  std::vector<FailureMode> all = failure_modes(report);
  std::vector<std::string> families;
  for (const auto& m : all)
    if (std::find(families.begin(), families.end(), m.family) == families.end()) families.push_back(m.family);
  const std::size_t per = families.empty() ? limit : std::max<std::size_t>(4, limit / families.size());
  std::map<std::string, std::size_t> taken;
  std::vector<std::pair<FailureMode, Reproducer>> v;
  for (auto& m : all) {
    if (v.size() >= limit) break;
    if (taken[m.family]++ >= per) continue;
    Reproducer r = reproducer(m);
    v.push_back({std::move(m), std::move(r)});
  }
  return v;
}

std::string joined(const std::vector<std::string>& v, std::size_t most = 6) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < most; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > most) s += ", … (" + std::to_string(v.size()) + " in all)";
  return s;
}

// Whether a campaign's routines count iterations (the implicit root
// finders), and a routine's "mean / max" cell ("" when it does not).
bool has_iterations(const json& c) {
  for (const auto& r : c["summary"]["routines"])
    if (r.contains("iterations")) return true;
  return false;
}
std::string iterations_cell(const json& r) {
  if (!r.contains("iterations")) return "";
  return fmt("%.1f", r["iterations"]["mean"]).append(" / ").append(std::to_string(r["iterations"]["max"].get<long long>()));
}

constexpr std::size_t kHeadlineModes = 40;

constexpr const char* kComparisonNote =
    "Each routine × generator in both campaigns: the change in misclassification rate with a 95% interval "
    "(Newcombe's hybrid score), regressions first; the change in bits of error (no interval: a change of a whole "
    "bit in the largest error is flagged).";

}  // namespace


// ---- transform strategies (src/families/strategies.hpp)

// "textbook@world" → ("textbook", "@world"); a plain variant → (variant, "").
std::pair<std::string, std::string> split_strategy(const std::string& variant) {
  const auto at = variant.find('@');
  if (at == std::string::npos) return {variant, ""};
  return {variant.substr(0, at), variant.substr(at)};
}
bool has_normals(const json& c) {
  for (const auto& r : c["summary"]["routines"])
    if (r.contains("normal")) return true;
  return false;
}
std::string normal_cell(const json& r) {
  if (!r.contains("normal")) return "";
  const auto& n = r["normal"];
  return fmt("%.3g", n["ulps"]["p99"]) + " / " + fmt("%.3g", n["ulps"]["max"]) + " ε, " +
         std::to_string(n["flipped"].get<unsigned long long>()) + " flipped";
}
// The strategies side by side: one row per plain routine (variant/type),
// one column per strategy present, each cell the mean bits of error and the
// misclassified rate (and the normal's p99 error in ε) of that routine
// under that strategy. Empty when the campaign ran no strategy.
struct StrategyTable {
  std::vector<std::string> strategies;  // "" (model, the plain variant) first
  std::vector<std::string> rows;        // "textbook/f64"
  std::map<std::pair<std::string, std::string>, const json*> cells;
};
StrategyTable strategy_table(const json& c) {
  StrategyTable t;
  bool any = false;
  for (const auto& r : c["summary"]["routines"]) {
    const auto [base, st] = split_strategy(r["variant"].get<std::string>());
    any = any || !st.empty();
    const std::string row = base + "/" + r["type"].get<std::string>();
    if (std::find(t.strategies.begin(), t.strategies.end(), st) == t.strategies.end()) t.strategies.push_back(st);
    if (std::find(t.rows.begin(), t.rows.end(), row) == t.rows.end()) t.rows.push_back(row);
    t.cells[{row, st}] = &r;
  }
  if (!any) return {};
  std::stable_sort(t.strategies.begin(), t.strategies.end(), [](const auto& a, const auto& b) { return a.empty() && !b.empty(); });
  return t;
}
std::string strategy_name(const std::string& st) { return st.empty() ? "model (plain)" : st.substr(1); }
std::string strategy_cell(const json* r) {
  if (!r || (*r)["strict"].get<double>() == 0) return "";
  std::string s = fmt("%.2f", (*r)["bits"]["mean"]) + " b, " + fmt("%.3g", 100 * (*r)["misclassified_rate"]["rate"].get<double>()) + "%";
  if (r->contains("normal")) s += ", n " + fmt("%.3g", (*r)["normal"]["ulps"]["p99"]) + " ε";
  return s;
}
// Mean bits of error against the sweep (scale, translation, condition),
// one curve per strategy: the mean over its f64 routines of each bucket's
// mean, weighted by the bucket's strict cases.
std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> strategy_sweep(const json& c, std::string& name) {
  std::map<std::string, std::map<double, std::pair<double, double>>> acc;  // strategy → value → (Σ w·mean, Σ w)
  for (const auto& r : c["summary"]["routines"]) {
    if (r["type"] != "f64" || !r.contains("by_sweep")) continue;
    name = r["by_sweep"].value("name", std::string("sweep"));
    const std::string st = strategy_name(split_strategy(r["variant"].get<std::string>()).second);
    for (const auto& b : r["by_sweep"]["buckets"]) {
      const double w = b["strict"].get<double>();
      if (w <= 0) continue;
      auto& a = acc[st][b["value"].get<double>()];
      a.first += w * b["bits"]["mean"].get<double>();
      a.second += w;
    }
  }
  std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> out;
  for (const auto& [st, m] : acc) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& [x, a] : m) pts.push_back({x, a.first / a.second});
    if (pts.size() >= 2) out.push_back({st, pts});
  }
  return out;
}

// Routines a store names that this graze cannot describe (another graze's
// family or type): each campaign's, as "routine (why, N cases) on generator".
std::vector<std::string> unknown_routines(const json& report, bool html) {
  std::vector<std::string> out;
  for (const auto& c : report["campaigns"])
    if (c["summary"].contains("unknown_routines"))
      for (const auto& u : c["summary"]["unknown_routines"]) {
        const std::string routine = u.value("routine", std::string()), why = u.value("why", std::string()),
                          gen = c.value("generator", std::string());
        const std::string cases = std::to_string(u.value("cases", std::uint64_t{0}));
        out.push_back(html ? "<code>" + html_escape(routine) + "</code> on " + html_escape(gen) + " (" + html_escape(why) +
                                 ", " + cases + " cases)"
                           : "`" + md_cell(routine) + "` on " + md_cell(gen) + " (" + md_cell(why) + ", " + cases + " cases)");
      }
  return out;
}

// ---- the tables, built once for the Markdown and the HTML (reports/table.hpp)

namespace rt = report_table;

rt::Table comparison_table(const json& cmp) {
  rt::Table t;
  t.head = {"generator", "routine", "verdict", "misclassified now", "before", "change, points (95% CI)",
            "bits mean now", "before", "bits max now", "before"};
  for (const auto& r : cmp["rows"]) {
    const json& m = r["misclassified_rate"];
    rt::Row row;
    const bool bad = r["verdict"] == "regression" || r["bits_verdict"] == "more bits lost";
    const bool good = r["verdict"] == "improvement" || r["bits_verdict"] == "fewer bits lost";
    row.mark = bad ? rt::Row::Mark::bad : good ? rt::Row::Mark::good : rt::Row::Mark::none;
    row.cells = {rt::text(r["generator"].get<std::string>()), rt::name(r["routine"].get<std::string>()),
                 rt::text(r["verdict"].get<std::string>() +
                          (r["bits_verdict"] == "no change" ? "" : ", " + r["bits_verdict"].get<std::string>())),
                 rt::number(rate_cell(r["misclassified"]["new"], r["strict"]["new"])),
                 rt::number(rate_cell(r["misclassified"]["old"], r["strict"]["old"])),
                 rt::number(fmt("%+.3g", 100 * m["change"].get<double>()) + " [" + fmt("%+.3g", 100 * m["lo"].get<double>()) +
                            ", " + fmt("%+.3g", 100 * m["hi"].get<double>()) + "]"),
                 rt::number(fmt("%.2f", r["bits_mean"]["new"])), rt::number(fmt("%.2f", r["bits_mean"]["old"])),
                 rt::number(fmt("%.2f", r["bits_max"]["new"])), rt::number(fmt("%.2f", r["bits_max"]["old"]))};
    t.rows.push_back(std::move(row));
  }
  return t;
}

rt::Table glance_table(const FamilyOverview& f) {
  rt::Table t;
  t.head = {"#", "routine", "misclassified, all generators", "on generators", "worst generator", "bits max",
            "cost per case", "finding"};
  int rank = 0;
  for (const auto& r : f.routines) {
    rt::Row row;
    const bool bad = r.misclassified > 0 || r.crashes + r.timeouts > 0;
    row.mark = bad ? rt::Row::Mark::bad : rt::Row::Mark::good;
    rt::Cell worst = rt::text(r.worst_generator.empty() ? "—" : r.worst_generator);
    if (!r.worst_generator.empty()) worst.link = r.worst_generator, worst.note = "(" + fmt("%.3g%%", 100 * r.worst_rate) + ")";
    rt::Cell bits = rt::number(fmt("%.2f", r.max_bits));
    if (!r.max_bits_generator.empty()) bits.note = "(" + r.max_bits_generator + ")";
    row.cells = {rt::number(std::to_string(++rank)), rt::name(r.routine),
                 rt::number(rate_cell(r.misclassified, r.strict) +
                            (r.crashes + r.timeouts ? ", " + std::to_string(r.crashes) + " crashes, " +
                                                          std::to_string(r.timeouts) + " timeouts"
                                                    : "")),
                 rt::number(std::to_string(r.failing_generators.size()) + " of " +
                            std::to_string(f.campaigns.size() - r.not_run.size()) +
                            (r.not_run.empty() ? std::string() : "; not run on " + joined(r.not_run))),
                 worst, bits, rt::number(ns_cell(r.ns_per_case)), r.finding.empty() ? rt::text("—") : rt::name(r.finding)};
    t.rows.push_back(std::move(row));
  }
  return t;
}

rt::Table library_table(const LibraryRows& lr) {
  rt::Table t;
  const auto& figs = lr.family ? lr.family->figures() : std::vector<Figure>{};
  t.head = {"routine", "strict", "misclassified (95% CI)", "false hit", "false miss"};
  for (const Figure& f : figs) t.head.push_back(figure_heading(f));
  for (const char* h : {"bits mean", "max", "crashes", "timeouts", "fpenv", "NaN answers", "outside contract"})
    t.head.push_back(h);
  t.head_title.resize(t.head.size());
  t.head_title.back() = "cases outside the routine's stated contract (GRAZE_NO_INSIDE: rays from inside a solid; "
                        "GRAZE_CULL_BACK: first hits not on a front face; GRAZE_OUTSIDE_RANGE: beyond its working "
                        "range), not judged";
  for (const auto* rows : {&lr.plugin, &lr.builtin})
    for (const auto& r : *rows) {
      rt::Row row;
      if (r["misclassified"].get<double>() > 0) row.mark = rt::Row::Mark::bad;
      rt::Cell who = rt::name(r["routine"].get<std::string>());
      if (rows == &lr.builtin) who.note = "(built-in)";
      row.cells = {who, rt::number(dump_json(r["strict"])), rt::number(pct(r["misclassified_rate"])),
                   rt::number(dump_json(r["false_hit"])), rt::number(dump_json(r["false_miss"]))};
      for (const Figure& f : figs) row.cells.push_back(rt::number(figure_cell(r, f)));
      row.cells.push_back(rt::number(bits_cell(r, "mean")));
      row.cells.push_back(rt::number(bits_cell(r, "max")));
      for (const char* k : {"crashes", "timeouts", "fpenv", "nan_answers", "outside_contract"})
        row.cells.push_back(rt::number(count_of(r, k)));
      t.rows.push_back(std::move(row));
    }
  return t;
}

// A campaign's routines: the common figures, the family's own, and the
// iterations and normals where the campaign has them.
rt::Table campaign_table(const json& c) {
  rt::Table t;
  const Family* fam = campaign_family(c);
  static const std::vector<Figure> no_figures;
  const auto& figs = fam ? fam->figures() : no_figures;
  const bool iters = has_iterations(c), normals = has_normals(c);
  t.head = {"routine", "strict", "boundary", "misclassified (95% CI)", "false hit", "false miss", "wrong root"};
  for (const Figure& f : figs) t.head.push_back(figure_heading(f));
  for (const char* h : {"bits mean", "p99", "max", "cancellation max"}) t.head.push_back(h);
  if (iters) t.head.push_back("iterations mean / max");
  if (normals) t.head.push_back("normal p99 / max, flipped");
  for (const auto& r : c["summary"]["routines"]) {
    rt::Row row;
    if (r["misclassified"].get<double>() > 0) row.mark = rt::Row::Mark::bad;
    row.cells = {rt::name(r["routine"].get<std::string>()), rt::number(dump_json(r["strict"])),
                 rt::number(dump_json(r["boundary"])), rt::number(pct(r["misclassified_rate"])),
                 rt::number(dump_json(r["false_hit"])), rt::number(dump_json(r["false_miss"])),
                 rt::number(dump_json(r["wrong_root"]))};
    for (const Figure& f : figs) row.cells.push_back(rt::number(figure_cell(r, f)));
    for (const char* k : {"mean", "p99", "max"}) row.cells.push_back(rt::number(bits_cell(r, k)));
    row.cells.push_back(rt::number(fmt("%.1f", r["cancellation_bits"]["max"])));
    if (iters) row.cells.push_back(rt::number(iterations_cell(r)));
    if (normals) row.cells.push_back(rt::number(normal_cell(r)));
    t.rows.push_back(std::move(row));
  }
  return t;
}

rt::Table strategies_table(const StrategyTable& st) {
  rt::Table t;
  t.head = {"routine"};
  for (const auto& x : st.strategies) t.head.push_back(strategy_name(x));
  for (const auto& name : st.rows) {
    rt::Row row;
    row.cells.push_back(rt::name(name));
    for (const auto& x : st.strategies) {
      const auto it = st.cells.find({name, x});
      const json* r = it == st.cells.end() ? nullptr : it->second;
      rt::Cell cell = rt::number(strategy_cell(r));
      cell.bad = r && (*r)["misclassified"].get<double>() > 0;
      row.cells.push_back(cell);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string report_markdown(const json& report) {
  std::ostringstream md;
  md << "# graze report\n\n";
  const auto ov = overview(report);
  if (report.contains("comparison")) {
    const json& cmp = report["comparison"];
    md << "## Compared with the baseline\n\n" << kComparisonNote << "\n\n" << rt::markdown(comparison_table(cmp)) << "\n";
    for (const char* k : {"only_new", "only_old"})
      if (!cmp[k].empty()) {
        md << (std::string(k) == "only_new" ? "Only in this campaign" : "Only in the baseline") << ": ";
        for (std::size_t i = 0; i < cmp[k].size(); ++i)
          md << (i ? ", " : "") << "`" << md_cell(cmp[k][i]["routine"].get<std::string>()) << "` on "
             << md_cell(cmp[k][i]["generator"].get<std::string>());
        md << "\n\n";
      }
  }
  if (const auto u = unknown_routines(report, false); !u.empty()) {
    md << "## Routines this graze does not know\n\nThe store names them; their figures are kept in it, but this graze "
          "cannot describe or rank them:\n\n";
    for (const auto& line : u) md << "- " << line << "\n";
    md << "\n";
  }
  md << "## At a glance\n\nPer family, every routine over all its generators, ranked: no crash or timeout first, then "
        "the lowest misclassification rate, then the fewest bits lost; a routine that did not run some of the family's "
        "generators (\"not run\") is ranked after those that ran them all. Sections below follow the families, the "
        "hardest generator first.\n\n";
  for (const auto& f : ov) {
    md << "### " << f.family << "\n\n" << rt::markdown(glance_table(f));
    md << "\nGenerators, hardest first: ";
    for (std::size_t k = 0; k < f.campaigns.size(); ++k) {
      const auto& c = report["campaigns"][f.campaigns[k]];
      const auto [hk, hn] = hardness_counts(c);
      md << (k ? ", " : "") << c["generator"].get<std::string>() << " (" << counted_rate(hk, hn) << ")";
    }
    md << "\n\n";
  }
  if (const auto modes = headline_modes(report, kHeadlineModes); !modes.empty()) {
    md << "## Failure modes\n\nEach variant of a family failing one way, over its types and generators, with one "
          "reproducer (shrunk by `graze shrink --db`, which the audits run, where the routine was loaded; a mode without "
          "one shows its case as found).\n\n";
    for (const auto& [m, rep] : modes)
      md << "- **" << m.family << "/" << m.variant << ": " << m.reason << "** — " << m.findings << " findings; "
         << joined(m.routines) << "; on " << joined(m.generators) << (rep.shrunk ? "; shrunk:" : ":")
         << "\n\n  ```\n  graze replay " << case_for_shell(rep.case_json) << "\n  ```\n";
    md << "\n";
  }
  for (const bool libraries : {false, true}) {
    const auto libs = library_rows(report, libraries);
    if (libs.empty()) continue;
    md << (libraries ? "## Libraries\n\nThe routines of the library adapters graze ships (the libraries people link)"
                     : "## Your routines\n\nThe routines of your plugins")
       << " beside graze's built-in routines of the same "
          "types, on the same cases. A stated contract is honoured: cases outside it (`GRAZE_NO_INSIDE`, "
          "rays from inside a solid; `GRAZE_CULL_BACK`, first hits not on a front face; `GRAZE_OUTSIDE_RANGE`, "
          "inputs beyond its working range) are counted in their own column, not judged; both triangles of an edge are double hits only under `GRAZE_PARITY`.\n\n";
    for (const auto& lr : libs) {
      md << "### " << lr.generator << "\n\n" << rt::markdown(library_table(lr));
      md << "\n";
    }
  }
  for (std::size_t ci : reading_order(report, ov)) {
    const json& c = report["campaigns"][ci];
    md << "## " << c["generator"].get<std::string>() << " — seed " << c["seed"] << ", " << c["cases_done"] << " of "
       << c["count"] << " cases" << (c["complete"].get<bool>() ? "" : " (incomplete: --resume continues)") << "\n\n";
    if (const std::string st = shard_status(c); !st.empty()) md << "**" << st << "**\n\n";  // numbers only
    md << rt::markdown(campaign_table(c));
    if (const StrategyTable st = strategy_table(c); !st.rows.empty())
      md << "\nStrategies side by side (mean bits of error, misclassified, the normal's p99 error in ε):\n\n"
         << rt::markdown(strategies_table(st));
    const auto top = top_findings(report, c["generator"], kTopFindings);
    if (!top.empty()) {
      md << "\nWorst findings:\n\n";
      for (const auto& f : top)
        md << "- `" << f["routine"].get<std::string>() << "`: " << f["reason"].get<std::string>()
           << (f["bits"].get<double>() > 0 ? " (" + fmt("%.1f", f["bits"]) + " bits)" : "") << "\n\n  ```\n  graze replay "
           << case_for_shell(f["case"]) << "\n  ```\n";
    }
    md << "\n";
  }
  if (report.contains("renders") && !report["renders"].empty()) renders_markdown(md, report["renders"]);
  if (report.contains("ulpmaps") && !report["ulpmaps"].empty()) ulpmaps_markdown(md, report["ulpmaps"]);
  return md.str();
}

namespace {

// A file of the render folder read whole, if it is a regular file (not a
// FIFO, which would block, nor a device such as /dev/zero, which never
// ends) of at most `cap` bytes; else the problem.
std::string read_bounded(const std::filesystem::path& p, std::uintmax_t cap, std::string& problem) {
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  if (ec || !std::filesystem::is_regular_file(st)) {
    problem = "not a regular file";
    return {};
  }
  const auto size = std::filesystem::file_size(p, ec);
  if (ec || size > cap) {
    problem = "larger than " + std::to_string(cap >> 20) + " MiB";
    return {};
  }
  std::ifstream in(p, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

}  // namespace

namespace {

// The images a report inlines, each once, within its budgets: an image of
// 16 MiB at most and 256 MiB of images in all.
class ImageBudget {
 public:
  ImageBudget(std::string dir, bool with_images) : dir_(std::move(dir)), with_images_(with_images) {}
  // Checks image `png` (a plain file name, shown nowhere else) and puts it
  // in y ("png", and "png_base64" when images are inlined); throws the problem.
  void take(const std::string& png, const std::string& here, json& y) {
    constexpr std::uintmax_t kImageCap = 16u << 20, kImagesCap = 256u << 20;
    if (!plain_name(png)) throw std::runtime_error("image name '" + valid_utf8(png) + "' is not a plain file name");
    if (const auto it = shown_.find(png); it != shown_.end())
      throw std::runtime_error("image '" + png + "' is already shown (" + it->second + ")");
    shown_[png] = here;
    y["png"] = png;
    if (!with_images_) return;
    std::string why;
    const std::string bytes = read_bounded(std::filesystem::path(dir_) / png, kImageCap, why);
    if (!why.empty()) throw std::runtime_error("image '" + png + "': " + why);
    if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) throw std::runtime_error("'" + png + "' is not a PNG image");
    if (inlined_ + bytes.size() > kImagesCap)
      throw std::runtime_error("image '" + png + "' would take the report's images past 256 MiB");
    inlined_ += bytes.size();
    y["png_base64"] = base64(bytes);
  }

 private:
  static bool plain_name(const std::string& n) {
    if (n.empty() || n.size() > 200 || n[0] == '.') return false;
    for (unsigned char c : n)
      if (!std::isalnum(c) && c != '_' && c != '-' && c != '.') return false;
    return true;
  }
  std::string dir_;
  bool with_images_;
  std::map<std::string, std::string> shown_;  // image -> where it is shown
  std::uintmax_t inlined_ = 0;
};

// The summaries (*.json) of folder dir, sorted, each read within 16 MiB and
// parsed; fn(file, summary) takes the ones it knows, a problem thrown
// leaving that file out (and said).
void each_summary(const std::string& dir, std::vector<std::string>& problems, const char* what,
                  const std::function<void(const json&)>& fn) {
  constexpr std::uintmax_t kSummaryCap = 16u << 20;
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") files.push_back(e.path());
  if (ec) {
    problems.push_back(valid_utf8(dir) + ": " + ec.message());
    return;
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      std::string problem;
      const std::string text = read_bounded(f, kSummaryCap, problem);
      if (!problem.empty()) throw std::runtime_error(problem);
      fn(json::parse(text));
    } catch (const std::exception& e) {
      problems.push_back(valid_utf8(f.string()) + ": not " + what + " graze can read (" + valid_utf8(e.what()) + "); left out");
    }
  }
}

}  // namespace

json load_renders(const std::string& dir, bool with_images, std::vector<std::string>& problems) {
  json out = json::array();
  ImageBudget images(dir, with_images);
  each_summary(dir, problems, "a render summary", [&](const json& j) {
    if (!j.is_object() || j.value("schema", std::string()) != "graze.render/1") return;  // not a render summary
    json r = {{"scene", valid_utf8(j.at("scene").get<std::string>())},
              {"summary", valid_utf8(j.value("summary", std::string()))},
              {"width", j.at("width").get<int>()},
              {"height", j.at("height").get<int>()},
              {"routines", json::array()}};
    for (const auto& x : j.at("routines")) {
      json y = {{"routine", valid_utf8(x.at("routine").get<std::string>())}, {"pixels", json::object()}};
      for (const char* c : kPixelClasses) y["pixels"][c] = x.at("pixels").value(c, 0L);
      if (x.at("pixels").contains(kTraversalMiss)) y["pixels"][kTraversalMiss] = x.at("pixels").value(kTraversalMiss, 0L);
      y["pixels"]["correct"] = x.at("pixels").value("correct", 0L);
      const json& b = x.at("bits");
      y["bits"] = {{"measured", b.value("measured", 0L)},
                   {"mean", b["mean"].is_number() ? b["mean"] : json(nullptr)},
                   {"max", b["max"].is_number() ? b["max"] : json(nullptr)}};
      images.take(x.at("png").get<std::string>(), r["scene"].get<std::string>() + ", " + y["routine"].get<std::string>(), y);
      r["routines"].push_back(std::move(y));
    }
    out.push_back(std::move(r));
  });
  // By scene name: a scene at the origin before its copies far from it.
  std::stable_sort(out.begin(), out.end(), [](const json& a, const json& b) {
    return a["scene"].get<std::string>() < b["scene"].get<std::string>();
  });
  return out;
}

json load_ulpmaps(const std::string& dir, bool with_images, std::vector<std::string>& problems) {
  json out = json::array();
  ImageBudget images(dir, with_images);
  each_summary(dir, problems, "an ulp-map summary", [&](const json& j) {
    if (!j.is_object() || j.value("schema", std::string()) != "graze.ulpmaps/1") return;
    for (const auto& m : j.at("maps")) {
      json r = {{"case", valid_utf8(m.at("case").get<std::string>())},
                {"family", valid_utf8(m.at("family").get<std::string>())},
                {"size", m.at("size").get<int>()},
                {"axes", json::array()},
                {"routines", json::array()}};
      for (const auto& a : m.at("axes"))
        r["axes"].push_back({{"name", valid_utf8(a.at("name").get<std::string>())},
                             {"center", valid_utf8(a.at("center").get<std::string>())}});
      for (const auto& x : m.at("routines")) {
        json y = {{"routine", valid_utf8(x.at("routine").get<std::string>())},
                  {"grid", valid_utf8(x.at("grid").get<std::string>())},
                  {"pixels", json::object()}};
        for (const char* c : kUlpCells) y["pixels"][c] = x.at("pixels").value(c, 0L);
        images.take(x.at("png").get<std::string>(), r["case"].get<std::string>() + ", " + y["routine"].get<std::string>(), y);
        r["routines"].push_back(std::move(y));
      }
      out.push_back(std::move(r));
    }
  });
  return out;
}

std::string report_html(const json& report) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>graze report</title><style>\n"
    << kReportCss << "</style></head><body>\n<h1>graze report</h1>\n";
  h << "<p class='note'>Exact verdicts and correctly rounded t by graze's exact oracle; misclassification rates over "
       "the non-boundary cases with 95% Wilson intervals; bits of error = log2(1 + ulps) in the routine's own type."
       "</p>\n";
  int plots = 0;
  const auto ov = overview(report);
  const auto modes = headline_modes(report, kHeadlineModes);
  // The table of contents: every section, the generators hardest first.
  h << "<nav><b>Contents</b><ul>";
  if (report.contains("comparison")) h << "<li><a href='#comparison'>Compared with the baseline</a></li>";
  h << "<li><a href='#glance'>At a glance</a>: ";
  for (std::size_t k = 0; k < ov.size(); ++k)
    h << (k ? ", " : "") << "<a href='#glance-" << html_escape(ov[k].family) << "'>" << html_escape(ov[k].family) << "</a>";
  h << "</li>";
  if (report.contains("renders") && !report["renders"].empty())
    h << "<li><a href='#images'>Error images</a> (" << report["renders"].size() << " scenes)</li>";
  if (report.contains("ulpmaps") && !report["ulpmaps"].empty())
    h << "<li><a href='#ulpmaps'>ULP maps</a> (" << report["ulpmaps"].size() << " cases)</li>";
  if (!modes.empty()) h << "<li><a href='#modes'>Failure modes</a> (" << modes.size() << ")</li>";
  if (!library_rows(report, false).empty()) h << "<li><a href='#yours'>Your routines</a></li>";
  if (!library_rows(report).empty()) h << "<li><a href='#libraries'>Libraries</a></li>";
  for (const auto& f : ov) {
    h << "<li>" << html_escape(f.family) << ": ";
    for (std::size_t k = 0; k < f.campaigns.size(); ++k) {
      const auto& c = report["campaigns"][f.campaigns[k]];
      const std::string gen = c["generator"];
      h << (k ? ", " : "") << "<a href='#" << html_escape(gen) << "'>" << html_escape(gen.substr(gen.find('/') + 1))
        << "</a> <span class='note'>" << html_escape(counted_rate(hardness_counts(c).first, hardness_counts(c).second))
        << "</span>";
    }
    h << "</li>";
  }
  h << "</ul></nav>\n";
  if (report.contains("comparison")) {
    const json& cmp = report["comparison"];
    h << "<h2 id='comparison'>Compared with the baseline</h2>\n<p class='note'>Baseline "
      << html_escape(cmp.value("baseline", std::string())) << ". " << kComparisonNote << "</p>\n"
      << rt::html(comparison_table(cmp));
    for (const char* k : {"only_new", "only_old"})
      if (!cmp[k].empty()) {
        h << "<p class='note'>" << (std::string(k) == "only_new" ? "Only in this campaign" : "Only in the baseline") << ": ";
        for (std::size_t i = 0; i < cmp[k].size(); ++i)
          h << (i ? ", " : "") << html_escape(cmp[k][i]["routine"]) << " on " << html_escape(cmp[k][i]["generator"]);
        h << "</p>\n";
      }
  }
  if (const auto u = unknown_routines(report, true); !u.empty()) {
    h << "<h2 id='unknown'>Routines this graze does not know</h2>\n<p class='note'>The store names them; their figures "
         "are kept in it, but this graze cannot describe or rank them.</p>\n<ul>\n";
    for (const auto& line : u) h << "<li>" << line << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2 id='glance'>At a glance</h2>\n<p class='note'>Per family, every routine over all its generators, ranked: "
       "no crash or timeout first, then the lowest misclassification rate (with the 95% upper bound), then the fewest "
       "bits lost; a routine that did not run some of the family's generators (not run) after those that ran them all. "
       "The worst generator links to its section; the finding replays with <code>graze replay ID --db "
       "CAMPAIGN.db</code>.</p>\n";
  for (const auto& f : ov) {
    h << "<h3 id='glance-" << html_escape(f.family) << "'>" << html_escape(f.family) << "</h3>\n"
      << rt::html(glance_table(f));
    // Is the robust routine worth it? Accuracy against cost, one point per
    // routine: the 95% upper bound of its misclassification rate (never 0,
    // so a routine that never failed is drawn at what the cases prove).
    std::vector<LabelledPoint> pts;
    for (const auto& r : f.routines)
      if (!std::isnan(r.ns_per_case) && r.strict > 0)
        pts.push_back({r.routine.substr(r.routine.find('/') + 1), r.ns_per_case, wilson(r.misclassified, r.strict).hi,
                       r.misclassified > 0});
    if (const auto svg = plot_points_svg(f.family + ": accuracy against cost (orange: misclassified somewhere)",
                                         "time per case, ns (the routine alone, noisy)",
                                         "misclassified, 95% upper bound", pts);
        !svg.empty()) {
      h << "<div class='plot'>" << svg << "</div>\n";
      ++plots;
    }
  }
  if (report.contains("renders") && !report["renders"].empty()) renders_html(h, report["renders"]);
  if (report.contains("ulpmaps") && !report["ulpmaps"].empty()) ulpmaps_html(h, report["ulpmaps"]);
  if (!modes.empty()) {
    h << "<h2 id='modes'>Failure modes</h2>\n<p class='note'>Each variant of a family failing one way, over its types "
         "and generators, with one reproducer, shrunk by graze's shrinker (<code>graze shrink --db</code>, which the "
         "audits run) where the routine was loaded: fewer significant bits, the same failure; a mode without one "
         "shows its case as found.</p>\n";
    for (const auto& [m, rep] : modes) {
      h << "<p><b>" << html_escape(m.family + "/" + m.variant) << ": " << html_escape(m.reason) << "</b> — "
        << m.findings << " findings; " << html_escape(joined(m.routines)) << "; on " << html_escape(joined(m.generators))
        << (rep.shrunk ? " — shrunk:" : ":") << "</p>\n<pre>graze replay " << html_escape(case_for_shell(rep.case_json))
        << "</pre>\n";
    }
  }
  for (const bool libraries : {false, true}) {
    const auto libs = library_rows(report, libraries);
    if (libs.empty()) continue;
    h << (libraries ? "<h2 id='libraries'>Libraries</h2>\n<p class='note'>The routines of the library adapters graze "
                      "ships (the libraries people link)"
                    : "<h2 id='yours'>Your routines</h2>\n<p class='note'>The routines of your plugins")
      << " beside graze's built-in routines of the same types, on the same cases. A stated contract (a plugin flag: "
         "<code>GRAZE_NO_INSIDE</code>, no answer from inside a solid; <code>GRAZE_PARITY</code>, each crossing once; "
         "<code>GRAZE_CULL_BACK</code>, back faces culled (first hits not on a front face are not judged); or a routine's <code>GRAZE_OUTSIDE_RANGE</code> answer, an input beyond the working range its library states) "
         "is honoured: the cases outside it are counted in their own column, not judged, and both triangles of an "
         "edge are a failure (double hits) only under parity, else counted as double reports.</p>\n";
    for (const auto& lr : libs) {
      h << "<h3>" << html_escape(lr.generator) << "</h3>\n" << rt::html(library_table(lr));
    }
  }
  const auto all_routines = select_routines("*");  // replay keeps those of the case's family
  for (std::size_t ci : reading_order(report, ov)) {
    const json& c = report["campaigns"][ci];
    const std::string gen = c["generator"];
    h << "<h2 id='" << html_escape(gen) << "'>" << html_escape(gen) << "</h2>\n<p>seed " << c["seed"] << ", "
      << c["cases_done"] << " of " << c["count"] << " cases" << (c["complete"].get<bool>() ? "" : " (incomplete)")
      << ", " << c["shards"] << " shard(s)</p>\n";
    if (const std::string st = shard_status(c); !st.empty()) h << "<p class='warn'><b>" << html_escape(st) << "</b></p>\n";
    const Family* fam = campaign_family(c);
    h << rt::html(campaign_table(c));
    if (const StrategyTable st = strategy_table(c); !st.rows.empty()) {
      h << "<h3>Strategies side by side</h3>\n<p class='note'>Each routine under each transform strategy: mean bits "
           "of error, misclassified rate, and the world normal's p99 error in ε of the type (model (plain): M⁻¹ "
           "computed in the type; see <code>graze list</code>).</p>\n"
        << rt::html(strategies_table(st));
      std::string sweep_name;
      const auto series = strategy_sweep(c, sweep_name);
      const auto svg = plot_svg(gen + ": mean bits of error of the f64 routines, per strategy", "mean bits of error",
                                false, series, /*logx=*/false, sweep_name);
      if (!svg.empty()) {
        h << "<div class='plot'>" << svg << "</div>\n";
        ++plots;
      }
    }
    const std::string axis = fam ? fam->grazing_axis() : std::string("|grazing parameter|");
    const auto bits = small_multiples_svg(gen + ": mean bits of error on the hit side, per variant", axis,
                                          "mean bits of error", false, grazing_panels(c["summary"], false));
    const auto mis = small_multiples_svg(gen + ": misclassified fraction, per variant (no point: none misclassified)",
                                         axis, "misclassified fraction", true, grazing_panels(c["summary"], true));
    // The cancellation of the deciding subtraction, as a histogram per
    // routine type (the same inputs for every routine of a type).
    std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> canc;
    for (const auto& r : c["summary"]["routines"]) {
      if (!r.contains("cancellation_histogram")) continue;
      const std::string type = r["type"];
      bool seen = false;
      for (const auto& s : canc) seen = seen || s.first == type;
      if (seen) continue;
      std::vector<std::pair<double, double>> pts;
      for (const auto& b : r["cancellation_histogram"]) pts.push_back({b[0].get<double>(), b[1].get<double>()});
      if (pts.size() >= 2) canc.push_back({type, pts});
    }
    const auto canc_svg = plot_svg(gen + ": cancellation of the deciding subtraction (cases per bit)", "cases",
                                   true, canc, /*logx=*/false, "bits cancelled");
    for (const auto* svg : {&bits, &mis, &canc_svg})
      if (!svg->empty()) {
        h << "<div class='plot'>" << *svg << "</div>\n";
        ++plots;
      }
    const auto top = top_findings(report, gen, 6);
    if (!top.empty()) {
      h << "<h3>Worst cases</h3>\n";
      for (const auto& f : top) {
        auto p = parse_case_json(f["case"]);
        if (!p.c) continue;
        // Every routine of the family on this case, beside the exact answer.
        const json rep = replay(*p.c, all_routines);
        h << "<p><b>" << html_escape(f["routine"]) << "</b>: " << html_escape(f["reason"])
          << (f["bits"].get<double>() > 0 ? " (" + fmt("%.1f", f["bits"]) + " bits)" : "") << " — finding "
          << html_escape(f.value("id", "")) << " — exact: " << html_escape(rep["exact"]["verdict"]);
        if (rep["exact"].contains("t"))
          h << ", t = " << html_escape(rep["exact"]["t"]["f64"]) << " (f32 " << html_escape(rep["exact"]["t"]["f32"])
            << ", f80 " << html_escape(rep["exact"]["t"]["f80"]) << ")";
        h << "</p>\n<pre>" << html_escape(to_json_line(*p.c)) << "</pre>\n<details><summary>every routine's answer"
          << "</summary><table><tr><th>routine</th><th>outcome</th><th>answer</th><th>exact t</th><th>bits</th></tr>";
        for (const auto& a : rep["routines"]) {
          std::string ans = a["answer"].is_string() ? a["answer"].get<std::string>() : dump_json(a["answer"]);
          ans += ' ';
          ans += a.value("t", a.value("t0", std::string()));
          const bool hl = a["routine"] == f["routine"];
          h << "<tr" << (hl ? " class='bad'" : "") << "><td class='l'>" << html_escape(a["routine"]) << "</td><td>"
            << html_escape(a["outcome"]) << "</td><td class='l'>" << html_escape(ans) << "</td><td class='l'>"
            << html_escape(a.value("exact_t", std::string())) << "</td><td>"
            << (a.contains("bits") ? fmt("%.2f", a["bits"]) : "") << "</td></tr>";
        }
        h << "</table></details>\n<pre>graze replay " << html_escape(case_for_shell(f["case"])) << "</pre>\n";
      }
    }
  }
  if (plots == 0) h << "<p class='note'>No plots: gnuplot was not found.</p>\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace graze
