// host/library.cpp — a plugin loaded into this process (host/library.hpp).
#include "host/library.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include "src/families/plugin_calls.hpp"

namespace graze::plugins {

bool valid_name(const char* s) {
  if (!s || !*s) return false;
  for (const char* p = s; *p; ++p)
    if (!((*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_' || *p == '-')) return false;
  return true;
}


std::string flags_problem(const Family& f, unsigned flags) {
  constexpr unsigned kBoundary = GRAZE_BOUNDARY_CLOSED | GRAZE_BOUNDARY_OPEN | GRAZE_BOUNDARY_REPORTED;
  constexpr unsigned kKnown = GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS | GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE | GRAZE_PARITY |
                             GRAZE_CULL_BACK | kBoundary;
  if (flags & ~kKnown) return "unknown flags " + std::to_string(flags & ~kKnown);
  if ((flags & kBoundary) && f.name() != "point-in-polygon")
    return "GRAZE_BOUNDARY_CLOSED, _OPEN and _REPORTED are for point-in-polygon routines only";
  const unsigned b = flags & kBoundary;
  if (b & (b - 1)) return "at most one of GRAZE_BOUNDARY_CLOSED, _OPEN and _REPORTED";
  if ((flags & GRAZE_PARITY) && !(flags & GRAZE_REPORTS_HITS)) return "GRAZE_PARITY is for mesh routines with GRAZE_REPORTS_HITS";
  if ((flags & GRAZE_NO_INSIDE) && !f.has_inside()) return "GRAZE_NO_INSIDE is for sphere, quadric, polyhedron and box routines";
  if ((flags & GRAZE_CULL_BACK) && !f.has_faces()) return "GRAZE_CULL_BACK is for mesh and polygon routines only";
  if ((flags & GRAZE_REPORTS_HITS) && !f.plugin_prepares()) return "GRAZE_REPORTS_HITS is for mesh routines only";
  if ((flags & GRAZE_FIRST_SURFACE) && static_cast<Shape>(f.plugin_shape()) != Shape::interval)
    return "GRAZE_FIRST_SURFACE is for polyhedron and box routines only";
  return {};
}

Library open_library(const std::string& path) {
  Library lib;
  // A path with a slash, so that dlopen does not search the library path.
  const std::string p = path.find('/') == std::string::npos ? "./" + path : path;
  lib.dl = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib.dl) throw PluginError(path + ": cannot load: " + dlerror());
  void* sym = dlsym(lib.dl, GRAZE_PLUGIN_ENTRY);
  if (!sym) throw PluginError(path + ": not a graze plugin: no entry point " GRAZE_PLUGIN_ENTRY);
  const auto entry = reinterpret_cast<graze_plugin_entry_fn>(sym);
  graze_plugin& t = lib.table;
  if (const int rc = entry(GRAZE_PLUGIN_ABI, &t); rc != 0)
    throw PluginError(path + ": the plugin refused graze's plugin ABI version " + std::to_string(GRAZE_PLUGIN_ABI) +
                      " (its entry point returned " + std::to_string(rc) + ")");
  if (t.abi != GRAZE_PLUGIN_ABI)
    throw PluginError(path + ": built for plugin ABI version " + std::to_string(t.abi) + "; this graze speaks version " +
                      std::to_string(GRAZE_PLUGIN_ABI));
  if (!valid_name(t.name))
    throw PluginError(path + ": malformed table: the plugin's name " + (t.name ? "'" + std::string(t.name) + "'" : "(null)") +
                      " is not [a-z0-9_-]+");
  if (t.count < 0 || (t.count > 0 && !t.routines))
    throw PluginError(path + ": malformed table: " + std::to_string(t.count) + " routines" +
                      (t.routines ? "" : " and no routine array"));
  lib.info.name = t.name;
  for (int i = 0; i < t.count; ++i) {
    const graze_routine& r = t.routines[i];
    const std::string at = path + ": malformed table: routine " + std::to_string(i) + ": ";
    if (!valid_name(r.name)) throw PluginError(at + "its name is not [a-z0-9_-]+");
    if (!r.family) throw PluginError(at + "no family");
    const Family* f = find_family(r.family);
    if (!f) throw PluginError(at + "unknown family '" + r.family + "' (expected " + family_names() + ")");
    if (f->plugin_shape() < 0)
      throw PluginError(at + "the " + std::string(r.family) + " family has no plugin ABI");
    if (r.type != GRAZE_F32 && r.type != GRAZE_F64 && r.type != GRAZE_F80)
      throw PluginError(at + "type " + std::to_string(static_cast<int>(r.type)) + " is not GRAZE_F32, GRAZE_F64 or GRAZE_F80");
    if (f->plugin_prepares()) {
      if (!r.prepare || !r.intersect || !r.release)
        throw PluginError(at + "a " + std::string(r.family) + " routine needs prepare, intersect and release");
    } else if (!r.function) {
      throw PluginError(at + "no function");
    }
    if (const std::string why = flags_problem(*f, r.flags); !why.empty()) throw PluginError(at + why);
    RoutineInfo ri{r.name, r.family, r.description ? r.description : "", r.type, r.flags};
    const std::string full =
        ri.family + "/" + lib.info.name + "." + ri.name + "/" + std::string(to_string(plugin_abi::scalar_of(ri.type)));
    for (const auto& other : lib.info.routines)
      if (other.family == ri.family && other.name == ri.name && other.type == ri.type)
        throw PluginError(path + ": routine " + std::to_string(i) + " duplicates " + full);
    lib.info.routines.push_back(ri);
  }
  return lib;
}

void keep_buffers_mapped() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

Answer call_checked(const Family& f, const graze_routine& r, const PluginCase& c, PluginScratch& s,
                    const FpEnv& expected) {
  Answer a = f.plugin_call(r, c, s);
  a.fpenv = fpenv_changes(expected, fpenv_now());
  if (a.fpenv) fpenv_restore(expected);
  return a;
}

}  // namespace graze::plugins
