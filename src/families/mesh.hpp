// src/families/mesh.hpp — the mesh family (a ray and an indexed triangle mesh): its case struct.
// Everything else of the family is in src/families/mesh.cpp.
#pragma once

#include <array>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "src/family.hpp"
#include "src/shared.hpp"

namespace graze {

struct FileMesh;

struct MeshCase {
  Ray ray;
  Shared<Vec3d> vertices;
  Shared<std::array<long long, 3>> triangles;  // indices into vertices
  // The mesh file they came from ("mesh_file" in the case format). While
  // they are still the file's own (shared with it: see unchanged_file), the
  // case is written with the file's name instead of its 10^4 numbers, and
  // the oracle knows its triangles were checked when the file was read.
  std::shared_ptr<const FileMesh> file;
  static const Family& family();
};

// A user's mesh file (OFF, PLY, OBJ), read once per path and shared.
struct FileMesh {
  std::string path;
  Shared<Vec3d> vertices;
  Shared<std::array<long long, 3>> triangles;
  std::vector<std::array<long long, 2>> seams;  // edges shared by exactly two triangles
  std::vector<long long> used;                  // vertices some triangle uses
  int fanned = 0;                               // faces of more than three vertices, fanned
  int degenerate = 0;                           // zero-area triangles, left out
  std::shared_ptr<const exact::MeshIndex> index;  // the oracle's, over vertices and triangles
  // The twin an f32 routine's case holds (every vertex rounded to float, the
  // same triangles), made once on first use, or nullptr where rounding
  // overflows or flattens a triangle. A twin is never written as the
  // file's name (`rounded`).
  const FileMesh* as_float() const;
  bool rounded = false;

 private:
  mutable std::once_flag twin_made_;
  mutable std::shared_ptr<const FileMesh> twin_;
};
// nullptr and `error` (naming the path and the problem) when it does not read.
std::shared_ptr<const FileMesh> load_mesh_file(const std::string& path, std::string& error);
// The file the case's vertices and triangles still are (not changed since
// it was read: search and shrink changes copy them), or nullptr.
const FileMesh* unchanged_file(const MeshCase& c);

// The oracle's plain-struct input (pointing into c).
exact::MeshInput mesh_input(const MeshCase& c);

}  // namespace graze
