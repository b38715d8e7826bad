/* examples/c-plugin/plugin.c — a graze plugin in C: a renderer's sphere test
 * and its triangle-mesh test, as a user's own code would be, for f32 and f64.
 *
 * Both happen to be the textbook formulas graze has built in
 * (sphere/textbook, mesh/moller-trumbore), written here independently, so
 * that the package test can check the ABI to the bit: the plugin's figures
 * must equal the built-in routines' on the same cases. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <graze/plugin.h>

/* The roots of the sphere's quadratic. By default the textbook formula; built
 * with -DGRAZE_EXAMPLE_FIXED, the fix a renderer's author would make after an
 * audit (graze's README shows the two campaigns compared with --baseline):
 * the discriminant from the distance of the line to the centre, Δ/4 =
 * a (r² − |f − (b'/a) d|²) with b' = d·f, which does not cancel for a small
 * or far sphere, and the roots without cancellation, q = −(b' + sign(b')√(Δ/4)),
 * t = q/a and c/q (Haines et al., Ray Tracing Gems, chapter 7). */
#ifndef GRAZE_EXAMPLE_FIXED
#define SPHERE_DESCRIPTION "my renderer's sphere: textbook quadratic"
#define SPHERE_ROOTS(T, S)                                                                           \
    const T disc = b * b - (T)4 * a * c;                                                             \
    if (disc < 0) return GRAZE_MISS;                                                                 \
    if (disc == 0) {                                                                                 \
      const T x = -b / ((T)2 * a);                                                                   \
      if (x >= 0) { *t = x; return GRAZE_HIT; }                                                      \
      return GRAZE_MISS;                                                                             \
    }                                                                                                \
    const T s = sqrt_##S(disc);                                                                      \
    return first_nonnegative_##S((-b - s) / ((T)2 * a), (-b + s) / ((T)2 * a), t);
#else
#define SPHERE_DESCRIPTION "my renderer's sphere, fixed: geometric discriminant, roots without cancellation"
#define SPHERE_ROOTS(T, S)                                                                           \
    const T h = b / (T)2; /* b' = d·f */                                                             \
    const T l[3] = {f[0] - (h / a) * d[0], f[1] - (h / a) * d[1], f[2] - (h / a) * d[2]};           \
    const T disc = a * (r * r - (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]));                          \
    if (disc < 0) return GRAZE_MISS;                                                                 \
    const T s = sqrt_##S(disc);                                                                      \
    const T q = -(h + (h >= 0 ? s : -s));                                                            \
    if (q == 0) {                                                                                    \
      const T x = -h / a;                                                                            \
      if (x >= 0) { *t = x; return GRAZE_HIT; }                                                      \
      return GRAZE_MISS;                                                                             \
    }                                                                                                \
    return first_nonnegative_##S(q / a, c / q, t);
#endif

/* One definition per scalar type T (suffix S). */
#define GRAZE_EXAMPLE_ROUTINES(T, S)                                                                    \
  static int first_nonnegative_##S(T x, T y, T *t) {                                                 \
    const T lo = x <= y ? x : y, hi = x <= y ? y : x;                                                \
    if (lo >= 0) { *t = lo; return GRAZE_HIT; }                                                      \
    if (hi >= 0) { *t = hi; return GRAZE_HIT; }                                                      \
    return GRAZE_MISS;                                                                               \
  }                                                                                                  \
  /* a = d·d, b = 2 d·f, c = f·f − r², f = o − centre; Δ = b² − 4ac; (−b ± √Δ) / 2a. */              \
  static int sphere_##S(const T *o, const T *d, const T *ctr, T r, T *t) {                           \
    const T f[3] = {o[0] - ctr[0], o[1] - ctr[1], o[2] - ctr[2]};                                    \
    const T a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];                                             \
    const T b = (T)2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]);                                     \
    const T c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;                                     \
    if (a == 0) {                                                                                    \
      if (b == 0) return GRAZE_MISS;                                                                 \
      const T x = -c / b;                                                                            \
      if (x >= 0) { *t = x; return GRAZE_HIT; }                                                      \
      return GRAZE_MISS;                                                                             \
    }                                                                                                \
    SPHERE_ROOTS(T, S)                                                                               \
  }                                                                                                  \
  /* Möller–Trumbore, det = 0 only rejected. */                                                      \
  static int triangle_##S(const T *o, const T *d, const T *v0, const T *v1, const T *v2, T *t) {     \
    const T e1[3] = {v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]};                                   \
    const T e2[3] = {v2[0] - v0[0], v2[1] - v0[1], v2[2] - v0[2]};                                   \
    const T p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]}; \
    const T det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];                                         \
    if (det == 0) return GRAZE_MISS;                                                                 \
    const T inv = (T)1 / det;                                                                        \
    const T s[3] = {o[0] - v0[0], o[1] - v0[1], o[2] - v0[2]};                                       \
    const T u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;                                     \
    if (u < 0 || u > 1) return GRAZE_MISS;                                                           \
    const T q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]}; \
    const T w = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) * inv;                                     \
    if (w < 0 || u + w > 1) return GRAZE_MISS;                                                       \
    const T x = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv;                                  \
    if (!(x >= 0)) return GRAZE_MISS;                                                                \
    *t = x;                                                                                          \
    return GRAZE_HIT;                                                                                \
  }                                                                                                  \
  /* The mesh: a copy, prepared once per mesh (a renderer would build its BVH here). */             \
  typedef struct { T *v; long long *tri; int nt; } mesh_##S;                                       \
  static void *prepare_##S(const T *v, int nv, const long long *tri, int nt) {                      \
    mesh_##S *m = malloc(sizeof *m);                                                                 \
    m->v = malloc(sizeof(T) * 3 * (size_t)nv + 1);                                                   \
    memcpy(m->v, v, sizeof(T) * 3 * (size_t)nv);                                                     \
    m->tri = malloc(sizeof(long long) * 3 * (size_t)nt + 1);                                         \
    memcpy(m->tri, tri, sizeof(long long) * 3 * (size_t)nt);                                         \
    m->nt = nt;                                                                                      \
    return m;                                                                                        \
  }                                                                                                  \
  static int intersect_##S(void *h, const T *o, const T *d, T *t, int *first, int *hits, int max_hits, \
                           int *count) {                                                             \
    const mesh_##S *m = h;                                                                           \
    int hit = 0;                                                                                     \
    *count = 0;                                                                                      \
    for (int i = 0; i < m->nt; ++i) {                                                                \
      T x;                                                                                           \
      const long long *k = m->tri + 3 * i;                                                           \
      if (triangle_##S(o, d, m->v + 3 * k[0], m->v + 3 * k[1], m->v + 3 * k[2], &x) != GRAZE_HIT) continue; \
      if (*count < max_hits) hits[(*count)++] = i;                                                   \
      if (!hit || x < *t) { *t = x; *first = i; }                                                    \
      hit = 1;                                                                                       \
    }                                                                                                \
    return hit ? GRAZE_HIT : GRAZE_MISS;                                                             \
  }

static float sqrt_f32(float x) { return sqrtf(x); }
static double sqrt_f64(double x) { return sqrt(x); }
GRAZE_EXAMPLE_ROUTINES(float, f32)
GRAZE_EXAMPLE_ROUTINES(double, f64)

static void release(void *h) {
  mesh_f64 *m = h; /* the same layout for both types: three pointers and an int */
  free(m->v);
  free(m->tri);
  free(m);
}

#define SPHERE(S, TYPE) {"textbook", "sphere", TYPE, SPHERE_DESCRIPTION, GRAZE_THREAD_SAFE, \
                          (graze_function)sphere_##S, 0, 0, 0}
#define MESH(S, TYPE) {"mt", "mesh", TYPE, "my renderer's mesh: Moller-Trumbore over every triangle",               \
                        GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS, 0, (graze_function)prepare_##S,                    \
                        (graze_function)intersect_##S, (graze_function)release}
static const graze_routine routines[] = {SPHERE(f32, GRAZE_F32), SPHERE(f64, GRAZE_F64), MESH(f32, GRAZE_F32),
                                         MESH(f64, GRAZE_F64)};

__attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi, graze_plugin *out) {
  if (host_abi != GRAZE_PLUGIN_ABI) return 1;
  out->abi = GRAZE_PLUGIN_ABI;
  out->name = "example_c";
  out->routines = routines;
  out->count = (int)(sizeof routines / sizeof routines[0]);
  return 0;
}
