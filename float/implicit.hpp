// float/implicit.hpp — ray against a procedural implicit surface f = 0, in a
// floating-point type T: the root finders renderers use.
//
// f is a procedure, written once (implicit_value) over a number type N: T
// itself, Dual<N> (value and derivative along the ray, for Newton) and
// Interval<T> (outward-rounded, for the interval method). Every routine
// counts its evaluations of f (a Newton step's f and f' count as one) in
// `iterations`.
//
//   closed-form       p(t) expanded in T, then the textbook quadratic, cubic
//                     (Cardano / trigonometric) and quartic (Ferrari via the
//                     resolvent cubic) with the usual guards (|x| < 1e-9 is
//                     zero), as in Schwarze's Graphics Gems solver that most
//                     ray-torus code copies; degree > 4: not applicable
//   newton            from the entry into the bounding ball
//   bisection-S, secant-S, regula-falsi-S
//                     a uniform march of S steps over the ball's chord; the
//                     first sign change refined by the method
//   sphere-tracing    Hart 1996: step |f| / λ, λ a Lipschitz bound of f on the
//                     ball; stop at |f| / λ ≤ ρ 2^-(p/2) (ρ the ball's radius)
//   sphere-tracing-relaxed  over-relaxed (ω = 1.6, Keinert et al. 2014),
//                     falling back to ω = 1 when the spheres do not overlap
//   sphere-tracing-sdf  tori only: the torus's exact distance function
//                     (λ = 1), as shader code traces it
//   interval          Mitchell 1990: interval bisection of the chord with
//                     outward rounding and a monotonicity test (f' over the
//                     box); a monotone box whose ends' enclosures differ in
//                     sign holds exactly one root, found by point bisection.
//                     It may answer a hit where there is none, never a miss
//                     where there is a root in the ball
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "float/vec.hpp"

namespace graze::fp {

enum class ImplicitKind { terms, torus, tanglecube, superellipsoid };

template <class T> struct ImplicitTermT {
  T coef;
  int i, j, k;
};

// The surface as a routine of type T sees it: every given number rounded to T.
template <class T> struct Implicit {
  ImplicitKind kind = ImplicitKind::terms;
  std::vector<ImplicitTermT<T>> terms;
  Vec3<T> c{0, 0, 0};  // the named shapes' centre
  int axis = 2;        // torus
  T R = 0, r = 0;      // torus
  T s = 1;             // tanglecube
  Vec3<T> a{1, 1, 1};  // superellipsoid radii
  int n = 4;           // superellipsoid exponent
  Vec3<T> bound_c{0, 0, 0};  // the ball the surface is sought in
  T bound_r = 0;
  int degree = 0;
};

// ---------------------------------------------------------------- numbers

template <class T> T round_down(T x) {
  return x - (std::fabs(x) * (T(2) * std::numeric_limits<T>::epsilon()) + std::numeric_limits<T>::denorm_min());
}
template <class T> T round_up(T x) {
  return x + (std::fabs(x) * (T(2) * std::numeric_limits<T>::epsilon()) + std::numeric_limits<T>::denorm_min());
}

// [lo, hi] with every operation rounded outward: the computed result is
// rounded to nearest, then moved out by 2ε|x| + the smallest subnormal,
// more than the half ulp the rounding can have lost.
template <class T> struct Interval {
  T lo = 0, hi = 0;
  bool contains_zero() const { return lo <= 0 && hi >= 0; }
};
template <class T> Interval<T> operator+(Interval<T> a, Interval<T> b) {
  return {round_down(a.lo + b.lo), round_up(a.hi + b.hi)};
}
template <class T> Interval<T> operator-(Interval<T> a, Interval<T> b) {
  return {round_down(a.lo - b.hi), round_up(a.hi - b.lo)};
}
template <class T> Interval<T> operator-(Interval<T> a) { return {-a.hi, -a.lo}; }
template <class T> Interval<T> operator*(Interval<T> a, Interval<T> b) {
  const T p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {round_down(*std::min_element(p, p + 4)), round_up(*std::max_element(p, p + 4))};
}
template <class T> Interval<T> sqr(Interval<T> a) {
  const T l = a.lo * a.lo, h = a.hi * a.hi;
  if (a.lo >= 0) return {round_down(l), round_up(h)};
  if (a.hi <= 0) return {round_down(h), round_up(l)};
  return {T(0), round_up(std::max(l, h))};
}
template <class T> T sqr(T x) { return x * x; }

// Value and derivative along the ray.
template <class N> struct Dual {
  N v, d;
};
template <class N> Dual<N> operator+(Dual<N> a, Dual<N> b) { return {a.v + b.v, a.d + b.d}; }
template <class N> Dual<N> operator-(Dual<N> a, Dual<N> b) { return {a.v - b.v, a.d - b.d}; }
template <class N> Dual<N> operator*(Dual<N> a, Dual<N> b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
template <class N> Dual<N> sqr(Dual<N> a) { return {sqr(a.v), (a.v + a.v) * a.d}; }

// Constants as a number type: an integer exactly (`whole`), or a ratio p/q
// that is not one (rounded to nearest for T, enclosed for intervals).
template <class N> struct Lift {
  template <class T> static N of(T v) { return static_cast<N>(v); }
  static N whole(long k) { return static_cast<N>(k); }
  static N ratio(long p, long q) { return static_cast<N>(p) / static_cast<N>(q); }
};
template <class T> struct Lift<Interval<T>> {
  static Interval<T> of(T v) { return {v, v}; }
  static Interval<T> whole(long k) { return {static_cast<T>(k), static_cast<T>(k)}; }
  static Interval<T> ratio(long p, long q) {
    const T m = static_cast<T>(p) / static_cast<T>(q);
    return {round_down(m), round_up(m)};
  }
};
template <class N> struct Lift<Dual<N>> {
  template <class T> static Dual<N> of(T v) { return {Lift<N>::of(v), Lift<N>::whole(0)}; }
  static Dual<N> whole(long k) { return {Lift<N>::whole(k), Lift<N>::whole(0)}; }
  static Dual<N> ratio(long p, long q) { return {Lift<N>::ratio(p, q), Lift<N>::whole(0)}; }
};

// x / s for s > 0 (rounded to nearest for T, enclosed for intervals).
template <class T> T quot(T x, T s) { return x / s; }
template <class T> Interval<T> quot(Interval<T> x, T s) { return {round_down(x.lo / s), round_up(x.hi / s)}; }
template <class N, class T> Dual<N> quot(Dual<N> x, T s) { return {quot(x.v, s), quot(x.d, s)}; }

template <class N> N ipow(const N& x, int n) {
  if (n == 0) return Lift<N>::whole(1);
  if (n % 2 == 0) return sqr(ipow(x, n / 2));
  return x * ipow(x, n - 1);
}

// ---------------------------------------------------------------- f

// f at the point (x, y, z), in the number type N. The tanglecube is the
// classic X⁴ − 5X² + Y⁴ − 5Y² + Z⁴ − 5Z² + 11.8 with X = (x − c)/s, 11.8
// formed as 59/5 in N; the superellipsoid Σ (X/a)ⁿ − 1.
template <class N, class T> N implicit_value(const Implicit<T>& S, const N& x, const N& y, const N& z) {
  using L = Lift<N>;
  switch (S.kind) {
    case ImplicitKind::terms: {
      N sum = L::whole(0);
      for (const auto& m : S.terms) sum = sum + L::of(m.coef) * ipow(x, m.i) * ipow(y, m.j) * ipow(z, m.k);
      return sum;
    }
    case ImplicitKind::torus: {
      const N X[3] = {x - L::of(S.c.x), y - L::of(S.c.y), z - L::of(S.c.z)};
      const N R = L::of(S.R), r = L::of(S.r);
      const N q = sqr(X[0]) + sqr(X[1]) + sqr(X[2]) + (sqr(R) - sqr(r));
      N across = L::whole(0);
      for (int a = 0; a < 3; ++a)
        if (a != S.axis) across = across + sqr(X[a]);
      return sqr(q) - L::whole(4) * sqr(R) * across;
    }
    case ImplicitKind::tanglecube: {
      const N X[3] = {quot(x - L::of(S.c.x), S.s), quot(y - L::of(S.c.y), S.s), quot(z - L::of(S.c.z), S.s)};
      N sum = L::ratio(59, 5);
      for (const N& v : X) sum = sum + ipow(v, 4) - L::whole(5) * sqr(v);
      return sum;
    }
    case ImplicitKind::superellipsoid: {
      const N X[3] = {quot(x - L::of(S.c.x), S.a.x), quot(y - L::of(S.c.y), S.a.y), quot(z - L::of(S.c.z), S.a.z)};
      N sum = L::whole(-1);
      for (const N& v : X) sum = sum + ipow(v, S.n);
      return sum;
    }
  }
  return L::whole(0);
}

template <class T> T f_at(const Ray<T>& ray, const Implicit<T>& S, T t) {
  const Vec3<T> p = ray.o + t * ray.d;
  return implicit_value<T>(S, p.x, p.y, p.z);
}
// f and df/dt at t.
template <class T> Dual<T> df_at(const Ray<T>& ray, const Implicit<T>& S, T t) {
  const Vec3<T> p = ray.o + t * ray.d;
  return implicit_value<Dual<T>>(S, Dual<T>{p.x, ray.d.x}, Dual<T>{p.y, ray.d.y}, Dual<T>{p.z, ray.d.z});
}

// ---------------------------------------------------------------- the ball

// The ray's parameters inside the bounding ball, t0 ≥ 0 (false: it misses).
template <class T> bool ball_chord(const Ray<T>& ray, const Implicit<T>& S, T& t0, T& t1) {
  using std::sqrt;
  const Vec3<T> oc = ray.o - S.bound_c;
  const T a = dot(ray.d, ray.d), b = dot(oc, ray.d), c = dot(oc, oc) - S.bound_r * S.bound_r;
  const T disc = b * b - a * c;
  if (!(disc >= 0) || !(a > 0)) return false;
  const T s = sqrt(disc);
  t0 = (-b - s) / a;
  t1 = (-b + s) / a;
  if (!(t1 >= 0)) return false;
  t0 = std::max(t0, T(0));
  return true;
}

// A range of t that holds the whole chord whatever the rounding: |t − s| ≤
// ρ/|d| about the foot s = −oc·d/|d|², widened by 16ε of every magnitude.
template <class T> bool ball_chord_enclosed(const Ray<T>& ray, const Implicit<T>& S, T& t0, T& t1) {
  using std::sqrt;
  const T eps16 = 16 * std::numeric_limits<T>::epsilon();
  const Vec3<T> oc = ray.o - S.bound_c;
  const T dd = dot(ray.d, ray.d), len = sqrt(dd);
  if (!(dd > 0) || !std::isfinite(dd)) return false;
  const T foot = -dot(oc, ray.d) / dd;
  const T half = S.bound_r / len * (1 + eps16) + eps16 * (length(oc) / len + std::fabs(foot));
  t0 = std::max(T(0), foot - half);
  t1 = foot + half;
  return t1 >= 0 && std::isfinite(t1);
}

// A Lipschitz bound of f on the bounding ball (|∇f| ≤ λ there), from the
// shape's formula, with 2^-8 to spare for its own rounding.
template <class T> T lipschitz(const Implicit<T>& S) {
  using std::sqrt;
  const T rho = S.bound_r;
  T g = 0;
  switch (S.kind) {
    case ImplicitKind::terms: {
      const T M[3] = {std::fabs(S.bound_c.x) + rho, std::fabs(S.bound_c.y) + rho, std::fabs(S.bound_c.z) + rho};
      T G[3] = {0, 0, 0};
      for (const auto& m : S.terms) {
        const int e[3] = {m.i, m.j, m.k};
        for (int a = 0; a < 3; ++a) {
          if (e[a] == 0) continue;
          T v = std::fabs(m.coef) * T(e[a]);
          for (int b = 0; b < 3; ++b) v *= ipow(M[b], e[b] - (a == b ? 1 : 0));
          G[a] += v;
        }
      }
      g = sqrt(G[0] * G[0] + G[1] * G[1] + G[2] * G[2]);
      break;
    }
    case ImplicitKind::torus: {
      // ∇f = 4q X − 8R² X_across, |X| ≤ ρ, |q| ≤ ρ² + |R² − r²|.
      const T q = rho * rho + std::fabs(S.R * S.R - S.r * S.r);
      g = 4 * q * rho + 8 * S.R * S.R * rho;
      break;
    }
    case ImplicitKind::tanglecube: {
      const T m = rho / S.s;
      g = sqrt(T(3)) * (4 * m * m * m + 10 * m) / S.s;
      break;
    }
    case ImplicitKind::superellipsoid: {
      const T A[3] = {S.a.x, S.a.y, S.a.z};
      T sum = 0;
      for (T a : A) {
        const T v = T(S.n) * ipow(rho, S.n - 1) / ipow(a, S.n);
        sum += v * v;
      }
      g = sqrt(sum);
      break;
    }
  }
  return g * (1 + T(1) / 256);
}

// ---------------------------------------------------------------- routines

template <class T> bool opposite(T a, T b) { return (a < 0) != (b < 0); }

template <class T> std::optional<T> implicit_newton(const Ray<T>& ray, const Implicit<T>& S, long& iterations) {
  iterations = 0;
  T t0, t1;
  if (!ball_chord(ray, S, t0, t1)) return std::nullopt;
  T t = t0;
  const T eps = std::numeric_limits<T>::epsilon();
  for (int k = 0; k < 64; ++k) {
    const Dual<T> f = df_at(ray, S, t);
    ++iterations;
    if (f.v == 0) return t;
    if (f.d == 0) return std::nullopt;
    const T next = t - f.v / f.d;
    if (!std::isfinite(next) || next < 0 || next > 2 * t1) return std::nullopt;
    if (std::fabs(next - t) <= 4 * eps * std::fabs(next)) return next;
    t = next;
  }
  return std::nullopt;
}

enum class Refine { bisection, secant, regula_falsi };

template <class T>
std::optional<T> refine(const Ray<T>& ray, const Implicit<T>& S, Refine how, T a, T b, T fa, T fb, long& iterations) {
  const T eps = std::numeric_limits<T>::epsilon();
  switch (how) {
    case Refine::bisection:
      for (int k = 0; k < 200; ++k) {
        const T m = a + (b - a) / 2;
        if (!(m > a && m < b)) break;
        const T fm = f_at(ray, S, m);
        ++iterations;
        if (fm == 0) return m;
        if (opposite(fa, fm)) b = m, fb = fm;
        else a = m, fa = fm;
      }
      return a + (b - a) / 2;
    case Refine::regula_falsi: {
      T last = a;
      for (int k = 0; k < 100; ++k) {
        const T m = a - fa * (b - a) / (fb - fa);
        if (!(m >= a && m <= b)) break;
        const T fm = f_at(ray, S, m);
        ++iterations;
        if (fm == 0 || std::fabs(m - last) <= 2 * eps * std::fabs(m)) return m;
        last = m;
        if (opposite(fa, fm)) b = m, fb = fm;
        else a = m, fa = fm;
      }
      return last;
    }
    case Refine::secant: {
      T x0 = a, x1 = b, f0 = fa, f1 = fb;
      for (int k = 0; k < 50; ++k) {
        if (f1 == f0) break;
        const T x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        if (!std::isfinite(x2)) return std::nullopt;
        const T f2 = f_at(ray, S, x2);
        ++iterations;
        if (f2 == 0 || std::fabs(x2 - x1) <= 2 * eps * std::fabs(x2)) {
          if (x2 < 0) return std::nullopt;
          return x2;
        }
        x0 = x1, f0 = f1, x1 = x2, f1 = f2;
      }
      if (!(x1 >= 0)) return std::nullopt;
      return x1;
    }
  }
  return std::nullopt;
}

template <class T>
std::optional<T> implicit_march(const Ray<T>& ray, const Implicit<T>& S, int steps, Refine how, long& iterations) {
  iterations = 0;
  T t0, t1;
  if (!ball_chord(ray, S, t0, t1)) return std::nullopt;
  const T dt = (t1 - t0) / T(steps);
  T prev = t0, fprev = f_at(ray, S, t0);
  ++iterations;
  if (fprev == 0) return prev;
  for (int k = 1; k <= steps; ++k) {
    const T t = k == steps ? t1 : t0 + T(k) * dt;
    const T f = f_at(ray, S, t);
    ++iterations;
    if (f == 0) return t;
    if (opposite(fprev, f)) return refine(ray, S, how, prev, t, fprev, f, iterations);
    prev = t, fprev = f;
  }
  return std::nullopt;
}

template <class T>
std::optional<T> implicit_sphere_tracing(const Ray<T>& ray, const Implicit<T>& S, bool relaxed, long& iterations) {
  using std::sqrt;
  iterations = 0;
  T t0, t1;
  if (!ball_chord(ray, S, t0, t1)) return std::nullopt;
  const T lambda = lipschitz(S), len = length(ray.d);
  const int digits = std::numeric_limits<T>::digits;
  const T tol = S.bound_r * std::ldexp(T(1), -digits / 2);
  T t = t0, omega = relaxed ? T(1.6) : T(1), prev_r = 0, step = 0;
  for (int k = 0; k < 4096; ++k) {
    const T r = std::fabs(f_at(ray, S, t)) / lambda;  // a distance in space
    ++iterations;
    const bool fail = omega > 1 && r + prev_r < step * len;
    if (fail) {
      t -= step;  // back to the last safe point
      step = 0;
      omega = 1;
      prev_r = 0;
      continue;
    }
    if (r <= tol) return t;
    step = omega * r / len;
    prev_r = r;
    t += step;
    if (!(t <= t1)) return std::nullopt;
  }
  return std::nullopt;
}

// Sphere tracing a torus by its exact distance function, as shader code
// does: d(p) = |(|p_across| − R, p_axis)| − r, 1-Lipschitz (λ = 1); stops
// at d ≤ ρ 2^-(p/2) like the polynomial variant. Tori only.
template <class T> std::optional<T> implicit_sphere_tracing_sdf(const Ray<T>& ray, const Implicit<T>& S, long& iterations) {
  using std::sqrt;
  iterations = 0;
  T t0, t1;
  if (!ball_chord(ray, S, t0, t1)) return std::nullopt;
  const T len = length(ray.d);
  const T tol = S.bound_r * std::ldexp(T(1), -std::numeric_limits<T>::digits / 2);
  T t = t0;
  for (int k = 0; k < 4096; ++k) {
    const Vec3<T> p = (ray.o + t * ray.d) - S.c;
    const T P[3] = {p.x, p.y, p.z};
    T across = 0;
    for (int a = 0; a < 3; ++a)
      if (a != S.axis) across += P[a] * P[a];
    const T q = sqrt(across) - S.R, h = P[S.axis];
    const T dist = sqrt(q * q + h * h) - S.r;
    ++iterations;
    if (dist <= tol) return t;
    t += dist / len;
    if (!(t <= t1)) return std::nullopt;
  }
  return std::nullopt;
}

template <class T> std::optional<T> implicit_interval(const Ray<T>& ray, const Implicit<T>& S, long& iterations) {
  using I = Interval<T>;
  using D = Dual<I>;
  iterations = 0;
  T t0, t1;
  if (!ball_chord_enclosed(ray, S, t0, t1)) return std::nullopt;
  const T eps = std::numeric_limits<T>::epsilon();
  auto coord = [](T o, T d, I t) { return I{o, o} + I{d, d} * t; };
  auto eval = [&](T lo, T hi) {
    const I t{lo, hi};
    return implicit_value<D>(S, D{coord(ray.o.x, ray.d.x, t), I{ray.d.x, ray.d.x}},
                             D{coord(ray.o.y, ray.d.y, t), I{ray.d.y, ray.d.y}},
                             D{coord(ray.o.z, ray.d.z, t), I{ray.d.z, ray.d.z}});
  };
  struct Box {
    T lo, hi;
  };
  std::vector<Box> stack{{t0, t1}};
  while (!stack.empty()) {
    const Box b = stack.back();
    stack.pop_back();
    const D f = eval(b.lo, b.hi);
    ++iterations;
    if (!f.v.contains_zero()) continue;
    if (!f.d.contains_zero()) {
      // Monotone on the box: a root only where the ends' enclosures allow one.
      const I a = eval(b.lo, b.lo).v, c = eval(b.hi, b.hi).v;
      iterations += 2;
      if ((a.lo > 0 && c.lo > 0) || (a.hi < 0 && c.hi < 0)) continue;
      if ((a.hi < 0 && c.lo > 0) || (a.lo > 0 && c.hi < 0)) {
        // Exactly one root, and every box before this one is empty: point
        // bisection inside it (its signs may err by rounding, its answer
        // stays in the box).
        T lo = b.lo, hi = b.hi;
        const bool rising = a.hi < 0;
        for (int k = 0; k < 200; ++k) {
          const T m = lo + (hi - lo) / 2;
          if (!(m > lo && m < hi)) break;
          const T fm = f_at(ray, S, m);
          ++iterations;
          if (fm == 0) return m;
          if ((fm < 0) == rising) lo = m;
          else hi = m;
        }
        return lo + (hi - lo) / 2;
      }
    }
    const T mid = b.lo + (b.hi - b.lo) / 2;
    const bool narrow = !(mid > b.lo && mid < b.hi) || b.hi - b.lo <= 4 * eps * std::max(std::fabs(b.lo), std::fabs(b.hi));
    if (narrow || iterations > 20000) return mid;  // the earliest box that may hold a root
    stack.push_back({mid, b.hi});
    stack.push_back({b.lo, mid});
  }
  return std::nullopt;
}

// ---------------------------------------------------------------- closed form

template <class T> bool near_zero(T x) { return x > T(-1e-9) && x < T(1e-9); }

// c[0] + c[1] x + c[2] x² = 0 (c[2] ≠ 0).
template <class T> int solve_quadratic(const T c[3], T s[2]) {
  using std::sqrt;
  const T p = c[1] / (2 * c[2]), q = c[0] / c[2];
  const T D = p * p - q;
  if (near_zero(D)) {
    s[0] = -p;
    return 1;
  }
  if (D < 0) return 0;
  const T r = sqrt(D);
  s[0] = r - p;
  s[1] = -r - p;
  return 2;
}

template <class T> int solve_cubic(const T c[4], T s[3]) {
  using std::sqrt, std::cbrt, std::acos, std::cos;
  const T A = c[2] / c[3], B = c[1] / c[3], C = c[0] / c[3];
  const T A2 = A * A;
  const T p = T(1) / 3 * (-T(1) / 3 * A2 + B);
  const T q = T(1) / 2 * (T(2) / 27 * A * A2 - T(1) / 3 * A * B + C);
  const T p3 = p * p * p;
  const T D = q * q + p3;
  int n;
  if (near_zero(D)) {
    if (near_zero(q)) {
      s[0] = 0;
      n = 1;
    } else {
      const T u = cbrt(-q);
      s[0] = 2 * u;
      s[1] = -u;
      n = 2;
    }
  } else if (D < 0) {
    const T pi = T(3.14159265358979323846264338327950288L);
    const T phi = T(1) / 3 * acos(-q / sqrt(-p3));
    const T t = 2 * sqrt(-p);
    s[0] = t * cos(phi);
    s[1] = -t * cos(phi + pi / 3);
    s[2] = -t * cos(phi - pi / 3);
    n = 3;
  } else {
    const T r = sqrt(D);
    s[0] = cbrt(r - q) - cbrt(r + q);
    n = 1;
  }
  for (int i = 0; i < n; ++i) s[i] -= A / 3;
  return n;
}

template <class T> int solve_quartic(const T c[5], T s[4]) {
  using std::sqrt;
  const T A = c[3] / c[4], B = c[2] / c[4], C = c[1] / c[4], D = c[0] / c[4];
  const T A2 = A * A;
  const T p = -T(3) / 8 * A2 + B;
  const T q = T(1) / 8 * A2 * A - T(1) / 2 * A * B + C;
  const T r = -T(3) / 256 * A2 * A2 + T(1) / 16 * A2 * B - T(1) / 4 * A * C + D;
  int n;
  if (near_zero(r)) {
    const T k[4] = {q, p, 0, 1};
    n = solve_cubic(k, s);
    s[n++] = 0;
  } else {
    const T k[4] = {T(1) / 2 * r * p - T(1) / 8 * q * q, -r, -T(1) / 2 * p, 1};
    solve_cubic(k, s);
    const T z = s[0];
    T u = z * z - r, v = 2 * z - p;
    if (near_zero(u)) u = 0;
    else if (u > 0) u = sqrt(u);
    else return 0;
    if (near_zero(v)) v = 0;
    else if (v > 0) v = sqrt(v);
    else return 0;
    const T k1[3] = {z - u, q < 0 ? -v : v, 1};
    n = solve_quadratic(k1, s);
    const T k2[3] = {z + u, q < 0 ? v : -v, 1};
    n += solve_quadratic(k2, s + n);
  }
  for (int i = 0; i < n; ++i) s[i] -= A / 4;
  return n;
}

// p(t) = f(o + t d) expanded in T, lowest first (the torus by its usual
// coefficients, the rest by products of the linear coordinates).
template <class T> std::vector<T> implicit_coefficients(const Ray<T>& ray, const Implicit<T>& S) {
  using P = std::vector<T>;
  auto mul = [](const P& a, const P& b) {
    P r(a.size() + b.size() - 1, T(0));
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
    return r;
  };
  auto add_to = [](P& a, const P& b, T s) {
    if (a.size() < b.size()) a.resize(b.size(), T(0));
    for (std::size_t i = 0; i < b.size(); ++i) a[i] += s * b[i];
  };
  auto pw = [&](const P& x, int n) {
    P r{T(1)};
    for (int i = 0; i < n; ++i) r = mul(r, x);
    return r;
  };
  const Vec3<T> oc = ray.o - S.c;
  const T O[3] = {oc.x, oc.y, oc.z}, Dv[3] = {ray.d.x, ray.d.y, ray.d.z};
  P p;
  switch (S.kind) {
    case ImplicitKind::terms: {
      const T Oa[3] = {ray.o.x, ray.o.y, ray.o.z};
      for (const auto& m : S.terms)
        add_to(p, mul(mul(pw(P{Oa[0], Dv[0]}, m.i), pw(P{Oa[1], Dv[1]}, m.j)), pw(P{Oa[2], Dv[2]}, m.k)), m.coef);
      break;
    }
    case ImplicitKind::torus: {
      const T m = dot(ray.d, ray.d), n = dot(oc, ray.d), k = dot(oc, oc) + (S.R * S.R - S.r * S.r);
      T dd = 0, od = 0, oo = 0;
      for (int a = 0; a < 3; ++a)
        if (a != S.axis) dd += Dv[a] * Dv[a], od += O[a] * Dv[a], oo += O[a] * O[a];
      const T R2 = 4 * S.R * S.R;
      p = {k * k - R2 * oo, 4 * n * k - 2 * R2 * od, 2 * m * k + 4 * n * n - R2 * dd, 4 * m * n, m * m};
      break;
    }
    case ImplicitKind::tanglecube: {
      p = {T(59) / T(5)};
      for (int a = 0; a < 3; ++a) {
        const P X{O[a] / S.s, Dv[a] / S.s}, X2 = mul(X, X);
        add_to(p, mul(X2, X2), T(1));
        add_to(p, X2, T(-5));
      }
      break;
    }
    case ImplicitKind::superellipsoid: {
      const T A[3] = {S.a.x, S.a.y, S.a.z};
      p = {T(-1)};
      for (int a = 0; a < 3; ++a) add_to(p, pw(P{O[a] / A[a], Dv[a] / A[a]}, S.n), T(1));
      break;
    }
  }
  while (p.size() > 1 && p.back() == 0) p.pop_back();
  return p;
}

// The first root t ≥ 0 of the expanded p by the closed forms, with the
// direction normalised first and t scaled back (as ray-torus code does:
// the guards are absolute); nullopt also when the degree is above 4 (the
// caller says: not applicable).
template <class T> std::optional<T> implicit_closed_form(const Ray<T>& ray, const Implicit<T>& S) {
  const T len = length(ray.d);
  const Ray<T> unit{ray.o, (T(1) / len) * ray.d};
  const std::vector<T> p = implicit_coefficients(unit, S);
  T s[4];
  int n = 0;
  switch (p.size()) {
    case 2: s[0] = -p[0] / p[1], n = 1; break;
    case 3: n = solve_quadratic(p.data(), s); break;
    case 4: n = solve_cubic(p.data(), s); break;
    case 5: n = solve_quartic(p.data(), s); break;
    default: return std::nullopt;
  }
  std::optional<T> best;
  for (int i = 0; i < n; ++i)
    if (s[i] >= 0 && std::isfinite(s[i]) && (!best || s[i] < *best)) best = s[i];
  if (best) *best /= len;
  return best;
}

}  // namespace graze::fp
