// fuzz/harness.hpp — shared by the libFuzzer harnesses: IEEE values from raw
// bytes (FuzzedDataProvider::ConsumeFloatingPoint almost never yields
// subnormals, NaN or infinity; raw bits yield all of them), and the check
// that turns a violated property into a crash libFuzzer reports.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace graze::fuzz {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool empty() const { return n_ == 0; }
  std::uint8_t byte() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  // A double from 8 raw bytes (missing bytes are 0). With `small`, the raw
  // bits are mapped into a moderate range half of the time, so that the
  // harness also reaches geometry that is not all overflow.
  double real(bool small = true) {
    std::uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u |= static_cast<std::uint64_t>(byte()) << (8 * i);
    double d;
    std::memcpy(&d, &u, sizeof d);
    if (small && (u & 1)) {  // a value of ±[0, 16) with few low bits
      d = static_cast<double>(static_cast<std::int32_t>(u >> 32)) / (1 << 27);
    }
    return d;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// A property that must hold; a violation aborts with the message, which
// libFuzzer reports with the input that caused it.
inline void check(bool ok, const std::string& what) {
  if (ok) return;
  std::fprintf(stderr, "graze fuzz: property violated: %s\n", what.c_str());
  std::abort();
}

}  // namespace graze::fuzz
