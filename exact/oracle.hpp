// exact/oracle.hpp — the exact oracle's interface: plain structs of doubles.
//
// Every double is a dyadic rational, so each answer here is a theorem about
// the given doubles, not a higher-precision guess. Verdicts come from exact
// signs (GMP rationals, CGAL's Root_of_2 for square roots); rounded values are
// correctly rounded to nearest, ties to even, in each requested format,
// decided by exact comparison with the midpoints of neighbouring values.
// No CGAL or GMP type crosses this header.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace graze::exact {

// Which exact method answers. Both are exact and must agree on every case
// (tests/exact/test_methods.cpp checks it):
//  - fast: integers on doubles scaled to a common power of two (GMP mpz, no
//    gcds), verdicts from exact signs (Vieta: the signs of a, b, c give the
//    roots' signs), and rounding settled by a proven MPFR enclosure, falling
//    back to exact comparison where the enclosure straddles a midpoint;
//  - reference: GMP rationals throughout, roots as CGAL Root_of_2, signs and
//    every rounding decision by exact comparison.
enum class Method { fast, reference };

// How often the fast method's rounding filter decided alone, and how often
// it fell back to exact comparison (process-wide counters).
struct FilterStats {
  unsigned long long filtered = 0, exact = 0;
};
FilterStats filter_stats();

// Which formats to round results to (a bit mask).
enum Format : unsigned { kF32 = 1u, kF64 = 2u, kF80 = 4u, kAllFormats = 7u };

// One exact real value, correctly rounded to each requested format; the
// formats not requested hold NaN. Beyond a format's range: ±infinity.
struct Rounded {
  float f32 = std::numeric_limits<float>::quiet_NaN();
  double f64 = std::numeric_limits<double>::quiet_NaN();
  long double f80 = std::numeric_limits<long double>::quiet_NaN();
  template <class T> T get() const;
};
template <> inline float Rounded::get<float>() const { return f32; }
template <> inline double Rounded::get<double>() const { return f64; }
template <> inline long double Rounded::get<long double>() const { return f80; }

// ------------------------------------------------------------ ray × quadric

enum class RayVerdict { miss, hit, tangent, on_surface };
std::string_view to_string(RayVerdict v);  // "miss", "hit", "tangent", "on-surface"
inline bool is_boundary(RayVerdict v) { return v == RayVerdict::tangent || v == RayVerdict::on_surface; }

struct SphereInput {
  double o[3], d[3], center[3], radius;
};
struct QuadricInput {
  double o[3], d[3], coef[10];  // A B C D E F G H J K (C is the xz term)
};

struct RayQuadricResult {
  RayVerdict verdict = RayVerdict::miss;
  bool has_t = false;  // hit, tangent, on-surface
  Rounded t;           // the first root t ≥ 0 (0 for on-surface)
  // The real roots of the ray's quadratic a t² + b t + c, of any sign,
  // smaller first; a double root once; none when a = b = 0.
  int root_count = 0;
  Rounded roots[2];
  // Exact cancellation of Δ = b² − 4ac, log2(max(b², |4ac|) / |Δ|) bits:
  // +inf when Δ = 0, NaN when a = 0 (no discriminant).
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  // The grazing parameter, signed, 0 at tangency, > 0 on the miss side.
  // Sphere: the relative distance (h − r)/r of the line from the centre.
  // Quadric: −Δ / max(b², |4ac|). NaN when a = 0. (Rounded to double.)
  double grazing = std::numeric_limits<double>::quiet_NaN();
  int discriminant_sign = 0;  // sign of Δ (0 also when a = 0)
};

// Preconditions (the case reader checks them): finite inputs, d ≠ 0,
// radius > 0. The oracle does not guess: it throws std::logic_error if it
// ever cannot decide, which is a bug.
RayQuadricResult sphere(const SphereInput& in, unsigned formats = kAllFormats, Method m = Method::fast);
RayQuadricResult quadric(const QuadricInput& in, unsigned formats = kAllFormats, Method m = Method::fast);

// ------------------------------------------------------------ quadratic

enum class QuadraticVerdict { none, one, two, linear, degenerate };
std::string_view to_string(QuadraticVerdict v);

struct QuadraticResult {
  QuadraticVerdict verdict = QuadraticVerdict::none;
  int root_count = 0;  // none/degenerate 0, one/linear 1, two 2
  Rounded roots[2];    // smaller first
  double cancellation_bits = std::numeric_limits<double>::quiet_NaN();
  double grazing = std::numeric_limits<double>::quiet_NaN();  // −Δ / max(b², |4ac|)
};
QuadraticResult quadratic(double a, double b, double c, unsigned formats = kAllFormats,
                          Method m = Method::fast);

// The exact value of (−b + sign·√(b² − 4ac)) / (2a) (Herbie's quadp for
// sign = +1, quadm for −1); nullopt where it is not a real number (a = 0 or
// b² − 4ac < 0).
std::optional<Rounded> herbie_quadratic(double a, double b, double c, int sign,
                                        unsigned formats = kAllFormats, Method m = Method::fast);

// ------------------------------------------------------------ numbers

// A hex-float string ("0x1.8p+1", "-0x1p-1074") as the double it denotes,
// only if it denotes one exactly; otherwise an error message.
struct ParsedHex {
  bool ok = false;
  double value = 0;
  std::string error;
};
ParsedHex parse_hex_double(std::string_view text);

}  // namespace graze::exact
