// src/families/polyhedron.hpp — the polyhedron family (a ray and a convex polyhedron (an intersection of halfspaces)): its case struct.
// Everything else of the family is in src/families/polyhedron.cpp.
#pragma once

#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "float/polyhedron.hpp"
#include "src/family.hpp"
#include "src/routines.hpp"

namespace graze {

struct PolyhedronCase {
  Ray ray;
  std::vector<std::array<double, 4>> halfspaces;  // a b c d: a x + b y + c z + d ≤ 0
  static const Family& family();
};

// The oracle's plain-struct input (pointing into c).
exact::PolyhedronInput polyhedron_input(const PolyhedronCase& c);

// A routine's interval (float/polyhedron.hpp) as an Answer: hit (or inside)
// with t = t0 and t1.
template <class T> Answer interval_answer(const fp::PolyAnswer<T>& p) {
  Answer a;
  a.hit = p.kind != fp::PolyAnswer<T>::miss;
  a.inside = p.kind == fp::PolyAnswer<T>::inside;
  if (a.hit) {
    a.t = p.t0;
    a.t1 = p.t1;
  }
  return a;
}

// The oracle's interval result in ExactAnswer's common terms (the verdict,
// t0 as t, the surface point: t0, or t1 from inside), the whole in detail.
ExactAnswer interval_exact_answer(exact::PolyhedronResult r);
// The interval contract's judgement (the polyhedron family's and the box
// family's): hit or inside, then the worse of t0 and t1; entering taken for
// inside, or the reverse, a wrong root; boundary cases settled first.
Outcome judge_interval(const Routine& r, const Answer& a, const ExactAnswer& ex);
// The exact interval's fields for `graze classify` (t, t1, where it enters
// and leaves: a face, an edge or a vertex).
void classify_interval(const ExactAnswer& e, nlohmann::json& j);

}  // namespace graze
