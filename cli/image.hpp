// cli/image.hpp — RGB images for graze's pictures (`graze render`,
// `graze ulpmap`): colours, a 3×5 pixel font for their legends, and PNG
// output by libpng's simplified API.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace graze {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
};
constexpr Rgb kBackground{24, 24, 32}, kWhite{255, 255, 255};
// The judgement classes' colours, one palette for every picture (graze
// render's error images, graze ulpmap's maps), so that their legends agree.
namespace palette {
constexpr Rgb kFalseHit{255, 40, 40}, kFalseMiss{40, 120, 255}, kWrongOther{255, 0, 255}, kWrongRoot{255, 210, 0},
    kFault = kWhite, kInvalid{70, 0, 70}, kNotJudged{110, 110, 110}, kTraversalMiss{0, 230, 220};
}  // namespace palette
constexpr Rgb kPalette[] = {{230, 159, 0}, {86, 180, 233}, {0, 158, 115}, {240, 228, 66},
                            {0, 114, 178}, {213, 94, 0},   {204, 121, 167}};
inline Rgb scaled(Rgb c, double s) {
  auto f = [s](unsigned char v) { return static_cast<unsigned char>(std::clamp(v * s, 0.0, 255.0)); };
  return {f(c.r), f(c.g), f(c.b)};
}
inline Rgb grey(Rgb c, double s) {
  const double y = (0.3 * c.r + 0.59 * c.g + 0.11 * c.b) * s;
  const auto v = static_cast<unsigned char>(std::clamp(y, 0.0, 255.0));
  return {v, v, v};
}
// A heat colour for x in [0, 1]: black, purple, red, orange, pale yellow
// (an inferno-like ramp: dark is good).
inline Rgb heat(double x) {
  static const Rgb stops[] = {{0, 0, 4}, {87, 16, 110}, {188, 55, 84}, {249, 142, 9}, {252, 255, 164}};
  x = (x >= 0 ? std::min(x, 1.0) : 0.0) * 4;  // NaN as 0: an index, never undefined
  const int i = std::min(3, static_cast<int>(x));
  const double f = x - i;
  auto mix = [f](unsigned char a, unsigned char b) { return static_cast<unsigned char>(a + (b - a) * f + 0.5); };
  return {mix(stops[i].r, stops[i + 1].r), mix(stops[i].g, stops[i + 1].g), mix(stops[i].b, stops[i + 1].b)};
}

// The 3×5 glyph of an uppercase letter, digit or one of . - / : ^ = ( ) @ +
// (5 rows of 3 bits, the top row first, the left pixel the high bit), or
// nullptr.
const unsigned short* glyph(char ch);

struct Image {
  int w, h;
  std::vector<unsigned char> px;
  Image(int w_, int h_, Rgb fill = {12, 12, 16}) : w(w_), h(h_), px(static_cast<std::size_t>(w_) * h_ * 3) {
    for (int i = 0; i < w * h; ++i) px[3 * i] = fill.r, px[3 * i + 1] = fill.g, px[3 * i + 2] = fill.b;
  }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    unsigned char* p = &px[3 * (static_cast<std::size_t>(y) * w + x)];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  void rect(int x, int y, int rw, int rh, Rgb c) {
    for (int j = 0; j < rh; ++j)
      for (int i = 0; i < rw; ++i) set(x + i, y + j, c);
  }
  // Text at (x, y), each font pixel s × s; returns the x after it.
  int text(int x, int y, const std::string& s, Rgb c, int scale = 2) {
    for (char ch : s) {
      const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      if (const unsigned short* g = glyph(u))
        for (int r = 0; r < 5; ++r)
          for (int b = 0; b < 3; ++b)
            if (g[r] & (4 >> b)) rect(x + b * scale, y + r * scale, scale, scale, c);
      x += 4 * scale;
    }
    return x;
  }
};

// Writes im as an RGB PNG; empty on success, else the message.
std::string write_png(const Image& im, const std::string& path);

// A name as part of a file name: letters, digits, '-' and '.' kept, the rest '_'.
std::string file_part(const std::string& name);

// work(k) for every k in [0, n), on `threads` threads each taking the next
// k (the picture commands' pixels and rows); after all have stopped, the
// first exception's message is thrown again as std::logic_error(prefix +
// message).
void for_each_parallel(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& work,
                       const std::string& prefix);

}  // namespace graze
