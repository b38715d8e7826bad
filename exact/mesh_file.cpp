// exact/mesh_file.cpp — see mesh_file.hpp. CGAL 5.5's
// CGAL::IO::read_polygon_soup chooses the reader by the file's extension
// (.off, .ply, .obj, and the others CGAL knows).
#include "exact/mesh_file.hpp"

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace graze::exact {

MeshFile read_mesh_file(const std::string& path) {
  MeshFile m;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    m.error = path + ": no such file";
    return m;
  }
  using K = CGAL::Simple_cartesian<double>;  // coordinates as the file's decimal text rounds to doubles
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, faces, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    m.error = path + ": " + e.what();
    return m;
  }
  if (!ok) {
    m.error = path + ": not a mesh CGAL::IO::read_polygon_soup reads (OFF, PLY, OBJ, ...), or malformed";
    return m;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::array<double, 3> v{points[i].x(), points[i].y(), points[i].z()};
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
      m.error = path + ": vertex " + std::to_string(i) + " is not finite";
      return m;
    }
    m.vertices.push_back(v);
  }
  m.polygons = static_cast<int>(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    if (face.size() < 3) {
      m.error = path + ": face " + std::to_string(f) + " has " + std::to_string(face.size()) + " vertices";
      return m;
    }
    for (std::size_t i : face)
      if (i >= points.size()) {
        m.error = path + ": face " + std::to_string(f) + ": vertex index " + std::to_string(i) + " out of range";
        return m;
      }
    if (face.size() > 3) ++m.fanned;
    for (std::size_t i = 1; i + 1 < face.size(); ++i)
      m.triangles.push_back({static_cast<long long>(face[0]), static_cast<long long>(face[i]),
                             static_cast<long long>(face[i + 1])});
  }
  if (m.triangles.empty()) m.error = path + ": no faces";
  return m;
}

}  // namespace graze::exact
