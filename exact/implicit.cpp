// exact/implicit.cpp — the exact oracle for the implicit family: a ray
// against a polynomial surface of degree ≤ 6.
//
// 1. p(t) = f(o + t d) exactly: rationals from the given doubles (and the
//    named shapes' exact constants), then the primitive integer polynomial
//    with the same roots.
// 2. Roots at t = 0 are the lowest zero coefficients. The rest of p is split
//    by Yun's square-free decomposition into coprime square-free factors
//    g_m whose roots are exactly the roots of multiplicity m.
// 3. Each g_m's positive roots are isolated by Sturm's theorem between dyadic
//    rationals (0, 2^b] with 2^b above Cauchy's bound; roots of different
//    factors are distinct, so their intervals are refined by exact
//    bisection until they are disjoint, which orders every root.
// 4. An isolated root compares with any rational x by the sign of g_m(x)
//    (exact/rounding.hpp's settle does the rounding with that comparison);
//    MPFR Newton inside the interval gives the first guess only.
// The exact decisions use GMP integers alone: signs of integer polynomials
// at dyadic (or rational) points.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "exact/real.hpp"
#include "exact/affine.hpp"
#include "exact/budget.hpp"
#include "exact/integers.hpp"
#include "exact/polynomial.hpp"
#include "exact/oracle.hpp"
#include "exact/preconditions.hpp"
#include "exact/rounding.hpp"

namespace graze::exact {

std::string_view to_string(ImplicitShape s) {
  switch (s) {
    case ImplicitShape::terms: return "terms";
    case ImplicitShape::torus: return "torus";
    case ImplicitShape::tanglecube: return "tanglecube";
    case ImplicitShape::superellipsoid: return "superellipsoid";
  }
  return "?";
}

namespace detail {
namespace {


using detail::checked_affine;
using detail::D3;
using detail::ExactAffine;

// The line and the surface's numbers as the exact polynomial p(t) is formed
// from them. Without a transform, the given doubles. Under one, the model
// line o' + t d' = (O + t U)/det (exact/affine.hpp) is carried to
// L(t) = |det|·(o' + t d') = s(O + t U), s = sign det, with every length of
// the shape scaled by |det| (centre, R, r, the tanglecube's s, the radii):
// each named shape is even in its coordinates and a function of X/length,
// or (the torus) homogeneous of degree 4 in both, so p is unchanged up to a
// positive factor; a monomial of degree k gets the factor |det|^(6−k) (p
// times |det|^6); and the tanglecube and superellipsoid are formed without
// a division (times 5s⁴, times Π a_j^n). All those lengths are dyadic and are put over one power
// of two, so that the arithmetic is on integers (rationals with big odd
// denominators, as o' itself has, made p 10× slower to form). The world path
// is the model path here: f∘M⁻¹ restricted to the world ray is this p.
struct LineShape {
  Q o[3], d[3], center[3], R, r, scale, radii[3];
  std::vector<Q> coef;  // the terms' coefficients
};
LineShape line_shape(const ImplicitInput& in) {
  LineShape ls;
  if (!in.transform) {
    for (int i = 0; i < 3; ++i) {
      ls.o[i] = in.o[i], ls.d[i] = in.d[i], ls.center[i] = in.center[i], ls.radii[i] = in.radii[i];
    }
    ls.R = in.R, ls.r = in.r, ls.scale = in.scale;
    for (int n = 0; n < in.term_count; ++n) ls.coef.push_back(Q(in.terms[n].coef));
    return ls;
  }
  using detail::Dyadic;
  using detail::dyadic;
  const ExactAffine X = checked_affine(*in.transform);
  D3 O, U;
  model_ray(X, in.o, in.d, O, U);
  std::vector<Dyadic> len;  // s O, s U, |det| c, |det| R, |det| r, |det| scale, |det| radii, |det|
  for (int i = 0; i < 3; ++i) len.push_back(X.det_sign < 0 ? -O[i] : O[i]);
  for (int i = 0; i < 3; ++i) len.push_back(X.det_sign < 0 ? -U[i] : U[i]);
  for (int i = 0; i < 3; ++i) len.push_back(X.abs_det * dyadic(in.center[i]));
  for (double v : {in.R, in.r, in.scale}) len.push_back(X.abs_det * dyadic(v));
  for (int i = 0; i < 3; ++i) len.push_back(X.abs_det * dyadic(in.radii[i]));
  len.push_back(X.abs_det);
  const long E = detail::common_exponent(len.begin(), len.end());
  std::vector<Q> z;
  for (const auto& x : len) z.push_back(Q(detail::scaled(x, E)));
  for (int i = 0; i < 3; ++i) ls.o[i] = z[i], ls.d[i] = z[3 + i], ls.center[i] = z[6 + i], ls.radii[i] = z[12 + i];
  ls.R = z[9], ls.r = z[10], ls.scale = z[11];
  const Q& det = z[15];
  for (int n = 0; n < in.term_count; ++n) {
    const auto& m = in.terms[n];
    Q c(m.coef);
    for (int k = m.i + m.j + m.k; k < 6; ++k) c *= det;
    ls.coef.push_back(c);
  }
  return ls;
}
// f along the line of ls, from the shape of in.
QPoly ray_polynomial_q(const ImplicitInput& in, const LineShape& ls);
QPoly ray_polynomial(const ImplicitInput& in) { return ray_polynomial_q(in, line_shape(in)); }
QPoly ray_polynomial_q(const ImplicitInput& in, const LineShape& ls) {
  const Q* o = ls.o;
  const Q* d = ls.d;
  QPoly lin[3];
  for (int i = 0; i < 3; ++i) lin[i] = {o[i], d[i]};
  auto shifted = [&](int i) { return QPoly{Q(o[i] - ls.center[i]), d[i]}; };
  switch (in.shape) {
    case ImplicitShape::terms: {
      std::vector<QPoly> pw[3];
      for (int a = 0; a < 3; ++a) {
        pw[a].push_back(QPoly{Q(1)});
        for (int e = 1; e <= 6; ++e) pw[a].push_back(mul(pw[a].back(), lin[a]));
      }
      QPoly p;
      for (int n = 0; n < in.term_count; ++n) {
        const ImplicitTerm& m = in.terms[n];
        if (m.coef == 0) continue;
        p = add(p, scaled(mul(mul(pw[0][m.i], pw[1][m.j]), pw[2][m.k]), ls.coef[n]));
      }
      return p;
    }
    case ImplicitShape::torus: {
      QPoly X[3] = {shifted(0), shifted(1), shifted(2)};
      const Q &R = ls.R, &r = ls.r;
      QPoly q = add(add(mul(X[0], X[0]), mul(X[1], X[1])), add(mul(X[2], X[2]), QPoly{Q(R * R - r * r)}));
      QPoly across;
      for (int a = 0; a < 3; ++a)
        if (a != in.axis) across = add(across, mul(X[a], X[a]));
      return add(mul(q, q), scaled(across, Q(-4 * R * R)));
    }
    case ImplicitShape::tanglecube: {
      if (in.transform) {
        // Without a division (ls's lengths are big integers, whose
        // reciprocals would make every product reduce a fraction): the
        // classic form times 5s⁴, 5ΣX⁴ − 25s²ΣX² + 59s⁴.
        const Q s2 = ls.scale * ls.scale;
        QPoly p{Q(59 * s2 * s2)};
        for (int a = 0; a < 3; ++a) {
          const QPoly x = shifted(a), x2 = mul(x, x);
          p = add(p, add(scaled(mul(x2, x2), Q(5)), scaled(x2, Q(-25 * s2))));
        }
        return p;
      }
      // The classic form in u = X/s (what the routines evaluate).
      const Q inv = 1 / ls.scale;
      QPoly p{Q(59, 5)};
      for (int a = 0; a < 3; ++a) {
        const QPoly u = scaled(shifted(a), inv), u2 = mul(u, u);
        p = add(p, add(mul(u2, u2), scaled(u2, Q(-5))));
      }
      return p;
    }
    case ImplicitShape::superellipsoid: {
      if (in.transform) {
        // Times Π a_j^n (n even: > 0): Σ_i X_i^n Π_{j≠i} a_j^n − Π a_j^n.
        Q an[3], all = 1;
        for (int a = 0; a < 3; ++a) {
          an[a] = 1;
          for (int k = 0; k < in.exponent; ++k) an[a] *= ls.radii[a];
          all *= an[a];
        }
        QPoly p{Q(-all)};
        for (int a = 0; a < 3; ++a) p = add(p, scaled(power(shifted(a), in.exponent), Q(all / an[a])));
        return p;
      }
      QPoly p{Q(-1)};
      for (int a = 0; a < 3; ++a) {
        Q inv = 1 / ls.radii[a];
        p = add(p, power(QPoly{Q(shifted(a)[0] * inv), Q(shifted(a)[1] * inv)}, in.exponent));
      }
      return p;
    }
  }
  throw std::logic_error("graze exact: an implicit shape without a polynomial");
}


// Whether f is square-free, proven modulo a prime p that does not divide
// its leading coefficient: a common factor g of f and f' over Q (primitive
// in Z) has lc(g) | lc(f), so g mod p keeps its degree and divides both f
// and f' mod p; a constant gcd mod p therefore proves gcd(f, f') = 1. False
// also when no prime was tried (the caller then decomposes over Q).
bool square_free_mod_p(const ZPoly& f) {
  static const std::uint64_t primes[] = {4294967291u, 4294967279u, 4294967231u};
  for (std::uint64_t p : primes) {
    if (mpz_fdiv_ui(f.back().get_mpz_t(), p) == 0) continue;
    auto inv = [p](std::uint64_t a) {  // a^(p−2) mod p
      std::uint64_t r = 1, e = p - 2;
      for (a %= p; e; e >>= 1, a = a * a % p)
        if (e & 1) r = r * a % p;
      return r;
    };
    std::vector<std::uint64_t> a, b;
    for (const auto& c : f) a.push_back(mpz_fdiv_ui(c.get_mpz_t(), p));
    for (std::size_t i = 1; i < a.size(); ++i) b.push_back(a[i] * i % p);
    auto trim_p = [](std::vector<std::uint64_t>& v) {
      while (!v.empty() && v.back() == 0) v.pop_back();
    };
    trim_p(b);
    while (!b.empty()) {  // Euclid mod p: a ← a mod b, swap
      const std::uint64_t il = inv(b.back());
      while (a.size() >= b.size() && !a.empty()) {
        const std::uint64_t q = a.back() * il % p;
        const std::size_t shift = a.size() - b.size();
        for (std::size_t i = 0; i < b.size(); ++i) a[i + shift] = (a[i + shift] + (p - q) * b[i] % p) % p;
        trim_p(a);
      }
      std::swap(a, b);
    }
    return a.size() == 1;
  }
  return false;
}

// Yun: f = Π g_m^m with the g_m square-free and pairwise coprime. b and c
// are always divided by the same polynomial, so d = c − b' keeps its
// meaning whatever scalar each gcd carries.
std::vector<std::pair<ZPoly, int>> square_free(const ZPoly& fz) {
  std::vector<std::pair<ZPoly, int>> out;
  if (degree(fz) < 1) return out;
  if (square_free_mod_p(fz)) return {{fz, 1}};  // almost every ray: no multiple root
  const QPoly f = to_q(fz), fp = derivative(f);
  const QPoly a0 = gcd(f, fp);
  QPoly b = exact_quotient(f, a0), c = exact_quotient(fp, a0);
  QPoly d = add(c, scaled(derivative(b), Q(-1)));
  for (int m = 1; degree(b) >= 1; ++m) {
    const QPoly a = gcd(b, d);
    if (degree(a) >= 1) out.push_back({primitive(a), m});
    b = exact_quotient(b, a);
    c = exact_quotient(d, a);
    d = add(c, scaled(derivative(b), Q(-1)));
  }
  return out;
}


// A positive multiple of the remainder of a by b, in integers: each step
// scales by |lc(b)| > 0 and subtracts sign(lc b)·lead·x^k·b, then the
// content is divided out (a positive gcd): signs are those of rem(a, b).
ZPoly positive_remainder(ZPoly a, const ZPoly& b) {
  const mpz_class& lb = b.back();
  const mpz_class m = abs(lb);
  const int sb = sgn(lb);
  while (!a.empty() && degree(a) >= degree(b)) {
    const int shift = degree(a) - degree(b);
    const mpz_class lead = a.back() * sb;
    for (auto& c : a) c *= m;
    for (std::size_t i = 0; i < b.size(); ++i) a[i + shift] -= lead * b[i];
    trim(a);
  }
  divide_content(a);
  return a;
}

struct Sturm {
  std::vector<ZPoly> seq;
  explicit Sturm(const ZPoly& g) {
    seq.push_back(g);
    seq.push_back(derivative(g));
    while (degree(seq.back()) > 0) {
      ZPoly r = positive_remainder(seq[seq.size() - 2], seq.back());
      if (r.empty()) break;  // g square-free: the last nonzero remainder is a constant
      for (auto& c : r) c = -c;
      seq.push_back(std::move(r));
    }
  }
  int variations(const Q& x) const {
    int v = 0, last = 0;
    for (const auto& p : seq) {
      const int s = sign_at(p, x);
      if (s == 0) continue;
      if (last != 0 && s != last) ++v;
      last = s;
    }
    return v;
  }
};

// An upper bound 2^b on |roots| of g (Cauchy: 1 + max |g_i / g_n|).
Q root_bound(const ZPoly& g) {
  std::size_t big = 0;
  for (std::size_t i = 0; i + 1 < g.size(); ++i) big = std::max(big, mpz_sizeinbase(g[i].get_mpz_t(), 2));
  const long lead = static_cast<long>(mpz_sizeinbase(g.back().get_mpz_t(), 2));
  const long b = std::max(1L, static_cast<long>(big) - lead + 2);
  Q B(1);
  mpq_mul_2exp(B.get_mpq_t(), B.get_mpq_t(), static_cast<mp_bitcnt_t>(b));
  return B;
}

}  // namespace

// A real root of a square-free integer polynomial: exactly lo (exact), or
// the one root of g in the open (lo, hi), where g changes sign.
struct AlgebraicRoot {
  const ZPoly* g = nullptr;
  Q lo, hi;
  int sign_lo = 0;
  bool exact = false;
  int multiplicity = 1;
  // Halve the interval once (exact bisection).
  void bisect() {
    if (exact) return;
    budget_check();
    Q mid = (lo + hi) / 2;
    const int s = sign_at(*g, mid);
    if (s == 0) {
      lo = hi = mid;
      exact = true;
    } else if (s == sign_lo) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
};

// sign(root − x), exactly.
inline int compare(const AlgebraicRoot& r, const Q& x) {
  if (r.exact) return cmp(r.lo, x);
  if (cmp(x, r.lo) <= 0) return 1;
  if (cmp(x, r.hi) >= 0) return -1;
  const int s = sign_at(*r.g, x);
  if (s == 0) return 0;
  return s == r.sign_lo ? 1 : -1;
}

// ---- the normal at a root: signs of polynomials there


// sign P(t*) at the root r, exactly, refining r in place. Where P(t*) ≠ 0,
// P(mid) has its sign once |P(mid)| > L (hi − lo)/2, L = Σ k|p_k| M^(k−1)
// (M = max(|lo|, |hi|)) bounding |P'| on [lo, hi] ∋ t*, so that
// |P(t*) − P(mid)| < L (hi − lo)/2. Whether P(t*) = 0 is decided, after 16
// bisections, by gcd(P, g): r's factor g is square-free with one root in
// (lo, hi) and g(lo), g(hi) ≠ 0, so t* is a root of the gcd (a factor of g)
// iff the gcd changes sign there. (After 256 it was: a zero component of a
// normal, as an axis-aligned tangent has, then cost 256 bisections per
// call, on an interval the calls share and keep narrowing, so the numbers
// grew with every call — 43 s for one torus under a transform, which the
// libFuzzer transform harness found.)
int sign_at_root(const QPoly& P, AlgebraicRoot& r) {
  if (P.empty()) return 0;
  bool zero_checked = false;
  for (int it = 0; it < 20000; ++it) {
    budget_check();
    if (r.exact) return sgn(eval_q(P, r.lo));
    const Q mid = (r.lo + r.hi) / 2, v = eval_q(P, mid);
    const Q M = std::max(Q(abs(r.lo)), Q(abs(r.hi)));
    Q L = 0, Mk = 1;
    for (int k = 1; k <= degree(P); ++k) L += k * abs(P[k]) * Mk, Mk *= M;
    if (abs(v) > L * (r.hi - r.lo) / 2) return sgn(v);
    if (!zero_checked && it >= 16) {
      zero_checked = true;
      const QPoly G = gcd(P, to_q(*r.g));
      if (degree(G) >= 1 && sgn(eval_q(G, r.lo)) * sgn(eval_q(G, r.hi)) < 0) return 0;
    }
    r.bisect();
  }
  throw std::logic_error("graze exact: the sign of the normal at a root did not settle");
}

// Component i of N(t*)/|N(t*)| as a value exact/rounding.hpp rounds.
struct RootUnitComponent {
  const QPoly* n;  // N_0, N_1, N_2 as polynomials in t
  int i;
  QPoly norm2;     // Σ N_k²
  AlgebraicRoot* r;
};
int compare(const RootUnitComponent& v, const Q& m) {
  const int sx = sign_at_root(v.n[v.i], *v.r), sm = sgn(m);
  if (sx > 0 && sm <= 0) return 1;
  if (sx < 0 && sm >= 0) return -1;
  if (sx == 0) return sm > 0 ? -1 : sm < 0 ? 1 : 0;
  const int s = sign_at_root(add(mul(v.n[v.i], v.n[v.i]), scaled(v.norm2, Q(-m * m))), *v.r);
  return sx > 0 ? s : -s;
}

namespace {

// p at x in MPFR (Horner, at value's precision), and p' with it.
void eval_mpfr(const ZPoly& p, const mpfr_t x, mpfr_t value, mpfr_t slope) {
  mpfr_set_zero(value, 1);
  mpfr_set_zero(slope, 1);
  Mpfr c(std::max<mpfr_prec_t>(kGuessPrecision, mpfr_get_prec(value)));
  for (int i = degree(p); i >= 0; --i) {
    mpfr_mul(slope, slope, x, MPFR_RNDN);
    mpfr_add(slope, slope, value, MPFR_RNDN);
    mpfr_mul(value, value, x, MPFR_RNDN);
    mpfr_set_z(c.v, p[i].get_mpz_t(), MPFR_RNDN);
    mpfr_add(value, value, c.v, MPFR_RNDN);
  }
}

// A close approximation of the root (a guess: settle decides).
void guess(const AlgebraicRoot& r, mpfr_t out) {
  if (r.exact) {
    mpfr_set_q(out, r.lo.get_mpq_t(), MPFR_RNDN);
    return;
  }
  // At out's precision (kGuessPrecision for every decision's guess).
  const mpfr_prec_t p = mpfr_get_prec(out);
  Mpfr a(r.lo, p), b(r.hi, p), fx(p), dfx(p), step(p), xn(p);
  mpfr_add(out, a.v, b.v, MPFR_RNDN);
  mpfr_div_2ui(out, out, 1, MPFR_RNDN);
  const int iterations = p <= kGuessPrecision ? 200 : 200 + static_cast<int>(p);
  for (int it = 0; it < iterations; ++it) {
    budget_check();
    eval_mpfr(*r.g, out, fx.v, dfx.v);
    if (mpfr_zero_p(fx.v)) return;
    if (mpfr_sgn(fx.v) == r.sign_lo) mpfr_set(a.v, out, MPFR_RNDN);
    else mpfr_set(b.v, out, MPFR_RNDN);
    bool newton = !mpfr_zero_p(dfx.v);
    if (newton) {
      mpfr_div(step.v, fx.v, dfx.v, MPFR_RNDN);
      mpfr_sub(xn.v, out, step.v, MPFR_RNDN);
      newton = mpfr_greater_p(xn.v, a.v) && mpfr_less_p(xn.v, b.v);
    }
    if (!newton) {
      mpfr_add(xn.v, a.v, b.v, MPFR_RNDN);
      mpfr_div_2ui(xn.v, xn.v, 1, MPFR_RNDN);
    }
    mpfr_sub(step.v, xn.v, out, MPFR_RNDN);
    mpfr_set(out, xn.v, MPFR_RNDN);
    if (mpfr_zero_p(step.v)) return;
    if (mpfr_get_exp(step.v) < mpfr_get_exp(out) - (p - 8)) return;
  }
}

// The distinct positive roots of the square-free g (g(0) ≠ 0), isolated.
// Those below `upper` only, when it is given (> 0, not a root of g): the
// grazing parameter needs the critical points before the second root alone.
void positive_roots(const ZPoly& g, int multiplicity, std::vector<AlgebraicRoot>& out, const Q* upper = nullptr) {
  if (degree(g) < 1) return;
  const Sturm st(g);
  struct Box {
    Q lo, hi;
    int vlo, vhi;
  };
  Q B = root_bound(g);
  if (upper && sgn(*upper) > 0 && cmp(*upper, B) < 0 && sign_at(g, *upper) != 0) B = *upper;
  std::vector<Box> todo{{Q(0), B, st.variations(Q(0)), st.variations(B)}};
  std::vector<AlgebraicRoot> found;
  while (!todo.empty()) {
    budget_check();
    Box b = todo.back();
    todo.pop_back();
    const int count = b.vlo - b.vhi;
    if (count <= 0) continue;
    if (count == 1) {
      AlgebraicRoot r;
      r.g = &g;
      r.lo = b.lo;
      r.hi = b.hi;
      r.sign_lo = sign_at(g, b.lo);
      r.multiplicity = multiplicity;
      if (r.sign_lo == 0 || sign_at(g, b.hi) == 0 || sign_at(g, b.hi) == r.sign_lo)
        throw std::logic_error("graze exact: a Sturm-isolated root without a sign change");
      found.push_back(r);
      continue;
    }
    // A split point that is not a root: of 7 points at most 6 are.
    static const int order[] = {4, 3, 5, 2, 6, 1, 7};
    Q mid;
    bool ok = false;
    for (int k : order) {
      mid = b.lo + (b.hi - b.lo) * Q(k, 8);
      if (sign_at(g, mid) != 0) {
        ok = true;
        break;
      }
    }
    if (!ok) throw std::logic_error("graze exact: no split point off the roots");
    const int vm = st.variations(mid);
    todo.push_back({mid, b.hi, vm, b.vhi});
    todo.push_back({b.lo, mid, b.vlo, vm});
  }
  out.insert(out.end(), found.begin(), found.end());
}

// Order roots of distinct (coprime) factors, which are never equal: refine
// both until they are apart.
bool less(AlgebraicRoot& a, AlgebraicRoot& b) {
  for (int it = 0; it < 100000; ++it) {
    if (a.exact && b.exact) return cmp(a.lo, b.lo) < 0;
    if (a.exact || b.exact) {
      const int s = a.exact ? compare(b, a.lo) : -compare(a, b.lo);  // sign(b − a)
      if (s == 0) break;
      return s > 0;
    }
    if (cmp(a.hi, b.lo) <= 0) return true;
    if (cmp(b.hi, a.lo) <= 0) return false;
    a.bisect();
    b.bisect();
  }
  throw std::logic_error("graze exact: two roots of coprime factors did not separate");
}

std::vector<AlgebraicRoot> sorted_positive_roots(const std::vector<std::pair<ZPoly, int>>& factors,
                                                 const Q* upper = nullptr) {
  std::vector<AlgebraicRoot> roots;
  for (const auto& [g, m] : factors) positive_roots(g, m, roots, upper);
  // Insertion sort (≤ 6 roots): each comparison refines as it needs.
  for (std::size_t i = 1; i < roots.size(); ++i)
    for (std::size_t j = i; j > 0 && less(roots[j], roots[j - 1]); --j) std::swap(roots[j], roots[j - 1]);
  return roots;
}

// p with the factor t^m0 removed; m0 returned.
int strip_zero_roots(ZPoly& p) {
  int m0 = 0;
  while (!p.empty() && sgn(p[m0]) == 0) ++m0;
  p.erase(p.begin(), p.begin() + m0);
  return m0;
}

// The positive roots of p (any integer polynomial, p(0) may be 0), sorted,
// with multiplicities; the factors are kept in `factors` (roots point into it).
std::vector<AlgebraicRoot> roots_of(ZPoly p, std::vector<std::pair<ZPoly, int>>& factors, int& zero_multiplicity,
                                    const Q* upper = nullptr) {
  zero_multiplicity = strip_zero_roots(p);
  factors = square_free(p);
  return sorted_positive_roots(factors, upper);
}

}  // namespace
}  // namespace detail

namespace {

using detail::Mpfr;
using detail::Q;

void check(const ImplicitInput& in) {
  pre::ray(in.o, in.d);
  switch (in.shape) {
    case ImplicitShape::terms: {
      bool any = false;
      for (int n = 0; n < in.term_count; ++n) {
        const auto& m = in.terms[n];
        pre::finite(m.coef, "terms");
        if (m.i < 0 || m.j < 0 || m.k < 0 || m.i + m.j + m.k > 6)
          throw BadInput("field \"terms\": exponents must be ≥ 0 with degree ≤ 6");
        any = any || m.coef != 0;
      }
      if (!any) throw BadInput("field \"terms\": every coefficient is zero (not a surface)");
      break;
    }
    case ImplicitShape::torus:
      pre::finite3(in.center, "torus.center");
      pre::finite(in.R, "torus.R");
      pre::finite(in.r, "torus.r");
      if (!(in.r > 0 && in.R > in.r)) throw BadInput("field \"torus\": needs R > r > 0");
      if (in.axis < 0 || in.axis > 2) throw BadInput("field \"torus.axis\": must be x, y or z");
      break;
    case ImplicitShape::tanglecube:
      pre::finite3(in.center, "tanglecube.center");
      pre::finite(in.scale, "tanglecube.scale");
      if (!(in.scale > 0)) throw BadInput("field \"tanglecube.scale\": must be > 0");
      break;
    case ImplicitShape::superellipsoid:
      pre::finite3(in.center, "superellipsoid.center");
      pre::finite3(in.radii, "superellipsoid.radii");
      for (double a : in.radii)
        if (!(a > 0)) throw BadInput("field \"superellipsoid.radii\": must be > 0");
      if (in.exponent != 2 && in.exponent != 4 && in.exponent != 6)
        throw BadInput("field \"superellipsoid.n\": must be 2, 4 or 6");
      break;
  }
}

}  // namespace

std::vector<std::string> implicit_polynomial(const ImplicitInput& in) {
  check(in);
  std::vector<std::string> out;
  for (const Q& c : detail::ray_polynomial(in)) out.push_back(c.get_str());
  return out;
}

std::vector<Quantity> implicit_intermediates(const ImplicitInput& in) {
  check(in);
  std::vector<Quantity> out;
  const auto p = detail::ray_polynomial(in);
  for (std::size_t k = 0; k < p.size(); ++k) {
    Quantity q;
    q.name = std::string("p[").append(std::to_string(k)).append("] (t^").append(std::to_string(k)).append(")");
    q.sign = sgn(p[k]);
    q.value = detail::to_double_rn(p[k]);
    out.push_back(q);
  }
  return out;
}

// ∇f at the root t* of the model ray, mapped to world space by the inverse
// transpose (s adjᵀ), as a correctly rounded unit vector. Each ∂f/∂x_i
// along the line is a polynomial in t, found exactly from f on six lines
// shifted by s e_i, s = ±1, ±2, ±3: as a polynomial of degree ≤ 6 in s,
// its derivative at 0 is the central difference
// (−q(−3) + 9q(−2) − 45q(−1) + 45q(1) − 9q(2) + q(3)) / 60, exactly.
Normal root_normal(const ImplicitInput& in, const detail::LineShape& ls, detail::AlgebraicRoot r, unsigned formats) {
  using namespace detail;
  // The shift is in the line's own units (|det| 2^-E per model unit under
  // a transform): any fixed positive step gives the gradient up to a
  // positive factor, the same for the three components.
  static const int kS[6] = {-3, -2, -1, 1, 2, 3};
  static const int kW[6] = {-1, 9, -45, 45, -9, 1};
  QPoly G[3];
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 6; ++k) {
      LineShape shifted = ls;
      shifted.o[i] += kS[k];
      G[i] = add(G[i], scaled(ray_polynomial_q(in, shifted), Q(kW[k], 60)));
    }
    trim(G[i]);
  }
  QPoly N[3];
  if (in.transform) {
    const ExactAffine X = checked_affine(*in.transform);
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) N[j] = add(N[j], scaled(G[i], Q(X.det_sign) * to_q(X.adj[i][j])));
      trim(N[j]);
    }
  } else {
    for (int j = 0; j < 3; ++j) N[j] = G[j];
  }
  Normal out;
  QPoly norm2;
  for (const auto& n : N) norm2 = add(norm2, mul(n, n));
  trim(norm2);
  if (sign_at_root(norm2, r) == 0) return out;  // a singular point of the surface
  out.has_normal = true;
  Mpfr t, c[3], len, x, cf;
  guess(r, t.v);
  // Narrow r to a dyadic interval of relative width ~2^-170 about the MPFR
  // guess, checked by two exact signs of its factor (the root is the one
  // in (lo, hi), so a sign change inside it brackets the root): the sign
  // tests below then settle at their first midpoint, almost always.
  if (!r.exact && !mpfr_zero_p(t.v)) {
    Q g;
    mpfr_get_q(g.get_mpq_t(), t.v);
    Q delta = abs(g);
    mpq_div_2exp(delta.get_mpq_t(), delta.get_mpq_t(), 170);
    const Q lo = g - delta, hi = g + delta;
    if (cmp(lo, r.lo) > 0 && cmp(hi, r.hi) < 0) {
      const int sl = sign_at(*r.g, lo), sh = sign_at(*r.g, hi);
      if (sl != 0 && sh != 0 && sl == r.sign_lo && sh == -r.sign_lo) r.lo = lo, r.hi = hi;
    }
  }
  mpfr_set_zero(len.v, 1);
  for (int k = 0; k < 3; ++k) {
    mpfr_set_zero(c[k].v, 1);
    for (int j = degree(N[k]); j >= 0; --j) {
      mpfr_mul(c[k].v, c[k].v, t.v, MPFR_RNDN);
      mpfr_set_q(cf.v, N[k][j].get_mpq_t(), MPFR_RNDN);
      mpfr_add(c[k].v, c[k].v, cf.v, MPFR_RNDN);
    }
    mpfr_fma(len.v, c[k].v, c[k].v, len.v, MPFR_RNDN);
  }
  mpfr_sqrt(len.v, len.v, MPFR_RNDN);
  for (int k = 0; k < 3; ++k) {
    mpfr_div(x.v, c[k].v, len.v, MPFR_RNDN);
    out.n[k] = round_all(RootUnitComponent{N, k, norm2, &r}, x.v, formats & kAllFormats);
  }
  return out;
}

ImplicitResult implicit(const ImplicitInput& in, unsigned formats) {
  using namespace detail;
  check(in);
  ImplicitResult res;
  const detail::LineShape line = detail::line_shape(in);  // once: p here, ∇f for the normal below
  const ZPoly P = primitive(detail::ray_polynomial_q(in, line));
  res.degree = degree(P);
  if (P.empty()) {
    res.verdict = RayVerdict::on_surface;
    res.has_t = true;
    res.t = round_all(Q(0), formats);
    if (formats & kExactT) res.t_exact = rational_real(Q(0), res.t);
    res.roots.push_back(res.t);
    res.multiplicities.push_back(0);
    return res;
  }
  std::vector<std::pair<ZPoly, int>> factors;
  int m0 = 0;
  std::vector<AlgebraicRoot> roots = roots_of(P, factors, m0);
  std::vector<Mpfr> guesses(roots.size());
  if (m0 > 0) {
    res.roots.push_back(round_all(Q(0), formats));
    res.multiplicities.push_back(m0);
  }
  for (std::size_t i = 0; i < roots.size(); ++i) {
    guess(roots[i], guesses[i].v);
    res.roots.push_back(round_all(roots[i], guesses[i].v, formats));
    res.multiplicities.push_back(roots[i].multiplicity);
  }
  if (!res.roots.empty()) {
    res.has_t = true;
    res.t = res.roots[0];
    res.multiplicity = res.multiplicities[0];
    if (formats & kExactT) {
      if (m0 > 0) res.t_exact = rational_real(Q(0), res.t);
      else if (roots[0].exact) res.t_exact = rational_real(roots[0].lo, res.t);
      else res.t_exact = algebraic_real(*roots[0].g, roots[0].lo, roots[0].hi, roots[0].sign_lo, res.t);
    }
    if (formats & kNormal) {
      detail::AlgebraicRoot first;
      if (m0 > 0) {
        first.exact = true;
        first.lo = first.hi = 0;
      } else {
        first = roots[0];
      }
      res.normal = root_normal(in, line, first, formats);
    }
    res.verdict = res.multiplicity % 2 ? RayVerdict::hit : RayVerdict::tangent;
  }

  // Cancellation: the first positive simple root's condition number.
  const ZPoly dP = derivative(P);
  // The figures' precision: p's integer coefficients held whole (rounded to
  // 192 bits they can hide the gap between two roots, or the depth of a
  // near tangency, altogether), 64 bits more, and at least kGuessPrecision.
  constexpr mpfr_prec_t kMostPrecision = 65536, kMargin = 64;
  mpfr_prec_t widest = 0;
  for (const auto& c : P) widest = std::max<mpfr_prec_t>(widest, static_cast<mpfr_prec_t>(mpz_sizeinbase(c.get_mpz_t(), 2)));
  const mpfr_prec_t figure_precision =
      widest + kMargin <= kGuessPrecision ? kGuessPrecision : std::min(kMostPrecision, (widest + kMargin + 63) / 64 * 64);
  if (res.has_t && m0 == 0) {
    if (res.multiplicity > 1) {
      res.cancellation_bits = std::numeric_limits<double>::infinity();
    } else {
      ZPoly absP = P;
      for (auto& c : absP) c = abs(c);
      // At precision p, with the root guessed to about p bits. Two simple
      // roots closer than the guess's error make |t p'(t)| the guess's, not
      // the root's, and cap the figure near p bits: so a figure within 64
      // bits of p is taken again at twice the precision (roots 2^-3759
      // apart read 98 bits at 192).
      auto bits_at = [&](const mpfr_t t) {
        const mpfr_prec_t p = mpfr_get_prec(t);
        Mpfr value(p), slope(p), scratch(p), absval(p);
        eval_mpfr(absP, t, absval.v, scratch.v);  // Σ |p_i| tⁱ (t > 0)
        eval_mpfr(P, t, value.v, slope.v);
        mpfr_mul(slope.v, slope.v, t, MPFR_RNDN);
        mpfr_abs(slope.v, slope.v, MPFR_RNDN);
        return mpfr_zero_p(slope.v) ? std::numeric_limits<double>::infinity() : std::max(0.0, log2_ratio(absval.v, slope.v));
      };
      // The precision starts where p's integer coefficients are held whole
      // (a coefficient rounded to 192 bits can hide the gap between two
      // roots altogether), 64 bits more, and at least kGuessPrecision.
      mpfr_prec_t p = figure_precision;
      double bits;
      if (p == kGuessPrecision) {
        bits = bits_at(guesses[0].v);
      } else {
        Mpfr t(p);
        guess(roots[0], t.v);
        bits = bits_at(t.v);
      }
      while (bits > static_cast<double>(p - kMargin) && p < kMostPrecision) {
        p *= 2;
        Mpfr t(p);
        guess(roots[0], t.v);
        bits = bits_at(t.v);
      }
      res.cancellation_capped = bits > static_cast<double>(p - kMargin);
      if (std::isfinite(bits)) res.cancellation_bits = bits;
      else res.cancellation_capped = true, res.cancellation_bits = static_cast<double>(p - kMargin);
    }
  }
  Mpfr value(figure_precision), scratch(figure_precision);

  // Grazing: the critical points before the second root ≥ 0 (oracle.hpp).
  if (res.has_t && res.multiplicity > 1) {
    res.grazing = 0.0;
  } else {
    std::vector<std::pair<ZPoly, int>> dfactors;
    int dm0 = 0;
    // The second root ≥ 0, if any, as a guess (a figure's range, not a
    // decision); critical points are sought below its interval's end.
    const mpfr_t* second = nullptr;
    const Q* upper = nullptr;
    const std::size_t second_index = m0 > 0 ? 0 : 1;
    if (res.has_t && second_index < roots.size()) {
      second = &guesses[second_index].v;
      upper = &roots[second_index].hi;
    }
    std::vector<AlgebraicRoot> crit = roots_of(dP, dfactors, dm0, upper);
    double best = std::numeric_limits<double>::quiet_NaN();
    Mpfr tc(figure_precision), high(figure_precision), g(figure_precision);
    for (auto& c : crit) {
      // t_c is a root of p' of multiplicity μ (exact): p^(k), k = μ + 1, is
      // its first nonzero derivative; an even k is an extremum, where a
      // pair of roots meets; an odd k an inflection, where none does.
      const int k = c.multiplicity + 1;
      if (k % 2 != 0) continue;
      guess(c, tc.v);
      if (second && mpfr_greaterequal_p(tc.v, *second)) break;
      ZPoly dk = P;
      unsigned long factorial = 1;
      for (int i = 1; i <= k; ++i) dk = derivative(dk), factorial *= static_cast<unsigned long>(i);
      eval_mpfr(P, tc.v, value.v, scratch.v);
      eval_mpfr(dk, tc.v, high.v, scratch.v);
      if (mpfr_zero_p(high.v)) continue;
      // |p(t_c)| k! / |p^(k)(t_c)| is (t − t_c)^k at the local model's roots.
      mpfr_div(g.v, value.v, high.v, MPFR_RNDN);
      const int sign = mpfr_sgn(g.v);
      mpfr_abs(g.v, g.v, MPFR_RNDN);
      mpfr_mul_ui(g.v, g.v, factorial, MPFR_RNDN);
      if (k > 2) mpfr_rootn_ui(g.v, g.v, static_cast<unsigned long>(k / 2), MPFR_RNDN);
      mpfr_div(g.v, g.v, tc.v, MPFR_RNDN);
      mpfr_div(g.v, g.v, tc.v, MPFR_RNDN);
      const double gd = sign * mpfr_get_d(g.v, MPFR_RNDN);
      if (std::isnan(best) || std::fabs(gd) < std::fabs(best)) best = gd;
    }
    res.grazing = best;
  }
  return res;
}

}  // namespace graze::exact
