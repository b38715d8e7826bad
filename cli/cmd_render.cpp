// cli/cmd_render.cpp — graze render: a scene drawn pixel by pixel: the exact view beside each routine's error map, as PNG images
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/render.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

int cmd_render(const std::string& scene, const RenderOptions& o, int scale, const std::string& js) {
  try {
    std::error_code ec;
    std::filesystem::create_directories(o.png_dir, ec);  // before --json, which may be in it
    OutputFile out_js(js);
    if (!out_js.opened()) throw RenderError("cannot write '" + out_js.path() + "'");
    const auto s = load_render_scene(scene, scale >= 0 ? std::optional<int>(scale) : std::nullopt);
    std::cerr << "graze render: " << s.name << ", " << s.camera.width << " x " << s.camera.height << " pixels\n";
    const json r = render(s, o, std::cout);
    if (out_js.wanted())
      if (std::string e = out_js.write_and_close(dump_json(r, 1) + "\n"); !e.empty()) throw RenderError(e);
  } catch (const RenderError& e) {
    std::cerr << "graze render: " << e.what() << '\n';
    return kUsage;
  }
  return kOk;
}

class Render : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* renderc = app.add_subcommand("render", "a scene drawn pixel by pixel: the exact view beside each routine's "
                                                 "error map and bits of error, as PNG images");
    renderc->add_option("scene", render_scene, "builtin:NAME (see 'graze list') or a scene file "
                                               "{\"objects\":[...],\"camera\":{...}}")
        ->required();
    renderc->add_option("--routines", render_opts.routines, "scene routines (default scene/*)");
    renderc->add_option("--png", render_opts.png_dir, "the folder the images are written to")->required();
    renderc->add_option("--scale", render_scale, "K: a built-in scene 2^K from the origin (0 to 600)")
        ->check(CLI::Range(0, 600));
    renderc->add_option("--threads", render_opts.threads, "worker threads (default: all cores)")->check(CLI::Range(1, 256));
    renderc->add_option("--json", render_json, "write the summary here (schema graze.render/1)");
    add_oracle_option(renderc, render_oracle);
    return renderc;
  }
  int run() override {
    render_opts.method = method_of(render_oracle);
    return cmd_render(render_scene, render_opts, render_scale, render_json);
  }

 private:
  std::string render_scene, render_json, render_oracle = "filtered";
  RenderOptions render_opts;
  int render_scale = -1;
};

}  // namespace

std::unique_ptr<Command> render_command() { return std::make_unique<Render>(); }

}  // namespace graze::cli
