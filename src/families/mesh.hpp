// src/families/mesh.hpp — the mesh family (a ray and an indexed triangle mesh): its case struct.
// Everything else of the family is in src/families/mesh.cpp.
#pragma once

#include <array>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/family.hpp"

namespace graze {

// A vector shared between copies until one of them changes it (copy on
// write): the cases of one generator over one mesh file share its vertices
// and triangles instead of each holding 200 KB. Read through a const
// reference (as oracles and routines do), it never copies.
template <class T> class Shared {
 public:
  using value_type = T;
  Shared() = default;
  Shared(std::vector<T> v) : p_(std::make_shared<std::vector<T>>(std::move(v))) {}
  Shared(std::initializer_list<T> v) : p_(std::make_shared<std::vector<T>>(v)) {}
  Shared& operator=(std::vector<T> v) {
    p_ = std::make_shared<std::vector<T>>(std::move(v));
    return *this;
  }
  const std::vector<T>& get() const { return p_ ? *p_ : none(); }
  operator const std::vector<T>&() const { return get(); }
  std::size_t size() const { return get().size(); }
  bool empty() const { return get().empty(); }
  const T* data() const { return get().data(); }
  const T& operator[](std::size_t i) const { return get()[i]; }
  auto begin() const { return get().begin(); }
  auto end() const { return get().end(); }
  // Writers: a copy of its own first, when shared.
  std::vector<T>& edit() {
    if (!p_) p_ = std::make_shared<std::vector<T>>();
    else if (p_.use_count() > 1) p_ = std::make_shared<std::vector<T>>(*p_);
    return *p_;
  }
  T* data() { return edit().data(); }
  T& operator[](std::size_t i) { return edit()[i]; }
  auto begin() { return edit().begin(); }
  auto end() { return edit().end(); }
  void push_back(T v) { edit().push_back(std::move(v)); }
  bool operator==(const Shared& o) const { return get() == o.get(); }
  bool shares_with(const Shared& o) const { return p_ && p_ == o.p_; }

 private:
  static const std::vector<T>& none() {
    static const std::vector<T> e;
    return e;
  }
  std::shared_ptr<std::vector<T>> p_;
};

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
};
// nullptr and `error` (naming the path and the problem) when it does not read.
std::shared_ptr<const FileMesh> load_mesh_file(const std::string& path, std::string& error);
// The file the case's vertices and triangles still are (not changed since
// it was read: search and shrink changes copy them), or nullptr.
const FileMesh* unchanged_file(const MeshCase& c);

// The oracle's plain-struct input (pointing into c).
exact::MeshInput mesh_input(const MeshCase& c);

}  // namespace graze
