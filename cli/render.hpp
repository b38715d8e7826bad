// cli/render.hpp — `graze render`: a scene drawn pixel by pixel as the
// exact oracle sees it, beside each routine's error map and its bits of
// error, as PNG images (libpng).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "exact/oracle.hpp"
#include "src/families/scene.hpp"

namespace graze {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A scene to draw: a built-in one ("builtin:NAME", 2^k from the origin
// with k) or a file {"objects":[...],"camera":{"eye","corner","right","up",
// "width","height"}}; throws RenderError naming the field.
BuiltinScene load_render_scene(const std::string& arg, std::optional<int> k);

struct RenderOptions {
  std::string routines = "scene/*";
  std::string png_dir;
  unsigned threads = 0;
  exact::Method method = exact::Method::filtered;
};

// Draws the scene for each routine into png_dir/<scene>__<routine>.png (and
// <scene>__exact.png); returns the summary (schema graze.render/1): per
// routine the pixels of each class and the bits of error, and the files.
nlohmann::json render(const BuiltinScene& scene, const RenderOptions& opt, std::ostream& log);

// The pixel classes, as the error maps colour them.
// traversal_miss: a BVH routine's box test rejected the ray where its
// triangle test hits (the mesh family's traversal_miss figure).
enum class PixelClass { correct, boundary, false_hit, false_miss, wrong_object, wrong_root, fault, invalid, traversal_miss };
const char* to_string(PixelClass c);

}  // namespace graze
