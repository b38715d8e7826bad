/* tests/plugins/bad_none.c — a shared library with no graze entry point. */
__attribute__((visibility("default"))) int not_a_graze_plugin(void) { return 0; }
