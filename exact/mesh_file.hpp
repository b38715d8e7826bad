// exact/mesh_file.hpp — a user's mesh file (OFF, PLY or OBJ) as graze's
// indexed triangles, read by CGAL's polygon-soup reader (the one CGAL
// translation unit that reads files: exact/mesh_file.cpp).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace graze::exact {

struct MeshFile {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<long long, 3>> triangles;
  int polygons = 0;      // faces in the file
  int fanned = 0;        // faces of more than three vertices, split into a fan from their first vertex
  std::string error;     // empty when read
};

// The file's faces as triangles: a face of n > 3 vertices becomes the fan
// (0, i, i + 1); a face of fewer than three vertices, an index out of range
// or a non-finite coordinate is an error naming the face or vertex.
// Every count the file states (OFF's vertices, faces and face sizes, PLY's
// element counts and list lengths, a binary STL's triangles) is first held
// against what the rest of the file can hold, so that no reader allocates
// for a claim the file cannot back; a file that is not .off, .ply, .obj or
// .stl is refused.
MeshFile read_mesh_file(const std::string& path);

// The first count of a mesh file's text (named by its path's extension)
// that the file cannot hold, as an error naming the file and line; empty
// when every count fits.
std::string mesh_file_counts_error(const std::string& path, const std::string& text);

}  // namespace graze::exact
