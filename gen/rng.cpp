#include "gen/rng.hpp"

#include <cmath>
#include <cstring>

namespace graze::gen {

namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t x = seed ^ 0x6772617a65ull;  // "graze"
  std::uint64_t mix = splitmix(x) ^ (index * 0xd1342543de82ef95ull);
  for (auto& s : s_) s = splitmix(mix);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform01() { return static_cast<double>(next() >> 11) * 0x1p-53; }
double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
std::uint64_t Rng::below(std::uint64_t n) {
  return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next()) * n) >> 64);
}
long Rng::range(long lo, long hi) { return lo + static_cast<long>(below(static_cast<std::uint64_t>(hi - lo + 1))); }

std::array<double, 3> Rng::in_ball3() {
  for (;;) {
    std::array<double, 3> v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    double n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (n2 <= 1.0) return v;
  }
}

std::array<double, 3> Rng::unit3() {
  for (;;) {
    auto v = in_ball3();
    double n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (n2 < 0x1p-20) continue;
    double n = std::sqrt(n2);
    return {v[0] / n, v[1] / n, v[2] / n};
  }
}

std::array<double, 2> Rng::unit2() {
  for (;;) {
    double x = uniform(-1, 1), y = uniform(-1, 1);
    double n2 = x * x + y * y;
    if (n2 > 1.0 || n2 < 0x1p-20) continue;
    double n = std::sqrt(n2);
    return {x / n, y / n};
  }
}

double Rng::finite_bits() {
  for (;;) {
    std::uint64_t u = next();
    double d;
    std::memcpy(&d, &u, sizeof d);
    if (std::isfinite(d)) return d;
  }
}

float Rng::finite_bits32() {
  for (;;) {
    const std::uint32_t u = static_cast<std::uint32_t>(next() >> 32);
    float f;
    std::memcpy(&f, &u, sizeof f);
    if (std::isfinite(f)) return f;
  }
}

}  // namespace graze::gen
