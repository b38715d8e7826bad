// cli/render.cpp — `graze render` (cli/render.hpp).
//
// Each pixel (i, j) is the scene case with the camera's pixel ray
// (src/families/scene.hpp: d = P − E rounded once from the exact sum),
// evaluated as a campaign evaluates a case (campaign/runner.hpp): the exact
// oracle (with the world normal, for shading) and each routine judged. One
// image per routine, three panels: the exact view (each object its colour,
// shaded by |n·d|, ties and boundaries white), the routine's error map (its
// misclassifications in colour over the exact view in grey) and its bits of
// error on the hits it got right (a heat map over 0..p bits, p the type's
// precision, with its scale bar). PNG by libpng's simplified API.
#include "cli/render.hpp"

#include "cli/image.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "src/case.hpp"
#include "src/case_fields.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"
#include "campaign/runner.hpp"

namespace graze {

using nlohmann::json;

const char* to_string(PixelClass c) {
  switch (c) {
    case PixelClass::correct: return "correct";
    case PixelClass::boundary: return "boundary";
    case PixelClass::false_hit: return "false_hit";
    case PixelClass::false_miss: return "false_miss";
    case PixelClass::wrong_object: return "wrong_object";
    case PixelClass::wrong_root: return "wrong_root";
    case PixelClass::fault: return "fault";
    case PixelClass::invalid: return "invalid";
    case PixelClass::traversal_miss: return "traversal_miss";
  }
  return "?";
}

namespace {

constexpr int kMaxSide = 2048;

Camera read_camera(const json& j) {
  if (!j.is_object()) throw FieldError("camera", "expected {\"eye\",\"corner\",\"right\",\"up\",\"width\",\"height\"}");
  Camera c;
  c.eye = fields::numbers<3>(fields::member(j, "eye", "camera"), "camera.eye");
  c.corner = fields::numbers<3>(fields::member(j, "corner", "camera"), "camera.corner");
  c.right = fields::numbers<3>(fields::member(j, "right", "camera"), "camera.right");
  c.up = fields::numbers<3>(fields::member(j, "up", "camera"), "camera.up");
  for (const char* k : {"width", "height"}) {
    const json& v = fields::member(j, k, "camera");
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > kMaxSide)
      throw FieldError(std::string("camera.") + k, "expected an integer from 1 to " + std::to_string(kMaxSide));
    (std::string(k) == "width" ? c.width : c.height) = static_cast<int>(v.get<long long>());
  }
  for (const Vec3d* v : {&c.eye, &c.corner, &c.right, &c.up})
    if (!fields::finite3(*v)) throw FieldError("camera", "not finite (NaN or infinity)");
  return c;
}

// The camera's ray through pixel (i, j), checked as a case's ray would be:
// a pixel centre on the eye gives no direction, and right or up so large
// that the direction overflows gives none either. A camera field error,
// not a failure of the scene's oracle.
Ray checked_pixel_ray(const Camera& cam, int i, int j) {
  const Ray r = pixel_ray(cam, i, j);
  if (!fields::finite3(r.d))
    throw RenderError("camera: pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                      "): its ray's direction overflows (corner - eye + (i + 1/2) right + (j + 1/2) up is beyond the "
                      "doubles: \"right\", \"up\" or \"corner\" too large)");
  if (r.d[0] == 0 && r.d[1] == 0 && r.d[2] == 0)
    throw RenderError("camera: pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                      "): its centre is the eye (\"corner\", \"right\" and \"up\" put it there): no direction");
  return r;
}

// Sets the scene's ray and every object's (they are the scene's).
void set_ray(Case& scene, const Ray& r) {
  auto& s = scene.as<SceneCase>();
  s.ray = r;
  for (Case& o : s.objects) *o.family->ray(o) = r;
}

// ---- pixels and colours (cli/image.hpp)

Rgb class_colour(PixelClass c) {
  switch (c) {
    case PixelClass::boundary: return palette::kNotJudged;
    case PixelClass::false_hit: return palette::kFalseHit;
    case PixelClass::false_miss: return palette::kFalseMiss;
    case PixelClass::wrong_object: return palette::kWrongOther;
    case PixelClass::wrong_root: return palette::kWrongRoot;
    case PixelClass::fault: return palette::kFault;
    case PixelClass::invalid: return palette::kInvalid;
    case PixelClass::traversal_miss: return palette::kTraversalMiss;
    case PixelClass::correct: break;
  }
  return {};
}

// What one pixel holds: the exact view and, per routine, its class and bits.
struct Pixel {
  Rgb exact = kBackground;
  std::vector<PixelClass> cls;
  std::vector<float> bits;  // NaN: not measured
};

// `traversal_bit`: the bit of the family's traversal_miss figure in
// Outcome::figures for a BVH routine (−1: none). A traversal miss is a miss
// (or a farther hit) a box test caused: drawn apart from the triangle
// test's own misses, as Ize's figure shows the holes.
PixelClass classify_pixel(const Outcome& o, int traversal_bit) {
  if (o.cls == Outcome::faulted) return PixelClass::fault;
  if (o.cls == Outcome::invalid) return PixelClass::invalid;
  if (o.cls == Outcome::boundary) return PixelClass::boundary;
  if (traversal_bit >= 0 && (o.figures >> traversal_bit & 1u)) return PixelClass::traversal_miss;
  if (o.false_hit) return PixelClass::false_hit;
  if (o.false_miss) return PixelClass::false_miss;
  if (o.wrong_other) return PixelClass::wrong_object;
  if (o.wrong_root) return PixelClass::wrong_root;
  return PixelClass::correct;
}

// The bit of figure `name` in a routine's Outcome::figures, if it counts it.
int figure_bit(const Routine& r, const char* name) {
  const auto& fs = r.family->figures();
  for (std::size_t i = 0; i < fs.size(); ++i)
    if (fs[i].name == std::string_view(name)) return r.family->counts(r, fs[i]) ? static_cast<int>(i) : -1;
  return -1;
}

int precision_of(Scalar s) { return s == Scalar::f32 ? 24 : s == Scalar::f64 ? 53 : 64; }

}  // namespace

BuiltinScene load_render_scene(const std::string& arg, std::optional<int> k) {
  if (arg.rfind("builtin:", 0) == 0) {
    const std::string name = arg.substr(8);
    auto b = builtin_scene(name, k);
    if (!b) {
      std::string names;
      for (const auto& [n, s] : builtin_scene_names()) names += (names.empty() ? "" : ", ") + n;
      throw RenderError("no built-in scene '" + valid_utf8(name) + "' (the built-in scenes: " + names + ")");
    }
    if (k) b->name += "@2^" + std::to_string(*k);
    return *b;
  }
  if (k) throw RenderError("--scale applies to built-in scenes only (a scene file is drawn where it is)");
  std::ifstream in(arg, std::ios::binary);
  if (!in) throw RenderError("cannot read '" + valid_utf8(arg) + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::exception& e) {
    std::string m = e.what();
    if (auto p = m.find("line "); p != std::string::npos) m = m.substr(p);
    throw RenderError(valid_utf8(arg) + ": invalid JSON: " + valid_utf8(m));
  }
  if (!j.is_object()) throw RenderError(valid_utf8(arg) + ": expected {\"objects\":[...],\"camera\":{...}}");
  BuiltinScene b;
  b.name = std::filesystem::path(arg).stem().string();
  try {
    b.camera = read_camera(fields::member(j, "camera"));
  } catch (const FieldError& e) {
    throw RenderError(valid_utf8(arg) + ": " + valid_utf8(e.what()));
  }
  json sc = {{"kind", "scene"},
             {"ray", {{"o", j["camera"]["eye"]}, {"d", json::array({0, 0, 1})}}},
             {"objects", j.contains("objects") ? j["objects"] : json(nullptr)}};
  ParsedLine p = parse_case_json(sc);
  if (!p.c) throw RenderError(valid_utf8(arg) + ": " + p.error);
  b.objects = p.c->as<SceneCase>().objects;
  return b;
}

json render(const BuiltinScene& scene, const RenderOptions& opt, std::ostream& log) {
  std::vector<const Routine*> rs;
  try {
    rs = select_routines(opt.routines);
  } catch (const std::invalid_argument& e) {
    throw RenderError(std::string("--routines: ") + e.what());
  }
  // Scene routines draw any scene; a scene of one object can be drawn by
  // its family's routines too (a mesh by the BVH routines), judged on the
  // object's own case with the pixel ray.
  const Family* object_family = scene.objects.size() == 1 ? scene.objects[0].family : nullptr;
  std::vector<const Routine*> scene_rs, object_rs;
  for (const Routine* r : rs)
    if (r->family == &SceneCase::family())
      scene_rs.push_back(r);
    else if (object_family && r->family == object_family)
      object_rs.push_back(r);
  rs = scene_rs;
  rs.insert(rs.end(), object_rs.begin(), object_rs.end());
  if (rs.empty())
    throw RenderError(std::string("--routines: no scene routine (scene/naive/f64, scene/robust/f32, ...)") +
                      (object_family ? " and no " + std::string(object_family->name()) +
                                           " routine (the scene's one object's family) among them"
                                     : " among them (routines of an object's family draw a scene of one object only)"));
  std::vector<int> traversal_bit;
  for (const Routine* r : rs) traversal_bit.push_back(figure_bit(*r, "traversal_miss"));
  std::error_code ec;
  std::filesystem::create_directories(opt.png_dir, ec);
  if (ec) throw RenderError("cannot make '" + opt.png_dir + "': " + ec.message());

  const Camera& cam = scene.camera;
  const int W = cam.width, H = cam.height;
  std::vector<Pixel> pixels(static_cast<std::size_t>(W) * H);
  // Every pixel's ray checked before any is drawn: a field error is said at
  // once, not after part of the image.
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) checked_pixel_ray(cam, i, j);
  const Case base = scene_of(scene.objects, pixel_ray(cam, 0, 0));
  const unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  for_each_parallel(static_cast<std::size_t>(H), threads, [&](std::size_t row) {
    Case c = base;
    const int j = static_cast<int>(row);
    for (int i = 0; i < W; ++i) {
      set_ray(c, pixel_ray(cam, i, j));
      Pixel& px = pixels[static_cast<std::size_t>(H - 1 - j) * W + i];  // row 0 of the image is the top
      // The scene's oracle when a scene routine is drawn; else only the
      // object's (a large mesh's oracle is the render's cost).
      CaseResult cr;
      int nearest = -1;
      if (!scene_rs.empty()) {
        cr = evaluate_case(c, scene_rs, opt.method, nullptr, exact::kNormal);
        nearest = cr.exact64.as<SceneResult>().nearest;
      }
      if (!object_rs.empty()) {
        CaseResult co = evaluate_case(c.as<SceneCase>().objects[0], object_rs, opt.method, nullptr, exact::kNormal);
        if (scene_rs.empty()) {
          nearest = co.exact64.has_t ? 0 : -1;
          cr.exact64 = std::move(co.exact64);
        }
        for (auto& pr : co.per_routine) cr.per_routine.push_back(std::move(pr));
      }
      const ExactAnswer& e = cr.exact64;
      if (e.boundary) {
        px.exact = kWhite;
      } else if (nearest >= 0) {
        const Ray& r = c.as<SceneCase>().ray;
        double shade = 0.6;
        if (e.normal.has_normal) {
          // f80 is always rounded for a scene (its oracle asks for it).
          const double n[3] = {static_cast<double>(e.normal.n[0].f80), static_cast<double>(e.normal.n[1].f80),
                               static_cast<double>(e.normal.n[2].f80)};
          const double len = std::sqrt(r.d[0] * r.d[0] + r.d[1] * r.d[1] + r.d[2] * r.d[2]);
          shade = 0.2 + 0.8 * std::fabs((n[0] * r.d[0] + n[1] * r.d[1] + n[2] * r.d[2]) / len);
          if (!std::isfinite(shade)) shade = 0.6;  // a direction too long for its square in double
        }
        px.exact = scaled(kPalette[nearest % 7], shade);
      }
      for (std::size_t k = 0; k < cr.per_routine.size(); ++k) {
        const auto& pr = cr.per_routine[k];
        px.cls.push_back(classify_pixel(pr.outcome, traversal_bit[k]));
        const bool measured = pr.outcome.cls == Outcome::strict && !pr.outcome.misclassified() && pr.outcome.has_error;
        px.bits.push_back(measured ? static_cast<float>(pr.outcome.err.bits) : NAN);
      }
    }
  }, "graze render: ");

  // The summary and the images.
  json out = {{"schema", "graze.render/1"}, {"scene", scene.name}, {"summary", scene.summary},
              {"width", W}, {"height", H}, {"routines", json::array()}};
  const int gap = 8, band = 52, pw = W;
  Image exact_only(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) exact_only.set(x, y, pixels[static_cast<std::size_t>(y) * W + x].exact);
  const std::string exact_file = file_part(scene.name) + "__exact.png";
  if (auto e = write_png(exact_only, (std::filesystem::path(opt.png_dir) / exact_file).string()); !e.empty())
    throw RenderError(e);
  out["exact_png"] = exact_file;
  for (std::size_t k = 0; k < rs.size(); ++k) {
    const Routine& r = *rs[k];
    const int p = precision_of(r.type);
    std::vector<PixelClass> shown;  // the legend's classes, this routine's
    if (traversal_bit[k] >= 0) shown.push_back(PixelClass::traversal_miss);
    for (PixelClass c : {PixelClass::false_hit, PixelClass::false_miss, PixelClass::wrong_object, PixelClass::wrong_root,
                         PixelClass::boundary, PixelClass::fault, PixelClass::invalid})
      if (c != PixelClass::wrong_object || r.family == &SceneCase::family()) shown.push_back(c);
    auto label_of = [](PixelClass c) {
      std::string label = to_string(c);
      std::replace(label.begin(), label.end(), '_', ' ');
      return label;
    };
    // The legend's rows, wrapped at the image's width (each entry a 10-pixel
    // swatch, its label and a gap).
    const int iw = 3 * pw + 4 * gap;
    std::vector<std::pair<int, int>> at;  // x, row
    for (int x = gap, row = 0; PixelClass c : shown) {
      const int need = 14 + 8 * static_cast<int>(label_of(c).size()) + 10;
      if (x > gap && x + need > iw) x = gap, ++row;
      at.emplace_back(x, row);
      x += need;
    }
    const int rows = at.empty() ? 1 : at.back().second + 1;
    Image im(iw, H + 2 * gap + band + 14 * (rows - 1));
    long counts[9] = {0};
    double bits_sum = 0, bits_max = 0;
    long measured = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const Pixel& px = pixels[static_cast<std::size_t>(y) * W + x];
        const PixelClass c = px.cls[k];
        ++counts[static_cast<int>(c)];
        im.set(gap + x, gap + y, px.exact);
        im.set(2 * gap + pw + x, gap + y, c == PixelClass::correct ? grey(px.exact, 0.45) : class_colour(c));
        const float b = px.bits[k];
        if (!std::isnan(b)) {
          bits_sum += b, bits_max = std::max<double>(bits_max, b), ++measured;
          im.set(3 * gap + 2 * pw + x, gap + y, heat(b / p));
        } else {
          im.set(3 * gap + 2 * pw + x, gap + y, kBackground);
        }
      }
    // The legend: the routine and the heat map's scale bar on the first
    // line, the classes' colours on the second.
    const int ly = H + 2 * gap;
    im.text(gap, ly, r.name + "  " + scene.name, kWhite);
    const int bx = 3 * gap + 2 * pw, bw = pw;
    for (int x = 0; x < bw; ++x) im.rect(bx + x, ly, 1, 10, heat(bw > 1 ? static_cast<double>(x) / (bw - 1) : 0.0));
    for (int q = 0; q <= 4; ++q) {
      const int tx = bx + (bw - 1) * q / 4;
      im.rect(tx, ly + 10, 1, 4, kWhite);
      const std::string lab = std::to_string(p * q / 4);
      const int lw = 8 * static_cast<int>(lab.size()) - 2;
      im.text(std::clamp(tx - lw / 2, bx, bx + bw - lw), ly + 16, lab, {200, 200, 200});
    }
    im.text(bx - 8 * 14, ly + 16, "BITS OF ERROR", {200, 200, 200});
    for (std::size_t q = 0; q < shown.size(); ++q) {
      const int lrow = ly + 36 + 14 * at[q].second;
      im.rect(at[q].first, lrow, 10, 10, class_colour(shown[q]));
      im.text(at[q].first + 14, lrow, label_of(shown[q]), {200, 200, 200});
    }
    const std::string file = file_part(scene.name) + "__" + file_part(r.name) + ".png";
    if (auto e = write_png(im, (std::filesystem::path(opt.png_dir) / file).string()); !e.empty()) throw RenderError(e);
    json jr = {{"routine", r.name}, {"png", file}};
    for (int c = 0; c < 8; ++c) jr["pixels"][to_string(static_cast<PixelClass>(c))] = counts[c];
    if (traversal_bit[k] >= 0) jr["pixels"]["traversal_miss"] = counts[static_cast<int>(PixelClass::traversal_miss)];
    jr["bits"] = {{"measured", measured},
                  {"mean", measured ? json(bits_sum / measured) : json(nullptr)},
                  {"max", measured ? json(bits_max) : json(nullptr)}};
    out["routines"].push_back(jr);
    log << "  " << r.name << ": ";
    if (traversal_bit[k] >= 0) log << counts[static_cast<int>(PixelClass::traversal_miss)] << " traversal misses, ";
    log << counts[static_cast<int>(PixelClass::false_hit)] << " false hits, "
        << counts[static_cast<int>(PixelClass::false_miss)] << (traversal_bit[k] >= 0 ? " other" : "") << " false misses, ";
    if (r.family == &SceneCase::family()) log << counts[static_cast<int>(PixelClass::wrong_object)] << " wrong objects, ";
    log << counts[static_cast<int>(PixelClass::wrong_root)] << " wrong roots, "
        << counts[static_cast<int>(PixelClass::boundary)] << " boundary of " << W * H << " pixels -> " << file << "\n";
  }
  return out;
}

}  // namespace graze
