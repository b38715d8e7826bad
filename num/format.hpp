// num/format.hpp — facts about the binary formats graze measures in:
// f32 (float), f64 (double), f80 (x87 long double), and an order-preserving
// map from values to integers, so that "how many representable values lie
// between x and y" is a subtraction.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

namespace graze::fp {

static_assert(std::numeric_limits<float>::digits == 24 && std::numeric_limits<double>::digits == 53,
              "graze needs IEEE binary32 and binary64");
static_assert(std::numeric_limits<long double>::digits == 64,
              "graze's f80 is the x87 80-bit extended format (x86-64 long double)");

template <class T> constexpr std::string_view type_name();
template <> constexpr std::string_view type_name<float>() { return "f32"; }
template <> constexpr std::string_view type_name<double>() { return "f64"; }
template <> constexpr std::string_view type_name<long double>() { return "f80"; }

// The width of the format in bits: the "full error" of a non-finite answer
// where the exact one is finite (Herbie's convention: 64 for double).
template <class T> constexpr int format_width();
template <> constexpr int format_width<float>() { return 32; }
template <> constexpr int format_width<double>() { return 64; }
template <> constexpr int format_width<long double>() { return 80; }

// ordinal(x): an integer that orders the finite values and ±infinity like
// the reals, with ordinal(+0) = ordinal(−0) = 0 and consecutive values
// differing by 1. NaN must not be passed.
inline __int128 ordinal(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  __int128 mag = u & 0x7fffffffu;
  return (u >> 31) ? -mag : mag;
}
inline __int128 ordinal(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  __int128 mag = u & 0x7fffffffffffffffull;
  return (u >> 63) ? -mag : mag;
}
// x87: 64-bit significand with an explicit integer bit, 15-bit exponent.
// mag = exponent · 2^63 + fraction is continuous across the subnormals
// (exponent 0, integer bit 0) and the normals (integer bit 1).
inline __int128 ordinal(long double x) {
  unsigned char b[16] = {};
  std::memcpy(b, &x, 10);
  std::uint64_t mant;
  std::uint16_t se;
  std::memcpy(&mant, b, 8);
  std::memcpy(&se, b + 8, 2);
  __int128 mag = (static_cast<__int128>(se & 0x7fff) << 63) | (mant & 0x7fffffffffffffffull);
  return (se >> 15) ? -mag : mag;
}

template <class T>
inline T from_ordinal(__int128 k);
template <>
inline float from_ordinal<float>(__int128 k) {
  std::uint32_t u = static_cast<std::uint32_t>(k < 0 ? -k : k) | (k < 0 ? 0x80000000u : 0u);
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
template <>
inline double from_ordinal<double>(__int128 k) {
  std::uint64_t u = static_cast<std::uint64_t>(k < 0 ? -k : k) | (k < 0 ? 0x8000000000000000ull : 0ull);
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
template <>
inline long double from_ordinal<long double>(__int128 k) {
  unsigned __int128 mag = static_cast<unsigned __int128>(k < 0 ? -k : k);
  std::uint16_t e = static_cast<std::uint16_t>(mag >> 63);
  std::uint64_t mant = static_cast<std::uint64_t>(mag & 0x7fffffffffffffffull) | (e ? 0x8000000000000000ull : 0ull);
  std::uint16_t se = e | (k < 0 ? 0x8000 : 0);
  unsigned char b[16] = {};
  std::memcpy(b, &mant, 8);
  std::memcpy(b + 8, &se, 2);
  long double x;
  std::memcpy(&x, b, sizeof x);
  return x;
}

// The number of steps between two non-NaN values of T (0 when equal).
template <class T>
inline unsigned __int128 ulp_distance(T x, T y) {
  __int128 a = ordinal(x), b = ordinal(y);
  return static_cast<unsigned __int128>(a > b ? a - b : b - a);
}

// Whether the last bit of x's significand is 0 (round-half-to-even's "even").
template <class T>
inline bool is_even_significand(T x) {
  if (x == T(0)) return true;
  if (std::isinf(x)) return true;  // beyond max: the "even" neighbour of max
  const int q = std::max(std::ilogb(x), std::numeric_limits<T>::min_exponent - 1) -
                (std::numeric_limits<T>::digits - 1);
  return std::fmod(std::scalbn(x, -q), T(2)) == T(0);
}

}  // namespace graze::fp
