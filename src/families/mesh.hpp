// src/families/mesh.hpp — the mesh family (a ray and an indexed triangle mesh): its case struct.
// Everything else of the family is in src/families/mesh.cpp.
#pragma once

#include <array>
#include <vector>

#include "fuzz/generators.hpp"
#include "src/family.hpp"

namespace graze {

struct MeshCase {
  Ray ray;
  std::vector<Vec3d> vertices;
  std::vector<std::array<long long, 3>> triangles;  // indices into vertices
  static const Family& family();
};

// The oracle's plain-struct input (pointing into c).
exact::MeshInput mesh_input(const MeshCase& c);

namespace gen {
std::vector<Generator> mesh_generators();  // fuzz/generators_polygon.cpp
}

}  // namespace graze
