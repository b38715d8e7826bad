// src/shared.hpp — Shared<T>: a vector shared between copies of a case
// until one of them changes it (the mesh family's vertices and triangles,
// the point-in-polygon family's outer ring).
#pragma once

#include <initializer_list>
#include <memory>
#include <vector>

namespace graze {

// A vector shared between copies until one of them changes it (copy on
// write): the cases of one generator over one mesh file share its vertices
// and triangles instead of each holding 200 KB, the points of a coastline
// its 2·10^5 vertices. Read through a const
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

}  // namespace graze
