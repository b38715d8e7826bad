/* tests/plugins/faulty.c — a plugin whose routines misbehave on purpose, for
 * the isolation tests: a textbook sphere test that segfaults on one case in
 * a thousand, one that never returns on one case in five hundred, and one
 * that sets FTZ and DAZ (as Embree asks for) on one case in ten, and one
 * that prints 100 KB to stdout (more than a pipe holds, as a library's
 * warnings do) on one case in a hundred, and one that calls exit(3) on
 * crashy's cases (a death that flushes nothing). Which cases
 * is a hash of the inputs' bits, so a replay reproduces it. */
#include <math.h>
#include <stdlib.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <xmmintrin.h>

#include "graze/plugin.h"

static uint64_t hash(const double *o, const double *d) {
  uint64_t h = 1469598103934665603ull, u;
  for (int i = 0; i < 3; ++i) {
    memcpy(&u, &o[i], 8);
    h = (h ^ u) * 1099511628211ull;
    memcpy(&u, &d[i], 8);
    h = (h ^ u) * 1099511628211ull;
  }
  return h ^ (h >> 29);
}

static int textbook(const double *o, const double *d, const double *c, double r, double *t) {
  const double f[3] = {o[0] - c[0], o[1] - c[1], o[2] - c[2]};
  const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double b = 2 * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]);
  const double cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
  const double disc = b * b - 4 * a * cc;
  if (disc < 0) return GRAZE_MISS;
  const double s = sqrt(disc), t0 = (-b - s) / (2 * a), t1 = (-b + s) / (2 * a);
  if (t0 >= 0) {
    *t = t0;
    return GRAZE_HIT;
  }
  if (t1 >= 0) {
    *t = t1;
    return GRAZE_HIT;
  }
  return GRAZE_MISS;
}

static int crashy(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 1000 == 7) {
    volatile int *null = 0;
    *null = 1; /* SIGSEGV */
  }
  return textbook(o, d, c, r, t);
}

static int hangs(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 500 == 3)
    for (volatile int spin = 0;; ++spin) {
    }
  return textbook(o, d, c, r, t);
}

static int sets_ftz(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 10 == 0) _mm_setcsr(_mm_getcsr() | 0x8040u); /* FTZ and DAZ */
  return textbook(o, d, c, r, t);
}

static int chatty(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 100 == 5) {
    static char line[1024];
    memset(line, 'x', sizeof line - 1);
    line[sizeof line - 2] = '\n';
    for (int i = 0; i < 100; ++i) fputs(line, stdout);
    fflush(stdout);
    (void)!write(1, "faulty: chatter\n", 16);
  }
  return textbook(o, d, c, r, t);
}

static int exits(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 1000 == 7) exit(3);
  return textbook(o, d, c, r, t);
}

static const graze_routine routines[] = {
    {"crashy", "sphere", GRAZE_F64, "textbook; SIGSEGV on one case in 1000", 0, (graze_function)crashy, 0, 0, 0},
    {"hangs", "sphere", GRAZE_F64, "textbook; never returns on one case in 500", 0, (graze_function)hangs, 0, 0, 0},
    {"ftz", "sphere", GRAZE_F64, "textbook; sets FTZ and DAZ on one case in 10", 0, (graze_function)sets_ftz, 0, 0, 0},
    {"chatty", "sphere", GRAZE_F64, "textbook; prints 100 KB to stdout on one case in 100", 0, (graze_function)chatty, 0, 0, 0},
    {"exits", "sphere", GRAZE_F64, "textbook; exit(3) on crashy's cases", 0, (graze_function)exits, 0, 0, 0},
};

__attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi, graze_plugin *out) {
  if (host_abi != GRAZE_PLUGIN_ABI) return 1;
  out->abi = GRAZE_PLUGIN_ABI;
  out->name = "faulty";
  out->routines = routines;
  out->count = 5;
  return 0;
}
