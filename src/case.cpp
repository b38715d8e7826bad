// src/case.cpp — the case line format around the families' own fields.
#include "src/case.hpp"

#include <cmath>
#include <stdexcept>

#include "exact/oracle.hpp"
#include "src/case_fields.hpp"

namespace graze {

using nlohmann::json;

namespace fields {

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

Ray read_ray(const json& obj) {
  const json& r = member(obj, "ray", "");
  if (!r.is_object()) throw FieldError("ray", "expected an object {\"o\":[x,y,z],\"d\":[x,y,z]}");
  return Ray{numbers<3>(member(r, "o", "ray"), "ray.o"), numbers<3>(member(r, "d", "ray"), "ray.d")};
}

json hex3(const Vec3d& v) { return json::array({hex(v[0]), hex(v[1]), hex(v[2])}); }
json write_ray(const Ray& r) { return {{"o", hex3(r.o)}, {"d", hex3(r.d)}}; }

std::string check_ray(const Ray& r) {
  if (!finite3(r.o)) return "field \"ray.o\": not finite (NaN or infinity)";
  if (!finite3(r.d)) return "field \"ray.d\": not finite (NaN or infinity)";
  if (r.d[0] == 0 && r.d[1] == 0 && r.d[2] == 0) return "field \"ray.d\": the direction is zero";
  return {};
}

}  // namespace fields

namespace {

Case read_case(const json& obj) {
  const json& k = fields::member(obj, "kind", "");
  if (!k.is_string()) throw FieldError("kind", "expected a string");
  const Family* f = find_family(k.get<std::string>());
  if (!f) throw FieldError("kind", "unknown kind \"" + k.get<std::string>() + "\" (expected " + family_names() + ")");
  Case c;
  c.family = f;
  c.data = f->read(obj);
  if (auto t = obj.find("transform"); t != obj.end() && !t->is_null()) {
    if (!f->transformable())
      throw FieldError("transform", "a " + std::string(f->name()) + " case takes no transform (only the ray families do)");
    const auto m = fields::numbers<12>(*t, "transform");
    exact::Affine a;
    for (int i = 0; i < 12; ++i) a.m[i] = m[i];
    c.transform = a;
  }
  if (auto g = obj.find("grazing"); g != obj.end() && !g->is_null()) c.grazing = fields::number(*g, "grazing");
  if (auto s = obj.find("sweep"); s != obj.end() && s->is_object()) {
    if (auto n = s->find("name"); n != s->end() && n->is_string()) c.sweep_name = n->get<std::string>();
    if (auto v = s->find("value"); v != s->end() && !v->is_null()) c.sweep = fields::number(*v, "sweep.value");
  }
  return c;
}

}  // namespace

std::string validate(const Case& c) {
  if (!c.family) return "field \"kind\": missing";
  if (c.transform) {
    for (int i = 0; i < 12; ++i)
      if (!std::isfinite(c.transform->m[i]))
        return "field \"transform[" + std::to_string(i) + "]\": not finite (NaN or infinity)";
    if (exact::determinant_sign(*c.transform) == 0) return "field \"transform\": singular (det A = 0 exactly)";
  }
  return c.family->validate(c);
}

std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (b[i + k] & 0xc0) == 0x80;
    if (ok && len > 1) {  // no overlong forms, surrogates or code points beyond U+10FFFF
      std::uint32_t cp = c & (0x7f >> len);
      for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (b[i + k] & 0x3f);
      static const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
      ok = cp >= least[len] && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
    }
    if (ok) {
      out.append(s.substr(i, len));
      i += len;
    } else {
      out.append("\xEF\xBF\xBD");
      ++i;
    }
  }
  return out;
}

std::string dump_json(const json& j, int indent) { return j.dump(indent, ' ', false, json::error_handler_t::replace); }

ParsedLine parse_case_json(const json& obj) {
  ParsedLine out;
  if (!obj.is_object()) {
    out.error = "expected a JSON object, got " + std::string(obj.type_name());
    return out;
  }
  if (auto it = obj.find("id"); it != obj.end()) {
    if (it->is_string()) {
      out.id = valid_utf8(it->get<std::string>());
    } else if (it->is_number()) {
      out.id = it->dump();
    } else {  // never dumped: an id nested 10^5 deep would overflow the stack
      out.error = "field \"id\": expected a string or a number, got " + std::string(it->type_name());
      return out;
    }
  }
  try {
    Case c = read_case(obj);
    c.id = out.id;
    if (std::string e = validate(c); !e.empty()) {
      out.error = e;
      return out;
    }
    out.c = std::move(c);
  } catch (const FieldError& e) {
    out.error = valid_utf8(e.what());
  } catch (const json::exception& e) {
    out.error = valid_utf8(e.what());
  }
  return out;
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
    out.error = where + "invalid JSON: " + valid_utf8(msg);
    return out;
  } catch (const json::exception& e) {
    // out_of_range.406: "number overflow parsing '1e400'"
    std::string msg = e.what();
    if (auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
    out.error = where + valid_utf8(msg) + " (beyond the range of double)";
    // The line is not JSON, but its id is worth echoing: the first
    // "id":"..." with a plain string, if there is one.
    for (std::size_t at = line.find("\"id\""); at != std::string_view::npos; at = line.find("\"id\"", at + 1)) {
      std::size_t k = at + 4;
      auto skip = [&] {
        while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
      };
      skip();
      if (k >= line.size() || line[k] != ':') continue;
      ++k;
      skip();
      if (k >= line.size() || line[k] != '"') continue;
      const std::size_t end = line.find_first_of("\"\\", k + 1);
      if (end == std::string_view::npos || line[end] != '"' || end - k - 1 > 200) continue;
      out.id = valid_utf8(line.substr(k + 1, end - k - 1));
      break;
    }
    return out;
  }
  out = parse_case_json(obj);
  if (!out.error.empty()) out.error = where + out.error;
  return out;
}

json to_json(const Case& c) {
  json j;
  if (!c.id.empty()) j["id"] = c.id;
  j["kind"] = std::string(c.family->name());
  c.family->write(c, j);
  if (c.transform) {
    json m = json::array();
    for (double x : c.transform->m) m.push_back(hex(x));
    j["transform"] = m;
  }
  if (!std::isnan(c.grazing)) j["grazing"] = c.grazing;
  if (!c.sweep_name.empty()) j["sweep"] = {{"name", c.sweep_name}, {"value", c.sweep}};
  return j;
}

std::string to_json_line(const Case& c) { return dump_json(to_json(c)); }

Case rounded_to_float(const Case& c) {
  Case r = c.family->rounded_to_float(c);
  if (r.transform)
    for (double& x : r.transform->m) x = static_cast<double>(static_cast<float>(x));
  return r;
}

std::string shell_quote(std::string_view s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace graze
