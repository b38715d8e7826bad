// src/case_fields.hpp — reading and checking the fields of a case, for the
// families' schemas (src/families/): numbers, arrays of them, the ray.
#pragma once

#include <array>
#include <tuple>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/case.hpp"

namespace graze::fields {

const nlohmann::json& member(const nlohmann::json& obj, const char* key, const std::string& path = "");
// A JSON number (the nearest double) or a hex-float string (exactly a double).
double number(const nlohmann::json& v, const std::string& path);

template <std::size_t N>
std::array<double, N> numbers(const nlohmann::json& v, const std::string& path) {
  if (!v.is_array()) throw FieldError(path, "expected an array of " + std::to_string(N) + " numbers");
  if (v.size() != N)
    throw FieldError(path, "expected " + std::to_string(N) + " numbers, got " + std::to_string(v.size()));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = number(v[i], path + "[" + std::to_string(i) + "]");
  return out;
}

template <std::size_t N>
std::vector<std::array<double, N>> number_rows(const nlohmann::json& v, const std::string& path) {
  if (!v.is_array()) throw FieldError(path, "expected an array");
  std::vector<std::array<double, N>> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(numbers<N>(v[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

Ray read_ray(const nlohmann::json& obj);
nlohmann::json write_ray(const Ray& r);
nlohmann::json hex3(const Vec3d& v);
template <std::size_t N> nlohmann::json hex_array(const std::array<double, N>& a) {
  nlohmann::json j = nlohmann::json::array();
  for (double x : a) j.push_back(hex(x));
  return j;
}

inline bool finite3(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
// "field \"ray.d\": the direction is zero", or empty.
std::string check_ray(const Ray& r);

// Rounding to float and back.
inline double rounded_to_f32(double x) { return static_cast<double>(static_cast<float>(x)); }
inline void round_to_f32(Vec3d& v) {
  for (double& x : v) x = rounded_to_f32(x);
}
inline void round_ray_to_f32(Ray& r) { round_to_f32(r.o), round_to_f32(r.d); }
inline void add3(std::vector<double*>& v, Vec3d& x) {
  for (double& y : x) v.push_back(&y);
}

}  // namespace graze::fields

// ---------------------------------------------------------------- a family's fields, declared once
//
// A family lists its case's fields once, as a visit:
//
//   struct SphereFields {
//     template <class V, class C> static void visit(V& v, C& s) {  // C: SphereCase or const SphereCase
//       v.ray(s.ray);
//       v.point("center", s.center);
//       v.number("radius", s.radius, fields::Rule::positive);
//     }
//     // also: v.numbers(k, array), v.rows(k, rows, Search), and
//     // v.indices(k, rows, bound) for rows of indices into another field
//   };
//   class SphereFamily final : public FieldFamily<SphereCase, SphereFields, RayFamily> { ... };
//
// and FieldFamily (below) derives from it read (each field named in its
// error), write (every number a hex float), validate (the ray's check,
// finiteness, each field's rule), rounded_to_float, numbers (what a search
// mutation may change) and geometry (what a 2^k scaling multiplies). A rule
// across fields goes in the fields struct's `static std::string checks(const
// C&)`, run when every field is valid.
namespace graze::fields {

enum class Rule { any, positive };
// Search: whether a search mutation may move a field (a polygon's vertices
// may not: moved one at a time they leave the plane); scaling moves it.
enum class Search { mutable_, fixed };

struct Reader {
  const nlohmann::json& obj;
  void ray(Ray& r) { r = read_ray(obj); }
  void point(const char* k, Vec3d& x, Search = Search::mutable_) { x = fields::numbers<3>(member(obj, k), k); }
  void number(const char* k, double& x, Rule = Rule::any) { x = fields::number(member(obj, k), k); }
  template <std::size_t N> void numbers(const char* k, std::array<double, N>& a) {
    a = fields::numbers<N>(member(obj, k), k);
  }
  template <class Rows> void rows(const char* k, Rows& v, Search = Search::mutable_) {
    v = number_rows<std::tuple_size_v<typename Rows::value_type>>(member(obj, k), k);
  }
  // Rows of N indices into another field's rows (a mesh's triangles).
  template <class Rows> void indices(const char* k, Rows& v, std::size_t) {
    constexpr std::size_t N = std::tuple_size_v<typename Rows::value_type>;
    const nlohmann::json& t = member(obj, k);
    const std::string row_form = N == 3 ? "[i,j,k]" : "rows of " + std::to_string(N) + " indices";
    if (!t.is_array()) throw FieldError(k, "expected an array of " + row_form);
    std::vector<std::array<long long, N>> out;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string p = std::string(k) + "[" + std::to_string(i) + "]";
      if (!t[i].is_array() || t[i].size() != N)
        throw FieldError(p, std::string("expected ") + (N == 3 ? "three" : std::to_string(N).c_str()) + " vertex indices");
      std::array<long long, N> row{};
      for (std::size_t j = 0; j < N; ++j) {
        if (!t[i][j].is_number_integer()) throw FieldError(p, "vertex indices must be integers");
        row[j] = t[i][j].get<long long>();
      }
      out.push_back(row);
    }
    v = std::move(out);
  }
};

struct Writer {
  nlohmann::json& j;
  void ray(const Ray& r) { j["ray"] = write_ray(r); }
  void point(const char* k, const Vec3d& x, Search = Search::mutable_) { j[k] = hex3(x); }
  void number(const char* k, double x, Rule = Rule::any) { j[k] = hex(x); }
  template <std::size_t N> void numbers(const char* k, const std::array<double, N>& a) { j[k] = hex_array(a); }
  template <class Rows> void rows(const char* k, const Rows& v, Search = Search::mutable_) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(hex_array(x));
    j[k] = a;
  }
  template <class Rows> void indices(const char* k, const Rows& v, std::size_t) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : v) a.push_back(x);
    j[k] = a;
  }
};

// The first problem, as "field \"radius\": must be > 0", or empty.
struct Checker {
  std::string error;
  static std::string not_finite(const char* k) { return std::string("field \"") + k + "\": not finite (NaN or infinity)"; }
  void fail(std::string e) {
    if (error.empty()) error = std::move(e);
  }
  void ray(const Ray& r) {
    if (auto e = check_ray(r); !e.empty()) fail(e);
  }
  void point(const char* k, const Vec3d& x, Search = Search::mutable_) {
    if (!finite3(x)) fail(not_finite(k));
  }
  void number(const char* k, double x, Rule rule = Rule::any) {
    if (!std::isfinite(x)) fail(not_finite(k));
    else if (rule == Rule::positive && !(x > 0)) fail(std::string("field \"") + k + "\": must be > 0");
  }
  template <std::size_t N> void numbers(const char* k, const std::array<double, N>& a) {
    for (double x : a)
      if (!std::isfinite(x)) return fail(not_finite(k));
  }
  template <class Rows> void rows(const char* k, const Rows& v, Search = Search::mutable_) {
    for (const auto& row : v) numbers(k, row);
  }
  template <class Rows> void indices(const char* k, const Rows& v, std::size_t bound) {
    for (const auto& row : v)
      for (long long i : row)
        if (i < 0 || i >= static_cast<long long>(bound))
          return fail(std::string("field \"") + k + "\": vertex index " + std::to_string(i) + " out of range");
  }
};

// Every number rounded to float (to nearest) and back.
struct Rounder {
  void ray(Ray& r) { round_ray_to_f32(r); }
  void point(const char*, Vec3d& x, Search = Search::mutable_) { round_to_f32(x); }
  void number(const char*, double& x, Rule = Rule::any) { x = rounded_to_f32(x); }
  template <std::size_t N> void numbers(const char*, std::array<double, N>& a) {
    for (double& x : a) x = rounded_to_f32(x);
  }
  template <class Rows> void rows(const char*, Rows& v, Search = Search::mutable_) {
    for (auto& row : v)
      for (double& x : row) x = rounded_to_f32(x);
  }
  template <class Rows> void indices(const char*, Rows&, std::size_t) {}  // integers
};

// The numbers a search may mutate (all_fields false) or a scaling move
// multiplies (all_fields true: the fixed ones too).
struct Pointers {
  bool all_fields = false;
  std::vector<double*> v;
  void ray(Ray& r) { add3(v, r.o), add3(v, r.d); }
  void point(const char*, Vec3d& x, Search s = Search::mutable_) {
    if (all_fields || s == Search::mutable_) add3(v, x);
  }
  void number(const char*, double& x, Rule = Rule::any) { v.push_back(&x); }
  template <std::size_t N> void numbers(const char*, std::array<double, N>& a) {
    for (double& x : a) v.push_back(&x);
  }
  template <class Rows> void rows(const char*, Rows& rs, Search s = Search::mutable_) {
    if (all_fields || s == Search::mutable_)
      for (auto& row : rs)
        for (double& x : row) v.push_back(&x);
  }
  template <class Rows> void indices(const char*, Rows&, std::size_t) {}  // not numbers
};

}  // namespace graze::fields

namespace graze {

// The schema half of a Family (Base: Family or RayFamily), derived from
// F::visit (above); F::checks, if F has it, adds the rules across fields.
template <class C, class F, class Base = Family>
class FieldFamily : public Base {
 public:
  std::any read(const nlohmann::json& obj) const override {
    C c{};
    fields::Reader r{obj};
    F::visit(r, c);
    return c;
  }
  void write(const Case& c, nlohmann::json& j) const override {
    fields::Writer w{j};
    F::visit(w, c.as<C>());
  }
  std::string validate(const Case& c) const override {
    fields::Checker k;
    F::visit(k, c.as<C>());
    if constexpr (requires(const C& x) { F::checks(x); })
      if (k.error.empty()) return F::checks(c.as<C>());
    return k.error;
  }
  Case rounded_to_float(const Case& c) const override {
    Case r = c;
    fields::Rounder w;
    F::visit(w, r.as<C>());
    return r;
  }
  std::vector<double*> numbers(Case& c) const override {
    fields::Pointers p;
    F::visit(p, c.as<C>());
    return std::move(p.v);
  }
  std::vector<double*> geometry(Case& c) const override {
    fields::Pointers p{true, {}};
    F::visit(p, c.as<C>());
    return std::move(p.v);
  }
};

}  // namespace graze
