// campaign/json_out.hpp — JSON text written directly, for the saved states a
// campaign store rewrites at every chunk (campaign/stats_serialise.cpp): building
// them as nlohmann::json values and dumping them cost as much as computing
// the chunk (a sphere campaign's commits, by perf, were 0.14 s for 20 000
// cases of 21 routines, mostly node allocations). What is written is read
// back by nlohmann::json::parse, so only the text must be valid JSON of the
// same values: numbers by std::to_chars (integers exactly, doubles shortest
// round-trip, so they parse to the same double, with a ".0" where
// to_chars gives an integer's form, so that −0 keeps its sign), strings escaped by
// nlohmann's own serializer (invalid UTF-8 replaced, as dump_json does),
// non-finite doubles as null, as nlohmann writes them.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace graze {

class JsonOut {
 public:
  JsonOut& begin_object() { return open('{'); }
  JsonOut& end_object() { return close('}'); }
  JsonOut& begin_array() { return open('['); }
  JsonOut& end_array() { return close(']'); }
  // An object's key: the next value written is its value.
  JsonOut& key(std::string_view k) {
    separate();
    literal(k);
    s_ += ':';
    after_key_ = true;
    return *this;
  }
  JsonOut& value(std::uint64_t v) { return number(v); }
  JsonOut& value(std::int64_t v) { return number(v); }
  JsonOut& value(int v) { return number(static_cast<std::int64_t>(v)); }
  JsonOut& value(double v) {
    separate();
    if (!std::isfinite(v)) {
      s_ += "null";
      return *this;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    // A double always reads back as one: "-0" would parse as the integer 0
    // and lose its sign (nlohmann writes "-0.0", "1.0" likewise).
    if (std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)).find_first_of(".e") == std::string_view::npos)
      s_ += ".0";
    return *this;
  }
  JsonOut& value(std::string_view v) {
    separate();
    literal(v);
    return *this;
  }
  JsonOut& value(const char* v) { return value(std::string_view(v)); }
  JsonOut& value(const std::string& v) { return value(std::string_view(v)); }
  JsonOut& value(const nlohmann::json& j) {
    separate();
    s_ += j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return *this;
  }
  template <class T>
  JsonOut& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }
  const std::string& str() const { return s_; }
  std::string take() { return std::move(s_); }

 private:
  std::string s_;
  std::vector<bool> first_;  // per open container: nothing written in it yet
  bool after_key_ = false;

  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) s_ += ',';
    first_.back() = false;
  }
  JsonOut& open(char c) {
    separate();
    s_ += c;
    first_.push_back(true);
    return *this;
  }
  JsonOut& close(char c) {
    s_ += c;
    first_.pop_back();
    return *this;
  }
  template <class T>
  JsonOut& number(T v) {
    separate();
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
  }
  // Printable ASCII without a quote or backslash (every key, most values)
  // as it is; anything else by nlohmann's serializer.
  void literal(std::string_view v) {
    bool plain = true;
    for (const char ch : v) plain = plain && ch >= 0x20 && ch < 0x7f && ch != '"' && ch != '\\';
    if (!plain) {
      s_ += nlohmann::json(std::string(v)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      return;
    }
    s_ += '"';
    s_.append(v);
    s_ += '"';
  }
};

}  // namespace graze
