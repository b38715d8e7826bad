// src/case.cpp — reading and writing cases (JSON Lines).
#include "src/case.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "exact/oracle.hpp"

namespace graze {

using nlohmann::json;

std::string_view to_string(Kind k) {
  switch (k) {
    case Kind::quadratic: return "quadratic";
    case Kind::sphere: return "sphere";
    case Kind::quadric: return "quadric";
    case Kind::polygon: return "polygon";
    case Kind::polyhedron: return "polyhedron";
    case Kind::mesh: return "mesh";
  }
  return "?";
}

std::optional<Kind> kind_from_string(std::string_view s) {
  for (Kind k : {Kind::quadratic, Kind::sphere, Kind::quadric, Kind::polygon, Kind::polyhedron, Kind::mesh})
    if (to_string(k) == s) return k;
  return std::nullopt;
}

namespace {

// A problem with one field of a line; the path names it ("ray.d[2]").
struct FieldError : std::runtime_error {
  FieldError(const std::string& path, const std::string& what)
      : std::runtime_error("field \"" + path + "\": " + what) {}
};

const json& member(const json& obj, const char* key, const std::string& path) {
  auto it = obj.find(key);
  if (it == obj.end()) throw FieldError(path.empty() ? key : path + "." + key, "missing");
  return *it;
}

double number(const json& v, const std::string& path) {
  if (v.is_number_integer() && !v.is_number_unsigned()) return static_cast<double>(v.get<long long>());
  if (v.is_number_unsigned()) return static_cast<double>(v.get<unsigned long long>());
  if (v.is_number_float()) return v.get<double>();
  if (v.is_string()) {
    auto p = exact::parse_hex_double(v.get<std::string>());
    if (!p.ok) throw FieldError(path, p.error + " (got \"" + v.get<std::string>() + "\")");
    return p.value;
  }
  throw FieldError(path, "expected a number or a hex-float string, got " + std::string(v.type_name()));
}

template <std::size_t N>
std::array<double, N> numbers(const json& v, const std::string& path) {
  if (!v.is_array()) throw FieldError(path, "expected an array of " + std::to_string(N) + " numbers");
  if (v.size() != N)
    throw FieldError(path, "expected " + std::to_string(N) + " numbers, got " + std::to_string(v.size()));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = number(v[i], path + "[" + std::to_string(i) + "]");
  return out;
}

template <std::size_t N>
std::vector<std::array<double, N>> number_rows(const json& v, const std::string& path) {
  if (!v.is_array()) throw FieldError(path, "expected an array");
  std::vector<std::array<double, N>> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(numbers<N>(v[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

Ray read_ray(const json& obj) {
  const json& r = member(obj, "ray", "");
  if (!r.is_object()) throw FieldError("ray", "expected an object {\"o\":[x,y,z],\"d\":[x,y,z]}");
  return Ray{numbers<3>(member(r, "o", "ray"), "ray.o"), numbers<3>(member(r, "d", "ray"), "ray.d")};
}

Case read_case(const json& obj) {
  Case c;
  const json& k = member(obj, "kind", "");
  if (!k.is_string()) throw FieldError("kind", "expected a string");
  auto kind = kind_from_string(k.get<std::string>());
  if (!kind)
    throw FieldError("kind", "unknown kind \"" + k.get<std::string>() +
                                 "\" (expected sphere, quadric, quadratic, polygon, polyhedron or mesh)");
  c.kind = *kind;
  switch (c.kind) {
    case Kind::quadratic:
      c.quadratic = numbers<3>(member(obj, "coef", ""), "coef");
      break;
    case Kind::sphere:
      c.ray = read_ray(obj);
      c.center = numbers<3>(member(obj, "center", ""), "center");
      c.radius = number(member(obj, "radius", ""), "radius");
      break;
    case Kind::quadric:
      c.ray = read_ray(obj);
      c.quadric = numbers<10>(member(obj, "coef", ""), "coef");
      break;
    case Kind::polygon:
      c.ray = read_ray(obj);
      c.vertices = number_rows<3>(member(obj, "vertices", ""), "vertices");
      break;
    case Kind::polyhedron:
      c.ray = read_ray(obj);
      c.halfspaces = number_rows<4>(member(obj, "halfspaces", ""), "halfspaces");
      break;
    case Kind::mesh: {
      c.ray = read_ray(obj);
      c.vertices = number_rows<3>(member(obj, "vertices", ""), "vertices");
      const json& t = member(obj, "triangles", "");
      if (!t.is_array()) throw FieldError("triangles", "expected an array of [i,j,k]");
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::string p = "triangles[" + std::to_string(i) + "]";
        if (!t[i].is_array() || t[i].size() != 3) throw FieldError(p, "expected three vertex indices");
        std::array<long long, 3> tri{};
        for (int j = 0; j < 3; ++j) {
          if (!t[i][j].is_number_integer()) throw FieldError(p, "vertex indices must be integers");
          tri[j] = t[i][j].get<long long>();
        }
        c.triangles.push_back(tri);
      }
      break;
    }
  }
  if (auto g = obj.find("grazing"); g != obj.end() && !g->is_null()) c.grazing = number(*g, "grazing");
  if (auto s = obj.find("sweep"); s != obj.end() && s->is_object()) {
    if (auto n = s->find("name"); n != s->end() && n->is_string()) c.sweep_name = n->get<std::string>();
    if (auto v = s->find("value"); v != s->end() && !v->is_null()) c.sweep = number(*v, "sweep.value");
  }
  return c;
}

bool finite3(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

std::string check_ray(const Ray& r) {
  if (!finite3(r.o)) return "field \"ray.o\": not finite (NaN or infinity)";
  if (!finite3(r.d)) return "field \"ray.d\": not finite (NaN or infinity)";
  if (r.d[0] == 0 && r.d[1] == 0 && r.d[2] == 0) return "field \"ray.d\": the direction is zero";
  return {};
}

}  // namespace

std::string validate(const Case& c) {
  if (c.kind != Kind::quadratic)
    if (auto e = check_ray(c.ray); !e.empty()) return e;
  switch (c.kind) {
    case Kind::quadratic:
      for (double v : c.quadratic)
        if (!std::isfinite(v)) return "field \"coef\": not finite (NaN or infinity)";
      return {};
    case Kind::sphere:
      if (!finite3(c.center)) return "field \"center\": not finite (NaN or infinity)";
      if (!std::isfinite(c.radius)) return "field \"radius\": not finite (NaN or infinity)";
      if (!(c.radius > 0)) return "field \"radius\": must be > 0";
      return {};
    case Kind::quadric: {
      bool all_zero = true;
      for (double v : c.quadric) {
        if (!std::isfinite(v)) return "field \"coef\": not finite (NaN or infinity)";
        all_zero = all_zero && v == 0;
      }
      if (all_zero) return "field \"coef\": every coefficient is zero (not a surface)";
      return {};
    }
    case Kind::polygon:
      if (c.vertices.size() < 3) return "field \"vertices\": a polygon needs at least 3 vertices";
      for (const auto& v : c.vertices)
        if (!finite3(v)) return "field \"vertices\": not finite (NaN or infinity)";
      return {};
    case Kind::mesh:
      for (const auto& v : c.vertices)
        if (!finite3(v)) return "field \"vertices\": not finite (NaN or infinity)";
      if (c.triangles.empty()) return "field \"triangles\": a mesh needs at least one triangle";
      for (const auto& t : c.triangles)
        for (long long i : t)
          if (i < 0 || i >= static_cast<long long>(c.vertices.size()))
            return "field \"triangles\": vertex index " + std::to_string(i) + " out of range";
      return {};
    case Kind::polyhedron:
      if (c.halfspaces.empty()) return "field \"halfspaces\": a polyhedron needs at least one halfspace";
      for (const auto& h : c.halfspaces) {
        for (double v : h)
          if (!std::isfinite(v)) return "field \"halfspaces\": not finite (NaN or infinity)";
        if (h[0] == 0 && h[1] == 0 && h[2] == 0) return "field \"halfspaces\": a halfspace has a zero normal";
      }
      return {};
  }
  return {};
}

ParsedLine parse_case_line(std::string_view line, long line_number) {
  ParsedLine out;
  const std::string where = "line " + std::to_string(line_number) + ": ";
  if (line.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    out.blank = true;
    return out;
  }
  json obj;
  try {
    obj = json::parse(line);
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
    if (auto p = msg.find("column"); p != std::string::npos) msg = msg.substr(p);
    out.error = where + "invalid JSON: " + msg;
    return out;
  } catch (const json::exception& e) {
    // out_of_range.406: "number overflow parsing '1e400'"
    std::string msg = e.what();
    if (auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
    out.error = where + msg + " (beyond the range of double)";
    return out;
  }
  if (!obj.is_object()) {
    out.error = where + "expected a JSON object, got " + std::string(obj.type_name());
    return out;
  }
  if (auto it = obj.find("id"); it != obj.end()) {
    if (it->is_string()) out.id = it->get<std::string>();
    else out.id = it->dump();
  }
  try {
    Case c = read_case(obj);
    c.id = out.id;
    if (std::string e = validate(c); !e.empty()) {
      out.error = where + e;
      return out;
    }
    out.c = std::move(c);
  } catch (const FieldError& e) {
    out.error = where + e.what();
  } catch (const json::exception& e) {
    out.error = where + e.what();
  }
  return out;
}

namespace {
json hex3(const Vec3d& v) { return json::array({hex(v[0]), hex(v[1]), hex(v[2])}); }
}  // namespace

json to_json(const Case& c) {
  json j;
  if (!c.id.empty()) j["id"] = c.id;
  j["kind"] = std::string(to_string(c.kind));
  if (c.kind != Kind::quadratic) j["ray"] = {{"o", hex3(c.ray.o)}, {"d", hex3(c.ray.d)}};
  switch (c.kind) {
    case Kind::quadratic:
      j["coef"] = json::array({hex(c.quadratic[0]), hex(c.quadratic[1]), hex(c.quadratic[2])});
      break;
    case Kind::sphere:
      j["center"] = hex3(c.center);
      j["radius"] = hex(c.radius);
      break;
    case Kind::quadric: {
      json a = json::array();
      for (double v : c.quadric) a.push_back(hex(v));
      j["coef"] = a;
      break;
    }
    case Kind::polygon:
    case Kind::mesh: {
      json vs = json::array();
      for (const auto& v : c.vertices) vs.push_back(hex3(v));
      j["vertices"] = vs;
      if (c.kind == Kind::mesh) j["triangles"] = c.triangles;
      break;
    }
    case Kind::polyhedron: {
      json hs = json::array();
      for (const auto& h : c.halfspaces) hs.push_back(json::array({hex(h[0]), hex(h[1]), hex(h[2]), hex(h[3])}));
      j["halfspaces"] = hs;
      break;
    }
  }
  if (!std::isnan(c.grazing)) j["grazing"] = c.grazing;
  if (!c.sweep_name.empty()) j["sweep"] = {{"name", c.sweep_name}, {"value", c.sweep}};
  return j;
}

std::string to_json_line(const Case& c) { return to_json(c).dump(); }

namespace {
double rf(double x) { return static_cast<double>(static_cast<float>(x)); }
void rf3(Vec3d& v) {
  for (double& x : v) x = rf(x);
}
}  // namespace

Case rounded_to_float(const Case& c) {
  Case r = c;
  rf3(r.ray.o);
  rf3(r.ray.d);
  rf3(r.center);
  r.radius = rf(r.radius);
  for (double& x : r.quadric) x = rf(x);
  for (double& x : r.quadratic) x = rf(x);
  for (auto& v : r.vertices) rf3(v);
  for (auto& h : r.halfspaces)
    for (double& x : h) x = rf(x);
  return r;
}

}  // namespace graze
