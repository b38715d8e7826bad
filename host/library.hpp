// host/library.hpp — a plugin loaded into this process: dlopen, its table
// checked against the ABI (include/graze/plugin.h), and one checked call of
// a routine. Internal to host/: the worker and in-process plugins use it.
#pragma once

#include <string>
#include <vector>

#include "graze/plugin.h"
#include "host/plugin.hpp"
#include "src/family.hpp"

namespace graze::plugins {

// A plugin's or routine's name: [a-z0-9_-]+.
bool valid_name(const char* s);

// What is wrong with a routine's flags for its family (unknown bits, a
// contract its family has no use for), or "": the same check for a C
// plugin's table and an external worker's.
std::string flags_problem(const Family& f, unsigned flags);

struct RoutineInfo {
  std::string name, family, description;
  graze_scalar type = GRAZE_F64;
  unsigned flags = 0;
};
struct TableInfo {
  std::string name;
  std::vector<RoutineInfo> routines;
};

// A plugin loaded into this process: its table, checked.
struct Library {
  void* dl = nullptr;
  graze_plugin table{};
  TableInfo info;
};

// Loads the plugin at path and checks its table; throws PluginError naming
// what is wrong (not loadable, no entry point, another ABI, a malformed table).
Library open_library(const std::string& path);

// Batches are large buffers allocated and freed again and again: kept in
// the heap rather than mapped and unmapped each time (the page faults cost
// more than the copying).
void keep_buffers_mapped();

// One call of a plugin routine in the environment `expected`: how the call
// left it changed is the answer's fpenv, and it is restored.
Answer call_checked(const Family& f, const graze_routine& r, const PluginCase& c, PluginScratch& s,
                    const FpEnv& expected);

}  // namespace graze::plugins
