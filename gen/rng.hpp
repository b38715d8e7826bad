// gen/rng.hpp — a seeded generator whose output is the same on every
// machine: xoshiro256** seeded by SplitMix64, and distributions built only
// from IEEE-exact operations (+ − × ÷ √, ldexp), never the standard library's
// distributions, whose output differs between implementations, nor
// transcendental functions, whose last bit differs between libms.
#pragma once

#include <array>
#include <cstdint>

namespace graze::gen {

class Rng {
 public:
  // The stream for case `index` of a run with `seed`: independent of every
  // other case, so a case can be regenerated alone and runs can be sharded.
  Rng(std::uint64_t seed, std::uint64_t index);

  std::uint64_t next();
  double uniform01();                       // [0, 1), multiples of 2^-53
  double uniform(double lo, double hi);     // [lo, hi)
  std::uint64_t below(std::uint64_t n);     // [0, n)
  long range(long lo, long hi);             // [lo, hi], inclusive
  bool coin() { return (next() >> 63) != 0; }
  double sign() { return coin() ? 1.0 : -1.0; }
  std::array<double, 3> unit3();            // uniform on the sphere (rejection)
  std::array<double, 3> in_ball3();         // uniform in the unit ball
  std::array<double, 2> unit2();
  double finite_bits();                     // uniform over finite double bit patterns
  float finite_bits32();                    // uniform over finite float bit patterns

 private:
  std::uint64_t s_[4];
};

}  // namespace graze::gen
