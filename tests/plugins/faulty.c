/* tests/plugins/faulty.c — a plugin whose routines misbehave on purpose, for
 * the isolation tests: a textbook sphere test that segfaults on one case in
 * a thousand, one that never returns on one case in five hundred, and one
 * that sets FTZ and DAZ (as Embree asks for) on one case in ten, and one
 * that prints 100 KB to stdout (more than a pipe holds, as a library's
 * warnings do) on one case in a hundred, and one that calls exit(3) on
 * crashy's cases (a death that flushes nothing). And the ways real
 * libraries and runtimes treat a process as their own, each on crashy's
 * cases unless said: one that forks a helper whose exec fails and falls
 * through (on one case in 100), one that installs its own SIGSEGV handler
 * (a crash reporter that re-raises) and one that resets it to the default
 * before crashing, one that handles its own SIGSEGV and recovers (on one
 * case in 100: no fault), one that arms alarm(1) and handles no SIGALRM,
 * one that starts a sleeping helper process and then segfaults, one that
 * writes into graze's answer channel (fd 4), and one whose description
 * holds terminal escapes and a forged line; and one that spins for 20 µs a
 * call before answering (its cost known from below). Which cases
 * is a hash of the inputs' bits, so a replay reproduces it. */
#define _GNU_SOURCE
#include <math.h>
#include <setjmp.h>
#include <time.h>
#include <signal.h>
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

static int picked(const double *o, const double *d) { return hash(o, d) % 1000 == 7; }

static void crash(void) {
  volatile int *null = 0;
  *null = 1; /* SIGSEGV */
}

static int forks(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 100 == 11 && fork() == 0) {
    char *const argv[] = {"graze-no-such-helper", 0};
    execv("/nonexistent/graze-no-such-helper", argv);
    /* the exec failed: the child falls through into its caller, as a
       library that spawns helpers carelessly does */
  }
  return textbook(o, d, c, r, t);
}

static void reporter(int sig) {
  static const char msg[] = "faulty: crash reporter\n";
  (void)!write(2, msg, sizeof msg - 1);
  signal(sig, SIG_DFL);
  raise(sig);
}

static int own_handler(const double *o, const double *d, const double *c, double r, double *t) {
  static int installed;
  if (!installed) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = reporter;
    sigaction(SIGSEGV, &sa, 0);
    installed = 1;
  }
  if (picked(o, d)) crash();
  return textbook(o, d, c, r, t);
}

static int resets_handler(const double *o, const double *d, const double *c, double r, double *t) {
  signal(SIGSEGV, SIG_DFL);
  if (picked(o, d)) crash();
  return textbook(o, d, c, r, t);
}

static sigjmp_buf recover_at;
static void recover(int sig) {
  (void)sig;
  siglongjmp(recover_at, 1);
}

static int recovers(const double *o, const double *d, const double *c, double r, double *t) {
  if (hash(o, d) % 100 == 5) {
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = recover;
    sigaction(SIGSEGV, &sa, &old);
    if (sigsetjmp(recover_at, 1) == 0) crash(); /* a probe that faults, handled */
    sigaction(SIGSEGV, &old, 0);
  }
  return textbook(o, d, c, r, t);
}

static int alarms(const double *o, const double *d, const double *c, double r, double *t) {
  if (picked(o, d)) alarm(1);
  return textbook(o, d, c, r, t);
}

static int helper(const double *o, const double *d, const double *c, double r, double *t) {
  if (picked(o, d)) {
    if (fork() == 0) {
      sleep(30);
      _exit(0);
    }
    crash();
  }
  return textbook(o, d, c, r, t);
}

static int writes_pipe(const double *o, const double *d, const double *c, double r, double *t) {
  if (picked(o, d)) {
    static const char junk[] = "faulty: hello, answer channel\n";
    (void)!write(4, junk, sizeof junk - 1);
  }
  return textbook(o, d, c, r, t);
}

/* Textbook, after spinning for 20 µs (CLOCK_MONOTONIC): a routine whose
 * cost is known from below, for the test that workers time their calls. */
static int slow(const double *o, const double *d, const double *c, double r, double *t) {
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  do clock_gettime(CLOCK_MONOTONIC, &b);
  while ((b.tv_sec - a.tv_sec) * 1000000000LL + (b.tv_nsec - a.tv_nsec) < 20000);
  return textbook(o, d, c, r, t);
}

static const graze_routine routines[] = {
    {"crashy", "sphere", GRAZE_F64, "textbook; SIGSEGV on one case in 1000", 0, (graze_function)crashy, 0, 0, 0},
    {"hangs", "sphere", GRAZE_F64, "textbook; never returns on one case in 500", 0, (graze_function)hangs, 0, 0, 0},
    {"ftz", "sphere", GRAZE_F64, "textbook; sets FTZ and DAZ on one case in 10", 0, (graze_function)sets_ftz, 0, 0, 0},
    {"chatty", "sphere", GRAZE_F64, "textbook; prints 100 KB to stdout on one case in 100", 0, (graze_function)chatty, 0, 0, 0},
    {"exits", "sphere", GRAZE_F64, "textbook; exit(3) on crashy's cases", 0, (graze_function)exits, 0, 0, 0},
    {"forks", "sphere", GRAZE_F64, "textbook; forks a child that falls through on one case in 100", 0,
     (graze_function)forks, 0, 0, 0},
    {"own-handler", "sphere", GRAZE_F64, "crashy under its own SIGSEGV handler (re-raises)", 0,
     (graze_function)own_handler, 0, 0, 0},
    {"resets-handler", "sphere", GRAZE_F64, "crashy with SIGSEGV reset to the default", 0,
     (graze_function)resets_handler, 0, 0, 0},
    {"recovers", "sphere", GRAZE_F64, "textbook; handles its own SIGSEGV on one case in 100", 0,
     (graze_function)recovers, 0, 0, 0},
    {"alarms", "sphere", GRAZE_F64, "textbook; alarm(1) with no handler on crashy's cases", 0,
     (graze_function)alarms, 0, 0, 0},
    {"helper", "sphere", GRAZE_F64, "crashy after starting a sleeping helper process", 0,
     (graze_function)helper, 0, 0, 0},
    {"writes-pipe", "sphere", GRAZE_F64, "textbook; writes into graze's answer channel on crashy's cases", 0,
     (graze_function)writes_pipe, 0, 0, 0},
    {"slow", "sphere", GRAZE_F64, "textbook after 20 us of spinning", 0, (graze_function)slow, 0, 0, 0},
    {"escapes", "sphere", GRAZE_F64, "textbook \x1b[31mred\x1b[0m\nsphere/forged.line/f64  a forged line\r\x9b" "2J \xc2\x9b" "2J caf\xc3\xa9", 0,
     (graze_function)textbook, 0, 0, 0},
};

__attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi, graze_plugin *out) {
  if (host_abi != GRAZE_PLUGIN_ABI) return 1;
  out->abi = GRAZE_PLUGIN_ABI;
  out->name = "faulty";
  out->routines = routines;
  out->count = (int)(sizeof routines / sizeof routines[0]);
  return 0;
}
