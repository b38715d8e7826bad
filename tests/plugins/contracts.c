/* tests/plugins/contracts.c — routines that state contracts (GRAZE_NO_INSIDE,
 * GRAZE_PARITY) and the same routines without them, for the judgement's
 * tests: a textbook sphere test that answers nothing from inside the sphere
 * (as Bullet's rayTest does), and a Möller–Trumbore enumeration of every
 * triangle a ray meets, edges included (as an all-hits API does); and a
 * sphere test with a working range (|o_k|, |d_k| <= 2^20, as Embree's
 * ray.valid() has one) that answers GRAZE_OUTSIDE_RANGE beyond it; and the
 * box family's slab test through the ABI, as an interval and as a
 * first-surface ray cast; and the enumeration culling back faces, stated
 * (GRAZE_CULL_BACK) and unstated, over a mesh and on a triangle. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "graze/plugin.h"

static int outside_only(const double *o, const double *d, const double *c, double r, double *t) {
  const double f[3] = {o[0] - c[0], o[1] - c[1], o[2] - c[2]};
  const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double b = 2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]);
  const double cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
  if (cc < 0) return GRAZE_MISS; /* from inside: nothing, by design */
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return GRAZE_MISS;
  const double t0 = (-b - sqrt(disc)) / (2 * a);
  if (t0 < 0) return GRAZE_MISS;
  *t = t0;
  return GRAZE_HIT;
}

static int bounded(const double *o, const double *d, const double *c, double r, double *t) {
  for (int k = 0; k < 3; ++k)
    if (!(fabs(o[k]) <= 0x1p20 && fabs(d[k]) <= 0x1p20)) return GRAZE_OUTSIDE_RANGE;
  return outside_only(o, d, c, r, t);
}

typedef struct {
  double *v;
  long long *tri;
  int nt;
} mesh;

static void *prepare(const double *v, int nv, const long long *tri, int nt) {
  mesh *m = malloc(sizeof *m);
  m->v = malloc(sizeof(double) * 3 * (size_t)nv);
  memcpy(m->v, v, sizeof(double) * 3 * (size_t)nv);
  m->tri = malloc(sizeof(long long) * 3 * (size_t)nt);
  memcpy(m->tri, tri, sizeof(long long) * 3 * (size_t)nt);
  m->nt = nt;
  return m;
}

static void sub3(const double *a, const double *b, double *o) {
  o[0] = a[0] - b[0], o[1] = a[1] - b[1], o[2] = a[2] - b[2];
}
static void cross3(const double *a, const double *b, double *o) {
  o[0] = a[1] * b[2] - a[2] * b[1], o[1] = a[2] * b[0] - a[0] * b[2], o[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Möller–Trumbore's det = e1·(d × e2) = −d·((p1 − p0) × (p2 − p0)): a front
 * face (met against its normal) has det > 0; culling drops det <= 0. */
static int hits_of(const mesh *m, int cull, const double *o, const double *d, double *t, int *triangle, int *hits,
                   int max_hits, int *hit_count) {
  int found = 0;
  *hit_count = 0;
  for (int i = 0; i < m->nt; ++i) {
    const double *p0 = m->v + 3 * m->tri[3 * i], *p1 = m->v + 3 * m->tri[3 * i + 1], *p2 = m->v + 3 * m->tri[3 * i + 2];
    double e1[3], e2[3], p[3], s[3], q[3];
    sub3(p1, p0, e1);
    sub3(p2, p0, e2);
    cross3(d, e2, p);
    const double det = dot3(e1, p);
    if (det == 0 || (cull && det < 0)) continue;
    sub3(o, p0, s);
    const double u = dot3(s, p) / det;
    if (u < 0 || u > 1) continue;
    cross3(s, e1, q);
    const double v = dot3(d, q) / det;
    if (v < 0 || u + v > 1) continue;
    const double tt = dot3(e2, q) / det;
    if (tt < 0) continue;
    if (*hit_count < max_hits) hits[(*hit_count)++] = i;
    if (!found || tt < *t) *t = tt, *triangle = i;
    found = 1;
  }
  return found;
}

static int all_hits(void *h, const double *o, const double *d, double *t, int *triangle, int *hits, int max_hits,
                    int *hit_count) {
  return hits_of(h, 0, o, d, t, triangle, hits, max_hits, hit_count);
}
static int front_hits(void *h, const double *o, const double *d, double *t, int *triangle, int *hits, int max_hits,
                      int *hit_count) {
  return hits_of(h, 1, o, d, t, triangle, hits, max_hits, hit_count);
}
static int front_triangle(const double *o, const double *d, const double *v, int count, double *t) {
  if (count != 3) return GRAZE_NOT_APPLICABLE;
  const long long tri[3] = {0, 1, 2};
  const mesh m = {(double *)v, (long long *)tri, 1};
  int triangle, hit, n;
  return hits_of(&m, 1, o, d, t, &triangle, &hit, 1, &n);
}

static void release(void *h) {
  mesh *m = h;
  free(m->v);
  free(m->tri);
  free(m);
}

/* The box family through the ABI: graze's box/slab-naive written in C, the
 * same operations in the same order (std::max(a, b) is a < b ? b : a), so
 * that its figures must be the built-in's bit for bit; and the same answer
 * as a first-surface ray cast (the entry, or the exit from inside). */
static int slab_interval(const double *o, const double *d, const double *lo, const double *hi, double *t0,
                         double *t1) {
  double a0 = -INFINITY, a1 = INFINITY;
  for (int i = 0; i < 3; ++i) {
    double a = (lo[i] - o[i]) / d[i], c = (hi[i] - o[i]) / d[i];
    if (a > c) {
      const double x = a;
      a = c;
      c = x;
    }
    a0 = a0 < a ? a : a0;
    a1 = c < a1 ? c : a1;
  }
  if (!(a1 >= a0) || !(a1 >= 0)) return GRAZE_MISS;
  *t1 = a1;
  if (a0 <= 0) {
    *t0 = 0;
    return GRAZE_INSIDE;
  }
  *t0 = a0;
  return GRAZE_HIT;
}
static int slab_first(const double *o, const double *d, const double *lo, const double *hi, double *t0, double *t1) {
  const int k = slab_interval(o, d, lo, hi, t0, t1);
  if (k == GRAZE_INSIDE) *t0 = *t1;
  return k == GRAZE_MISS ? GRAZE_MISS : GRAZE_HIT;
}

static const graze_routine routines[] = {
    {"slab", "box", GRAZE_F64, "box/slab-naive in C through the ABI", 0, (graze_function)slab_interval, 0, 0, 0},
    {"slab-first", "box", GRAZE_F64, "the same as a first-surface ray cast (GRAZE_FIRST_SURFACE)", GRAZE_FIRST_SURFACE,
     (graze_function)slab_first, 0, 0, 0},
    {"outside-only", "sphere", GRAZE_F64, "textbook; nothing from inside, and says so (GRAZE_NO_INSIDE)", GRAZE_NO_INSIDE,
     (graze_function)outside_only, 0, 0, 0},
    {"outside-only-unstated", "sphere", GRAZE_F64, "textbook; nothing from inside, unstated", 0,
     (graze_function)outside_only, 0, 0, 0},
    {"bounded", "sphere", GRAZE_F64, "textbook; rays with a |component| > 2^20 outside its range", 0,
     (graze_function)bounded, 0, 0, 0},
    {"all-hits", "mesh", GRAZE_F64, "Moller-Trumbore over every triangle, edges included: an enumeration",
     GRAZE_REPORTS_HITS, 0, (graze_function)prepare, (graze_function)all_hits, (graze_function)release},
    {"all-hits-parity", "mesh", GRAZE_F64, "the same, claiming parity (GRAZE_PARITY)", GRAZE_REPORTS_HITS | GRAZE_PARITY,
     0, (graze_function)prepare, (graze_function)all_hits, (graze_function)release},
    {"front-hits", "mesh", GRAZE_F64, "the enumeration culling back faces, and saying so (GRAZE_CULL_BACK)",
     GRAZE_REPORTS_HITS | GRAZE_CULL_BACK, 0, (graze_function)prepare, (graze_function)front_hits,
     (graze_function)release},
    {"front-hits-unstated", "mesh", GRAZE_F64, "the same, culling unstated", GRAZE_REPORTS_HITS, 0,
     (graze_function)prepare, (graze_function)front_hits, (graze_function)release},
    {"front-triangle", "polygon", GRAZE_F64, "the same on a polygon of three vertices (GRAZE_CULL_BACK)",
     GRAZE_CULL_BACK, (graze_function)front_triangle, 0, 0, 0},
};

__attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi, graze_plugin *out) {
  if (host_abi != GRAZE_PLUGIN_ABI) return 1;
  out->abi = GRAZE_PLUGIN_ABI;
  out->name = "contracts";
  out->routines = routines;
  out->count = (int)(sizeof routines / sizeof routines[0]);
  return 0;
}
