// examples/cpp-plugin/plugin.cpp — a graze plugin in C++ with the helper
// header: one function template per routine, registered for f32, f64 and f80
// at once. The plane test is the textbook formula (graze has it built in as
// plane/textbook), the sphere test the geometric one, both written here
// independently; the package test checks the plane's figures against graze's
// own, to the bit.
#include <cmath>

#include <graze/plugin.hpp>

// t = −(n·o + d) / n·u; n·u = 0 is parallel.
template <class T>
int plane_textbook(const T* o, const T* u, const T* p, T* t) {
  const T D = p[0] * u[0] + p[1] * u[1] + p[2] * u[2];
  if (D == T(0)) return GRAZE_MISS;
  const T x = -((p[0] * o[0] + p[1] * o[1] + p[2] * o[2]) + p[3]) / D;
  if (!(x >= T(0))) return GRAZE_MISS;
  *t = x;
  return GRAZE_HIT;
}

// Δ/4a = r² − |f − (f·d̂)d̂|², computed as (r − |v|)(r + |v|): the geometric
// discriminant of Ray Tracing Gems ch. 7, then the stable roots.
template <class T>
int sphere_geometric(const T* o, const T* d, const T* c, T r, T* t) {
  using std::sqrt;
  const T f[3] = {o[0] - c[0], o[1] - c[1], o[2] - c[2]};
  const T a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const T hb = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
  const T k = hb / a;
  const T v[3] = {f[0] - k * d[0], f[1] - k * d[1], f[2] - k * d[2]};
  const T len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const T disc = a * (r - len) * (r + len);
  if (disc < T(0)) return GRAZE_MISS;
  const T q = -(hb + std::copysign(sqrt(disc), hb));
  const T c0 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
  T t0 = c0 / q, t1 = q / a;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 >= T(0)) return *t = t0, GRAZE_HIT;
  if (t1 >= T(0)) return *t = t1, GRAZE_HIT;
  return GRAZE_MISS;
}

GRAZE_PLUGIN("example_cpp") {
  table.plane("textbook", "my engine's plane test",
              [](const auto* o, const auto* u, const auto* p, auto* t) { return plane_textbook(o, u, p, t); },
              GRAZE_THREAD_SAFE);
  table.sphere("geometric", "my engine's sphere test, geometric discriminant",
               [](const auto* o, const auto* d, const auto* c, auto r, auto* t) { return sphere_geometric(o, d, c, r, t); },
               GRAZE_THREAD_SAFE);
}
