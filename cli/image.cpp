// cli/image.cpp — cli/image.hpp: the legends' font and PNG output.
#include "cli/image.hpp"

#include <png.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace graze {

// ---- a 3×5 font for the legends (uppercase, digits and a few signs)

const unsigned short* glyph(char ch) {
  // Each glyph: 5 rows of 3 bits, the top row first, the left pixel the high bit.
  static const struct {
    char c;
    unsigned short rows[5];
  } font[] = {
      {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}}, {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}},
      {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}}, {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}},
      {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}}, {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}},
      {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}}, {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}},
      {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}}, {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}},
      {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}}, {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}},
      {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}}, {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}},
      {'2', {6, 1, 2, 4, 7}}, {'3', {6, 1, 2, 1, 6}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 6, 1, 6}},
      {'6', {3, 4, 7, 5, 7}}, {'7', {7, 1, 2, 2, 2}}, {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 6}},
      {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}}, {'/', {1, 1, 2, 4, 4}}, {':', {0, 2, 0, 2, 0}},
      {'^', {2, 5, 0, 0, 0}}, {'=', {0, 7, 0, 7, 0}}, {'(', {1, 2, 2, 2, 1}}, {')', {4, 2, 2, 2, 4}},
      {'@', {7, 5, 7, 4, 7}}, {'+', {0, 2, 7, 2, 0}},
  };
  for (const auto& f : font)
    if (f.c == ch) return f.rows;
  return nullptr;
}

std::string write_png(const Image& im, const std::string& path) {
  png_image p{};
  p.version = PNG_IMAGE_VERSION;
  p.width = static_cast<png_uint_32>(im.w);
  p.height = static_cast<png_uint_32>(im.h);
  p.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&p, path.c_str(), 0, im.px.data(), 0, nullptr)) {
    std::string e = "cannot write '" + path + "': " + p.message;
    png_image_free(&p);
    return e;
  }
  return {};
}

std::string file_part(const std::string& name) {
  std::string s;
  for (char ch : name) s += std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '.' ? ch : '_';
  return s;
}

void for_each_parallel(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& work,
                       const std::string& prefix) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::string failure;
  std::mutex failure_lock;
  auto run = [&] {
    for (std::size_t k; (k = next++) < n && !failed;) {
      try {
        work(k);
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> l(failure_lock);
        if (!failed) failure = ex.what();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::max(1u, threads); ++t) pool.emplace_back(run);
  for (auto& t : pool) t.join();
  if (failed) throw std::logic_error(prefix + failure);
}

}  // namespace graze
