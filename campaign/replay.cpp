// campaign/replay.cpp
#include "campaign/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "exact/oracle.hpp"
#include "src/reasons.hpp"
#include "campaign/runner.hpp"

namespace graze {

namespace {

using nlohmann::json;


std::string class_name(const Routine& r, const Outcome& o) {
  if (o.cls == Outcome::invalid) return o.outside_contract ? "outside contract" : o.over_budget ? "over budget" : "invalid";
  if (const auto reason = failure_reason(*r.family, o); !reason.empty()) return reason_label(reason);
  if (o.cls == Outcome::boundary) return "boundary";
  return "ok";
}

}  // namespace

json replay(const Case& c, const std::vector<const Routine*>& all) {
  std::vector<const Routine*> rs;
  for (const Routine* r : all)
    if (r->family == c.family) rs.push_back(r);
  CaseResult cr = evaluate_case(c, rs);
  // The header shows the exact answer in every format, whichever routines
  // were asked for.
  cr.exact64 = oracle(c, exact::kAllFormats | (c.transform ? exact::kNormal : 0u));
  json j;
  j["case"] = to_json(c);
  j["exact"] = {{"verdict", cr.exact64.verdict}, {"boundary", cr.exact64.boundary}};
  if (!cr.exact64.valid) j["exact"]["error"] = cr.exact64.error;
  if (cr.exact64.has_t)
    j["exact"]["t"] = {{"f32", hex(cr.exact64.t.f32)}, {"f64", hex(cr.exact64.t.f64)}, {"f80", hex(cr.exact64.t.f80)}};
  c.family->describe_exact(cr.exact64, j["exact"]);
  if (cr.exact64.normal.has_normal) {
    const auto& n = cr.exact64.normal.n;
    j["exact"]["normal"] = json::array({hex(n[0].f64), hex(n[1].f64), hex(n[2].f64)});
  }
  if (cr.exact64.root_count > 0 && !cr.exact64.has_t) {
    json roots = json::array();
    for (int i = 0; i < cr.exact64.root_count; ++i) roots.push_back(hex(cr.exact64.roots[i].f64));
    j["exact"]["roots"] = roots;
  }
  if (!cr.f32_computed) {
    // no f32 routine: the inputs rounded to f32 were not looked at
  } else if (!cr.f32_valid) j["exact"]["f32_inputs"] = "invalid: " + cr.f32_error;
  else if (cr.exact32.verdict != cr.exact64.verdict) j["exact"]["f32_inputs"] = "verdict " + cr.exact32.verdict;
  if (std::isfinite(cr.exact64.cancellation_bits)) j["exact"]["cancellation_bits"] = cr.exact64.cancellation_bits;
  if (!std::isnan(cr.exact64.grazing)) j["exact"]["grazing"] = cr.exact64.grazing;

  // Intermediates: exact (on the inputs as given) beside each type's value;
  // a transformed case's are not shown (they are the model object's against
  // the world ray: not the quantities any routine forms).
  json im = json::array();
  if (cr.exact64.valid && !c.transform) {
    const auto ex = c.family->exact_intermediates(c, cr.exact64);
    const auto f32 = c.family->float_intermediates(c, Scalar::f32, cr.exact64),
               f64 = c.family->float_intermediates(c, Scalar::f64, cr.exact64),
               f80 = c.family->float_intermediates(c, Scalar::f80, cr.exact64);
    auto find = [](const auto& v, const std::string& name) -> std::optional<long double> {
      for (const auto& q : v)
        if (q.name == name) return q.value;
      return std::nullopt;
    };
    auto row = [&](const std::string& name, std::optional<exact::Quantity> e) {
      json r = {{"name", name}};
      if (e) {
        r["exact"] = e->value;
        r["exact_sign"] = e->sign;
        if (std::isfinite(e->cancellation_bits)) r["cancellation_bits"] = e->cancellation_bits;
        else r["cancellation_bits"] = "inf";
      }
      if (auto x = find(f32, name)) r["f32"] = hex(static_cast<float>(*x));
      if (auto x = find(f64, name)) r["f64"] = hex(static_cast<double>(*x));
      if (auto x = find(f80, name)) r["f80"] = hex(*x);
      im.push_back(r);
    };
    for (const auto& q : ex) row(q.name, q);
    for (const auto& x : f64) {  // float-only forms (fma, geometric)
      bool known = false;
      for (const auto& q : ex) known = known || q.name == x.name;
      if (!known) row(x.name, std::nullopt);
    }
  }
  j["intermediates"] = im;

  json answers = json::array();
  for (const auto& pr : cr.per_routine) {
    const Routine& r = *pr.routine;
    json a = {{"routine", r.name}, {"outcome", class_name(r, pr.outcome)}};
    const Answer& an = pr.answer;
    if (!an.fault.empty()) {
      a["answer"] = an.fault;  // audited code that gave no answer
    } else if (!an.applicable) {
      a["answer"] = "not applicable";
    } else if (an.outside_range) {
      a["answer"] = "outside its range";  // the routine did not ask the library
    } else if (r.shape == Shape::expression) {
      a["answer"] = hex_in(r.type, an.value);
    } else if (r.shape == Shape::roots) {
      json roots = json::array();
      for (int i = 0; i < an.root_count; ++i) roots.push_back(hex_in(r.type, an.roots[i]));
      a["answer"] = roots;
    } else if (r.shape == Shape::region) {
      a["answer"] = an.on_boundary ? "boundary" : an.hit ? "inside" : "outside";
    } else if (r.shape == Shape::interval) {
      a["answer"] = !an.hit ? "miss" : an.inside ? "inside" : "hit";
      if (an.hit && !an.inside) a["t0"] = hex_in(r.type, an.t);
      if (an.hit) a["t1"] = hex_in(r.type, an.t1);
    } else {
      a["answer"] = an.hit ? "hit" : "miss";
      if (an.hit) a["t"] = hex_in(r.type, an.t);
      if (r.reports_hits) a["triangles_hit"] = an.hit_triangles;
      if (an.triangle >= 0) a["triangle"] = an.triangle;
    }
    if (an.fpenv) a["fpenv"] = fpenv_reason(an.fpenv);
    if (an.has_normal)
      a["normal"] = json::array({hex_in(r.type, an.normal[0]), hex_in(r.type, an.normal[1]), hex_in(r.type, an.normal[2])});
    if (pr.outcome.has_normal) {
      a["normal_angle"] = pr.outcome.normal_angle;
      a["normal_flipped"] = pr.outcome.normal_flipped;
    }
    if (pr.outcome.has_error) {
      a["exact_t"] = hex_in(r.type, pr.outcome.exact_t);
      a["ulps"] = pr.outcome.err.ulps;
      a["bits"] = pr.outcome.err.bits;
    }
    answers.push_back(a);
  }
  j["routines"] = answers;
  return j;
}

void print_replay(const json& r, std::ostream& out) {
  const json& c = r["case"];
  out << "case " << (c.contains("id") ? c["id"].get<std::string>() : std::string("(no id)")) << " ("
      << c["kind"].get<std::string>() << ")\n  " << dump_json(c) << "\n";
  const json& e = r["exact"];
  out << "exact: " << e["verdict"].get<std::string>();
  if (e.contains("t")) out << ", t = " << e["t"]["f64"].get<std::string>() << " (f32 " << e["t"]["f32"].get<std::string>()
                           << ", f80 " << e["t"]["f80"].get<std::string>() << ")";
  if (e.contains("t1")) out << ", t1 = " << e["t1"].get<std::string>();
  if (e.contains("roots")) out << ", roots " << dump_json(e["roots"]);
  if (e.contains("grazing")) out << ", grazing " << e["grazing"].get<double>();
  if (e.contains("triangles_at_hit")) {  // a mesh: where the hit is, and of which triangles
    out << "\n  on a" << (e["on"] == "edge" ? "n " : " ") << e["on"].get<std::string>() << " of triangle"
        << (e["triangles_at_hit"].size() == 1 ? " " : "s ") << dump_json(e["triangles_at_hit"]);
    if (e["border"] == true) out << ", on the mesh's open border";
    if (e["crossing"] == false) out << ", where the ray grazes the surface without crossing it";
  }
  if (e.contains("normal"))
    out << ", normal (" << e["normal"][0].get<std::string>() << ", " << e["normal"][1].get<std::string>() << ", "
        << e["normal"][2].get<std::string>() << ")";
  if (e.contains("error")) out << " — " << e["error"].get<std::string>();
  if (e.contains("f32_inputs")) out << "\n  (rounded to f32, the inputs give: " << e["f32_inputs"].get<std::string>() << ")";
  out << "\n";
  if (!r["intermediates"].empty()) {
    char line[512];
    std::snprintf(line, sizeof line, "\n%-26s %24s %7s  %-17s %-24s %s\n", "quantity", "exact", "cancel", "f32", "f64",
                  "f80");
    out << line;
    for (const auto& q : r["intermediates"]) {
      std::string ex = q.contains("exact") ? (std::ostringstream() << q["exact"].get<double>()).str() : "";
      std::string cb = !q.contains("cancellation_bits") ? ""
                       : q["cancellation_bits"].is_string() ? "inf"
                                                            : (std::ostringstream() << std::fixed << std::setprecision(1)
                                                                                    << q["cancellation_bits"].get<double>())
                                                                  .str();
      std::snprintf(line, sizeof line, "%-26s %24s %7s  %-17s %-24s %s\n", q["name"].get<std::string>().c_str(),
                    ex.c_str(), cb.c_str(), q.value("f32", "").c_str(), q.value("f64", "").c_str(),
                    q.value("f80", "").c_str());
      out << line;
    }
  }
  out << "\n";
  char line[512];
  int width = 34;  // the routine column fits the longest name (plugin names run long)
  for (const auto& a : r["routines"]) width = std::max(width, static_cast<int>(a["routine"].get<std::string>().size()));
  width = std::min(width, 200);
  int owidth = 11;  // the outcome column fits the longest ("outside contract")
  for (const auto& a : r["routines"]) owidth = std::max(owidth, static_cast<int>(a["outcome"].get<std::string>().size()));
  bool normals = false;
  for (const auto& a : r["routines"]) normals = normals || a.contains("normal_angle");
  std::snprintf(line, sizeof line, "%-*s %-*s %-26s %-26s %8s%s\n", width, "routine", owidth, "outcome", "answer", "exact t", "bits",
                normals ? "  normal error (rad)" : "");
  out << line;
  for (const auto& a : r["routines"]) {
    std::string ans = a["answer"].is_string() ? a["answer"].get<std::string>() : dump_json(a["answer"]);
    if (a.contains("t")) ans.append(" ").append(a["t"].get<std::string>());
    if (a.contains("t0")) ans.append(" ").append(a["t0"].get<std::string>());
    if (a.contains("t1") && a["answer"] == "inside") ans.append(" ").append(a["t1"].get<std::string>());
    std::string bits = a.contains("bits") ? (std::ostringstream() << std::fixed << std::setprecision(2) << a["bits"].get<double>()).str() : "";
    std::string normal;
    if (a.contains("normal_angle")) {
      normal = (std::ostringstream() << "  " << std::setprecision(3) << a["normal_angle"].get<double>()).str();
      if (a["normal_flipped"].get<bool>()) normal.append(" flipped");
    }
    std::snprintf(line, sizeof line, "%-*s %-*s %-26s %-26s %8s%s\n", width, a["routine"].get<std::string>().c_str(),
                  owidth, a["outcome"].get<std::string>().c_str(), ans.c_str(), a.value("exact_t", "").c_str(), bits.c_str(),
                  normal.c_str());
    out << line;
  }
}

}  // namespace graze
