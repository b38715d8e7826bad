// graze/plugin.hpp — a C++ plugin in about ten lines (header-only, on top of
// graze/plugin.h). Write each routine once, generic in the scalar type, and
// register it for f32, f64 and f80 at once:
//
//   #include <graze/plugin.hpp>
//
//   template <class T> int my_sphere(const T* o, const T* d, const T* c, T r, T* t) { ... }
//
//   GRAZE_PLUGIN("mine") {
//     table.sphere("fast", "my renderer's sphere test",
//                  [](const auto* o, const auto* d, const auto* c, auto r, auto* t) {
//                    return my_sphere(o, d, c, r, t);
//                  });
//   }
//
// which makes sphere/mine.fast/f32, f64 and f80. The lambda must not
// capture (it becomes a plain function pointer per type).
#pragma once

#include <deque>
#include <type_traits>
#include <string>
#include <vector>

#include "graze/plugin.h"

namespace graze::plugin {

class Table {
 public:
  explicit Table(const char* name) : name_(name) {}

  template <class F> Table& sphere(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "sphere", desc, flags, f, Cast<F, SigSphere>{});
  }
  template <class F> Table& quadric(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "quadric", desc, flags, f, Cast<F, SigQuadric>{});
  }
  template <class F> Table& plane(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "plane", desc, flags, f, Cast<F, SigPlane>{});
  }
  template <class F> Table& polygon(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "polygon", desc, flags, f, Cast<F, SigPolygon>{});
  }
  template <class F> Table& polyhedron(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "polyhedron", desc, flags, f, Cast<F, SigPolyhedron>{});
  }
  // int f(const T o[3], const T d[3], const T lo[3], const T hi[3], T* t0, T* t1) (graze/plugin.h)
  template <class F> Table& box(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "box", desc, flags, f, Cast<F, SigBox>{});
  }
  // int f(const T o[3], const T d[3], int shape, const T* params, int count, T* t) (graze/plugin.h)
  template <class F> Table& implicit(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "implicit", desc, flags, f, Cast<F, SigImplicit>{});
  }
  // int f(const T point[2], const T* xy, const int* ring_sizes, int ring_count, int rule) (graze/plugin.h)
  template <class F> Table& point_in_polygon(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "point-in-polygon", desc, flags, f, Cast<F, SigPointInPolygon>{});
  }
  template <class F> Table& quadratic(const char* n, const char* desc, F f, unsigned flags = 0) {
    return each<F>(n, "quadratic", desc, flags, f, Cast<F, SigQuadratic>{});
  }
  // A mesh routine: prepare, intersect, release, each a captureless generic
  // lambda (prepare's vertices and intersect's o, d select the type).
  template <class P, class I, class R>
  Table& mesh(const char* n, const char* desc, P, I, R, unsigned flags = 0) {
    add_mesh<float, P, I, R>(n, desc, flags, GRAZE_F32);
    add_mesh<double, P, I, R>(n, desc, flags, GRAZE_F64);
    add_mesh<long double, P, I, R>(n, desc, flags, GRAZE_F80);
    return *this;
  }

  int fill(unsigned host_abi, graze_plugin* out) const {
    if (host_abi != GRAZE_PLUGIN_ABI) return 1;
    out->abi = GRAZE_PLUGIN_ABI;
    out->name = name_;
    out->routines = routines_.data();
    out->count = static_cast<int>(routines_.size());
    return 0;
  }

 private:
  template <class T> using SigSphere = int (*)(const T*, const T*, const T*, T, T*);
  template <class T> using SigQuadric = int (*)(const T*, const T*, const T*, T*);
  template <class T> using SigPlane = int (*)(const T*, const T*, const T*, T*);
  template <class T> using SigPolygon = int (*)(const T*, const T*, const T*, int, T*);
  template <class T> using SigPolyhedron = int (*)(const T*, const T*, const T*, int, T*, T*);
  template <class T> using SigBox = int (*)(const T*, const T*, const T*, const T*, T*, T*);
  template <class T> using SigQuadratic = int (*)(T, T, T, T*);
  template <class T> using SigImplicit = int (*)(const T*, const T*, int, const T*, int, T*);
  template <class T> using SigPointInPolygon = int (*)(const T*, const T*, const int*, int, int);
  // F as the family's function pointer for T, callable only where F converts.
  template <class F, template <class> class Sig>
  struct Cast {
    template <class T, class = std::enable_if_t<std::is_convertible_v<F, Sig<T>>>>
    Sig<T> operator()(T) const {
      return static_cast<Sig<T>>(F{});
    }
  };
  // Registers F for each type T whose signature it converts to (a generic
  // lambda: all three; a lambda on float: f32 only).
  template <class F, class Cast>
  Table& each(const char* n, const char* family, const char* desc, unsigned flags, F, Cast cast) {
    one<F, float>(n, family, desc, flags, cast, GRAZE_F32);
    one<F, double>(n, family, desc, flags, cast, GRAZE_F64);
    one<F, long double>(n, family, desc, flags, cast, GRAZE_F80);
    return *this;
  }
  template <class F, class T, class Cast>
  void one(const char* n, const char* family, const char* desc, unsigned flags, Cast cast, graze_scalar s) {
    if constexpr (std::is_invocable_v<Cast, T>) push(n, family, desc, flags, s, reinterpret_cast<graze_function>(cast(T{})));
  }
  template <class T, class P, class I, class R>
  void add_mesh(const char* n, const char* desc, unsigned flags, graze_scalar s) {
    using Prepare = void* (*)(const T*, int, const long long*, int);
    using Intersect = int (*)(void*, const T*, const T*, T*, int*, int*, int, int*);
    if constexpr (std::is_convertible_v<P, Prepare> && std::is_convertible_v<I, Intersect>) add_mesh_of<T, P, I, R>(n, desc, flags, s);
  }
  template <class T, class P, class I, class R>
  void add_mesh_of(const char* n, const char* desc, unsigned flags, graze_scalar s) {
    auto prepare = static_cast<void* (*)(const T*, int, const long long*, int)>(P{});
    auto intersect = static_cast<int (*)(void*, const T*, const T*, T*, int*, int*, int, int*)>(I{});
    auto release = static_cast<void (*)(void*)>(R{});
    graze_routine r{};
    r.name = n;
    r.family = "mesh";
    r.type = s;
    r.description = desc;
    r.flags = flags;
    r.prepare = reinterpret_cast<graze_function>(prepare);
    r.intersect = reinterpret_cast<graze_function>(intersect);
    r.release = reinterpret_cast<graze_function>(release);
    routines_.push_back(r);
  }
  void push(const char* n, const char* family, const char* desc, unsigned flags, graze_scalar s, graze_function f) {
    graze_routine r{};
    r.name = n;
    r.family = family;
    r.type = s;
    r.description = desc;
    r.flags = flags;
    r.function = f;
    routines_.push_back(r);
  }
  const char* name_;
  std::vector<graze_routine> routines_;
};

}  // namespace graze::plugin

// The plugin's entry point, and the body that fills its table.
#define GRAZE_PLUGIN(NAME)                                                                          \
  static void graze_plugin_define(graze::plugin::Table& table);                                     \
  extern "C" __attribute__((visibility("default"))) int graze_plugin_entry(unsigned host_abi,      \
                                                                           graze_plugin* out) {    \
    static graze::plugin::Table table = [] {                                                         \
      graze::plugin::Table t(NAME);                                                                  \
      graze_plugin_define(t);                                                                        \
      return t;                                                                                      \
    }();                                                                                             \
    return table.fill(host_abi, out);                                                               \
  }                                                                                                  \
  static void graze_plugin_define(graze::plugin::Table& table)
