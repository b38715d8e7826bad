/* tests/plugins/torus.c — an implicit-surface plugin as a renderer would
 * write one for tori only: a march of 256 steps over the bounding sphere's
 * chord (radius 1.0625 (R + r)), the first sign change bisected. Any other
 * shape is GRAZE_NOT_APPLICABLE. For the plugin tests of the implicit ABI. */
#include <math.h>

#include "graze/plugin.h"

static double f(const double *p, const double *prm) {
  const int axis = (int)prm[3];
  const double R = prm[4], r = prm[5];
  const double X[3] = {p[0] - prm[0], p[1] - prm[1], p[2] - prm[2]};
  const double q = X[0] * X[0] + X[1] * X[1] + X[2] * X[2] + (R * R - r * r);
  double across = 0;
  for (int a = 0; a < 3; ++a)
    if (a != axis) across += X[a] * X[a];
  return q * q - 4 * R * R * across;
}

static double f_at(const double *o, const double *d, const double *prm, double t) {
  const double p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
  return f(p, prm);
}

static int march(const double *o, const double *d, int shape, const double *prm, int count, double *t) {
  (void)count;
  if (shape != GRAZE_IMPLICIT_TORUS) return GRAZE_NOT_APPLICABLE;
  const double rho = 1.0625 * (prm[4] + prm[5]);
  const double oc[3] = {o[0] - prm[0], o[1] - prm[1], o[2] - prm[2]};
  const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
  const double c = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - rho * rho;
  const double disc = b * b - a * c;
  if (disc < 0) return GRAZE_MISS;
  double t0 = (-b - sqrt(disc)) / a, t1 = (-b + sqrt(disc)) / a;
  if (t1 < 0) return GRAZE_MISS;
  if (t0 < 0) t0 = 0;
  double lo = t0, flo = f_at(o, d, prm, lo);
  for (int k = 1; k <= 256; ++k) {
    const double hi = t0 + (t1 - t0) * k / 256, fhi = f_at(o, d, prm, hi);
    if ((flo < 0) != (fhi < 0) || fhi == 0) {
      double x = lo, y = hi;
      for (int i = 0; i < 200; ++i) {
        const double m = x + (y - x) / 2;
        if (!(m > x && m < y)) break;
        if ((f_at(o, d, prm, m) < 0) == (flo < 0)) x = m;
        else y = m;
      }
      *t = x + (y - x) / 2;
      return GRAZE_HIT;
    }
    lo = hi, flo = fhi;
  }
  return GRAZE_MISS;
}

static const graze_routine routines[] = {
    {"march", "implicit", GRAZE_F64, "tori only: a march of 256 steps, bisected", GRAZE_THREAD_SAFE,
     (graze_function)march, 0, 0, 0},
};

__attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi, graze_plugin *out) {
  if (host_abi != GRAZE_PLUGIN_ABI) return 1;
  out->abi = GRAZE_PLUGIN_ABI;
  out->name = "torus";
  out->routines = routines;
  out->count = 1;
  return 0;
}
