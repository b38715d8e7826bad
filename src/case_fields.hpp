// src/case_fields.hpp — reading and checking the fields of a case, for the
// families' schemas (src/families/): numbers, arrays of them, the ray.
#pragma once

#include <array>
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
inline double rf(double x) { return static_cast<double>(static_cast<float>(x)); }
inline void rf3(Vec3d& v) {
  for (double& x : v) x = rf(x);
}
inline void rf_ray(Ray& r) { rf3(r.o), rf3(r.d); }
inline void add3(std::vector<double*>& v, Vec3d& x) {
  for (double& y : x) v.push_back(&y);
}

}  // namespace graze::fields
