// cli/cmd_list.cpp — graze list: routines, generators, transforms and scenes, by family
#include "cli/commands.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "cli/render.hpp"
#include "gen/generators.hpp"
#include "gen/transforms.hpp"
#include "src/families/strategies.hpp"
#include "src/routines.hpp"

#include "cli/common.hpp"

namespace graze::cli {
namespace {

using nlohmann::json;

int cmd_list() {
  std::cout << "routines (family/variant/type; each variant for f32, f64, f80):\n";
  std::string last;
  const Family* family = nullptr;
  auto strategies_of = [&](const Family* f) {
    if (!f || !f->transformable()) return;
    for (const auto& [suffix, summary] : strategies()) {
      if (suffix == "@world" && !f->world_strategy()) continue;
      const std::string fv = std::string(f->name()) + "/*" + suffix;
      std::printf("  %-28s %s (each routine above, on transformed cases)\n", fv.c_str(), summary.c_str());
    }
  };
  for (const auto& r : routines()) {
    if (r.variant.find('@') != std::string::npos) continue;  // listed once per family below
    if (r.family != family && r.plugin.empty()) strategies_of(family), family = r.family;
    std::string fv = std::string(r.family->name()) + "/" + r.variant;
    if (fv == last) continue;
    last = fv;
    std::printf("  %-28s %s\n", fv.c_str(), r.summary.c_str());
  }
  strategies_of(family);
  std::cout << "generators:\n";
  for (const auto& g : gen::generators()) std::printf("  %-28s %s\n", g.name.c_str(), g.summary.c_str());
  std::printf("  %-28s %s\n", "NAME@KIND",
              ("any ray family's generator NAME under a transform; KIND is " + gen::transform_kind_names() +
               " (gen/transforms.hpp)").c_str());
  std::cout << "transformed generators the audits run:\n";
  for (const auto& g : gen::audited_transforms()) std::printf("  %s\n", g.c_str());
  std::cout << "scenes (graze render builtin:NAME):\n";
  for (const auto& [name, summary] : builtin_scene_names())
    std::printf("  %-28s %s\n", name.c_str(), summary.c_str());
  return kOk;
}

class List : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* list = app.add_subcommand("list", "routines and generators, by family");
    plugins_.add_to(list);
    return list;
  }
  int run() override {
    return plugins_.load("list") ? cmd_list() : kUsage;
  }

 private:

  PluginArgs plugins_;
};

}  // namespace

std::unique_ptr<Command> list_command() { return std::make_unique<List>(); }

}  // namespace graze::cli
