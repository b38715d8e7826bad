/* tests/plugins/bad.c — plugins graze must refuse, one per BAD_KIND:
 * 1 another ABI version, 2 a duplicate routine, 3 an unknown family,
 * 4 no function, 5 a bad plugin name. (No entry point at all: bad_none.c.) */
#include "graze/plugin.h"

static int miss(const double *o, const double *d, const double *c, double r, double *t) {
  (void)o, (void)d, (void)c, (void)r, (void)t;
  return GRAZE_MISS;
}

static graze_routine routines[2] = {
    {"a", "sphere", GRAZE_F64, "", 0, (graze_function)miss, 0, 0, 0},
    {"b", "sphere", GRAZE_F64, "", 0, (graze_function)miss, 0, 0, 0},
};

__attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi, graze_plugin *out) {
  (void)host_abi;
  out->abi = GRAZE_PLUGIN_ABI;
  out->name = "bad";
  out->routines = routines;
  out->count = 2;
#if BAD_KIND == 1
  out->abi = 999;
#elif BAD_KIND == 2
  routines[1].name = "a";
#elif BAD_KIND == 3
  routines[1].family = "torus";
#elif BAD_KIND == 4
  routines[1].function = 0;
#elif BAD_KIND == 5
  out->name = "Bad Name";
#endif
  return 0;
}
