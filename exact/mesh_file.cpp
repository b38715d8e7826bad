// exact/mesh_file.cpp — see mesh_file.hpp. CGAL 5.5's
// CGAL::IO::read_polygon_soup chooses the reader by the file's extension
// (.off, .ply, .obj, and the others CGAL knows).
#include "exact/mesh_file.hpp"

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <new>
#include <string_view>

namespace graze::exact {

namespace {

// ---------------------------------------------------------------- counts against the file's size
//
// CGAL's readers reserve what a header or a face claims before reading it:
// a 48-byte OFF whose face claims 2^40 vertices asks for terabytes, and a
// failed allocation under mimalloc aborts. So every count a file states is
// first held against what the rest of the file can hold: an OFF or ASCII
// PLY item takes at least one token, a binary PLY item at least its bytes,
// a binary STL triangle 50 bytes. A file that passes asks for no more than
// a small multiple of its own size.

struct Tokens {
  // The file's tokens, line by line ('#' starts a comment in OFF).
  std::vector<std::vector<std::string_view>> lines;
  std::vector<std::size_t> line_no;    // 1-based line of each entry
  std::vector<std::size_t> left_from;  // tokens from this line to the end
};

Tokens tokenize(std::string_view text, bool comments, std::size_t first_line = 1) {
  Tokens t;
  std::size_t no = first_line, i = 0;
  while (i <= text.size()) {
    std::size_t end = text.find('\n', i);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(i, end - i);
    if (comments)
      if (const auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    std::vector<std::string_view> toks;
    std::size_t k = 0;
    while (k < line.size()) {
      while (k < line.size() && std::isspace(static_cast<unsigned char>(line[k]))) ++k;
      const std::size_t s = k;
      while (k < line.size() && !std::isspace(static_cast<unsigned char>(line[k]))) ++k;
      if (k > s) toks.push_back(line.substr(s, k - s));
    }
    if (!toks.empty()) {
      t.lines.push_back(std::move(toks));
      t.line_no.push_back(no);
    }
    ++no;
    i = end + 1;
  }
  t.left_from.assign(t.lines.size() + 1, 0);
  for (std::size_t l = t.lines.size(); l-- > 0;) t.left_from[l] = t.left_from[l + 1] + t.lines[l].size();
  return t;
}

// A non-negative integer token (at most 2^62), or −1.
long long count_of(std::string_view s) {
  if (s.empty() || s.size() > 19) return -1;
  long long v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return -1;
    v = v * 10 + (c - '0');
  }
  return v <= (1ll << 62) ? v : -1;
}

std::string check_off(const std::string& path, std::string_view text) {
  const Tokens t = tokenize(text, true);
  if (t.lines.empty()) return path + ": empty";
  std::size_t l = 0, k = 0;  // the next token: line l, token k
  auto next = [&]() -> std::string_view {
    while (l < t.lines.size() && k >= t.lines[l].size()) ++l, k = 0;
    if (l >= t.lines.size()) return {};
    return t.lines[l][k++];
  };
  const std::string_view head = next();
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF") return path + ": line " + std::to_string(t.line_no[0]) + ": no OFF header";
  for (std::string_view w : t.lines[0])
    if (w == "BINARY") return path + ": binary OFF is not read (write it as ASCII OFF, or as PLY)";
  if (head.find('n') != std::string_view::npos) next();  // nOFF: the dimension first
  while (l < t.lines.size() && k >= t.lines[l].size()) ++l, k = 0;
  const std::size_t at = l < t.lines.size() ? t.line_no[l] : t.line_no.back();
  const long long nv = count_of(next()), nf = count_of(next());
  if (nv < 0 || nf < 0) return path + ": line " + std::to_string(at) + ": no vertex and face counts";
  // Each vertex has at least its three coordinates, each face at least its size.
  const std::size_t after = l < t.lines.size() ? t.left_from[l + 1] : 0;
  if (static_cast<unsigned long long>(nv) * 3 + static_cast<unsigned long long>(nf) > after)
    return path + ": line " + std::to_string(at) + ": claims " + std::to_string(nv) + " vertices and " +
           std::to_string(nf) + " faces, more than its " + std::to_string(after) + " numbers after the counts hold";
  // Faces: from the line after the vertices, each face's size against the numbers left.
  std::size_t line = l + 1 + static_cast<std::size_t>(nv);
  for (long long f = 0; f < nf && line < t.lines.size(); ++f, ++line) {
    const long long n = count_of(t.lines[line][0]);
    if (n < 0) continue;  // not a face line as expected: CGAL's reader says what is wrong
    if (static_cast<unsigned long long>(n) >= t.left_from[line])
      return path + ": line " + std::to_string(t.line_no[line]) + ": a face of " + std::to_string(n) +
             " vertices, more than the " + std::to_string(t.left_from[line] - 1) + " numbers left in the file";
  }
  return {};
}

struct PlyProperty {
  bool list = false;
  int size = 0, count_size = 0;  // bytes of the value (the items), of a list's count
  std::string name;
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(std::string_view s) {
  if (s == "char" || s == "uchar" || s == "int8" || s == "uint8") return 1;
  if (s == "short" || s == "ushort" || s == "int16" || s == "uint16") return 2;
  if (s == "int" || s == "uint" || s == "float" || s == "int32" || s == "uint32" || s == "float32") return 4;
  if (s == "double" || s == "float64") return 8;
  return 0;
}

std::string check_ply(const std::string& path, std::string_view text) {
  const std::size_t end = text.find("end_header");
  if (text.substr(0, 3) != "ply" || end == std::string_view::npos) return path + ": no PLY header (ply ... end_header)";
  std::size_t body = text.find('\n', end);
  body = body == std::string_view::npos ? text.size() : body + 1;
  const Tokens head = tokenize(text.substr(0, end), false);
  std::string format;
  std::vector<PlyElement> elements;
  for (std::size_t l = 0; l < head.lines.size(); ++l) {
    const auto& w = head.lines[l];
    const std::string at = path + ": line " + std::to_string(head.line_no[l]) + ": ";
    if (w[0] == "format" && w.size() >= 2) format = std::string(w[1]);
    else if (w[0] == "element") {
      const long long n = w.size() >= 3 ? count_of(w[2]) : -1;
      if (n < 0) return at + "an element with no count";
      elements.push_back({std::string(w[1]), static_cast<unsigned long long>(n), head.line_no[l], {}});
    } else if (w[0] == "property") {
      if (elements.empty()) return at + "a property before any element";
      PlyProperty p;
      if (w.size() >= 5 && w[1] == "list") {
        p.list = true;
        p.count_size = ply_type_size(w[2]);
        p.size = ply_type_size(w[3]);
        p.name = std::string(w[4]);
        if (!p.count_size || !p.size) return at + "a list property of an unknown type";
      } else if (w.size() >= 3) {
        p.size = ply_type_size(w[1]);
        p.name = std::string(w[2]);
        if (!p.size) return at + "a property of an unknown type '" + std::string(w[1]) + "'";
      } else {
        return at + "a malformed property";
      }
      elements.back().properties.push_back(p);
    }
  }
  const std::size_t bytes = text.size() - body;
  if (format == "ascii") {
    const Tokens t = tokenize(text.substr(body), false);
    std::size_t line = 0;
    for (const auto& e : elements) {
      if (e.properties.empty()) continue;
      // One line a record, each with at least one number.
      if (e.count > t.lines.size() - line)
        return path + ": line " + std::to_string(e.line) + ": claims " + std::to_string(e.count) + " " + e.name +
               " records, more than the " + std::to_string(t.lines.size() - line) + " lines left";
      for (unsigned long long r = 0; r < e.count; ++r, ++line) {
        std::size_t k = 0;
        for (const auto& p : e.properties) {
          if (k >= t.lines[line].size()) break;
          if (!p.list) {
            ++k;
            continue;
          }
          const long long n = count_of(t.lines[line][k]);
          if (n < 0) break;
          if (static_cast<unsigned long long>(n) >= t.left_from[line] - k)
            return path + ": " + e.name + " " + std::to_string(r) + ": a list of " + std::to_string(n) +
                   " items, more than the numbers left in the file";
          k += 1 + static_cast<std::size_t>(n);
        }
      }
    }
    return {};
  }
  if (format != "binary_little_endian" && format != "binary_big_endian") return path + ": unknown PLY format '" + format + "'";
  const bool big = format == "binary_big_endian";
  const auto* u = reinterpret_cast<const unsigned char*>(text.data() + body);
  std::size_t pos = 0;
  for (const auto& e : elements) {
    if (e.properties.empty()) continue;
    std::size_t least = 0;  // a record's bytes with every list empty
    for (const auto& p : e.properties) least += p.list ? p.count_size : p.size;
    if (e.count > (bytes - pos) / least)
      return path + ": line " + std::to_string(e.line) + ": claims " + std::to_string(e.count) + " " + e.name +
             " records of at least " + std::to_string(least) + " bytes, more than the " + std::to_string(bytes - pos) +
             " bytes left";
    for (unsigned long long r = 0; r < e.count; ++r)
      for (const auto& p : e.properties) {
        const std::size_t need = p.list ? p.count_size : p.size;
        if (need > bytes - pos) return path + ": " + e.name + " " + std::to_string(r) + ": the file ends inside it";
        if (!p.list) {
          pos += need;
          continue;
        }
        unsigned long long n = 0;
        for (int b = 0; b < p.count_size; ++b) {
          const unsigned long long byte = u[pos + (big ? b : p.count_size - 1 - b)];
          n = (n << 8) | byte;
        }
        pos += need;
        if (n > (bytes - pos) / static_cast<unsigned>(p.size))
          return path + ": " + e.name + " " + std::to_string(r) + ": a list of " + std::to_string(n) + " items of " +
                 std::to_string(p.size) + " bytes, more than the " + std::to_string(bytes - pos) + " bytes left";
        pos += n * p.size;
      }
  }
  return {};
}

std::string check_stl(const std::string& path, std::string_view text) {
  if (text.size() >= 84 && text.substr(0, 5) != "solid") {
    std::uint32_t n = 0;
    for (int b = 3; b >= 0; --b) n = (n << 8) | static_cast<unsigned char>(text[80 + b]);
    if (n > (text.size() - 84) / 50)
      return path + ": claims " + std::to_string(n) + " triangles of 50 bytes, more than its " +
             std::to_string(text.size() - 84) + " bytes hold";
  }
  return {};
}

// The lower-case extension of a path ("off", "ply", ...).
std::string extension_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty()) e.erase(0, 1);
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

std::string mesh_file_counts_error(const std::string& path, const std::string& text) {
  const std::string ext = extension_of(path);
  if (ext == "off") return check_off(path, text);
  if (ext == "ply") return check_ply(path, text);
  if (ext == "stl") return check_stl(path, text);
  if (ext == "obj") return {};  // no counts: every face is as long as its line
  return path + ": a mesh file is .off, .ply, .obj or .stl";
}


MeshFile read_mesh_file(const std::string& path) {
  MeshFile m;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    m.error = path + ": no such file";
    return m;
  }
  {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      m.error = path + ": cannot be read";
      return m;
    }
    if (std::string e = mesh_file_counts_error(path, text); !e.empty()) {
      m.error = e;
      return m;
    }
  }
  using K = CGAL::Simple_cartesian<double>;  // coordinates as the file's decimal text rounds to doubles
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, faces, CGAL::parameters::verbose(false));
  } catch (const std::bad_alloc&) {
    m.error = path + ": out of memory reading it";
    return m;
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
