// host/plugin.hpp — routines from plugins (include/graze/plugin.h): loading,
// validation, and running them out of process.
//
// By default a plugin's routines run in worker processes (`graze __worker
// PLUGIN TIMEOUT_MS PARENT_PID`), one per thread of the runner, fed whole chunks of
// cases over a pipe in one round trip. A crash (any signal), an exit, a case
// that runs past the timeout, or a floating-point environment left changed
// (rounding mode, FTZ, DAZ; restored before the next case) becomes the
// case's answer (Answer::fault, Answer::fpenv): a finding, and the worker is
// restarted on the next case. With in_process, the plugin is loaded into
// graze itself (trusted code, for speed): the environment is still checked
// and restored after every call, but a crash ends graze.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "src/routines.hpp"

namespace graze::plugins {

struct PluginError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  bool in_process = false;
  double case_timeout = 1.0;  // seconds per case (out of process)
  // Registers the routines under this prefix instead of the plugin's name
  // (to load one plugin twice, in and out of process: benchmarks).
  std::string prefix;
};

// Loads the plugin and registers its routines (src/routines.hpp); returns
// their names. Throws PluginError saying what is wrong: not loadable, no
// entry point, another ABI version, a malformed table, a duplicate name.
std::vector<std::string> load(const std::string& path, const Options& opt);

// The command line that starts a worker, before its PLUGIN and TIMEOUT_MS
// arguments: by default this executable and "__worker" (tests point it at
// the graze binary).
void set_worker_command(std::vector<std::string> prefix);

// The worker's main: loads the plugin, sends its table, then answers
// batches of cases on its channel until the parent closes it. `parent` is
// the pid of the graze that started it (the worker ends with it).
int worker_main(const std::string& path, double case_timeout, long parent);

// A --case-timeout value, checked: more than 0 and at most a day (86400 s).
// Throws PluginError saying the range and the value otherwise (NaN, infinity, 1e10).
double checked_case_timeout(double seconds);

// The floating-point environment: rounding modes, FTZ, DAZ, exception masks
// and x87 precision (not the sticky exception flags).
struct FpEnv {
  unsigned mxcsr = 0;
  unsigned short x87 = 0;
};
FpEnv fpenv_now();
unsigned fpenv_changes(const FpEnv& before, const FpEnv& after);  // kFpenv* bits
void fpenv_restore(const FpEnv& e);

}  // namespace graze::plugins
