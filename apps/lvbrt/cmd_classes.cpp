// `lvbrt classes SCENE`: the per-triangle visibility classes (issue 20) and what they decide
// per light: the share of triangle area proven lit, proven shadowed and left to a ray, with
// the preprocess time and the table's memory.

#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/visibility/triangle_classes.h"

namespace lvbrt::cli {
namespace {

struct ClassesArgs {
  SceneArgs scene;
  KdArgs kd;
  ClassOptions options;
  double max_memory_mb = 1024;
  bool json = false;
};

void run_classes(ClassesArgs args) {
  args.options.max_bytes = static_cast<std::size_t>(args.max_memory_mb * 1024 * 1024);
  const LoadedScene loaded = load(args.scene);
  const Scene& scene = loaded.scene;
  const KdTree tree = KdTree::build(scene.triangle_vertices(), kd_config(args.kd));
  std::vector<Vec3f> lights;
  for (const PointLight& l : scene.lights) lights.push_back(Vec3f(l.position));
  const ClassResult r = compute_triangle_classes(tree, lights, args.options);

  if (args.json) {
    nlohmann::json j = {{"scene", scene.source},
                        {"triangles", scene.triangles.size()},
                        {"lights", lights.size()},
                        {"max_depth", args.options.max_depth},
                        {"min_edge", args.options.min_edge},
                        {"memory_bytes", r.table.memory_bytes()},
                        {"budget_reached", r.budget_reached},
                        {"seconds", r.seconds},
                        {"kd_build_seconds", tree.stats().build_seconds}};
    for (std::size_t l = 0; l < lights.size(); ++l) {
      const LightClassStats& s = r.lights[l];
      const double area = s.area_lit + s.area_shadowed + s.area_test;
      j["per_light"].push_back({{"light", l},
                                {"area_lit", s.area_lit / area},
                                {"area_shadowed", s.area_shadowed / area},
                                {"area_test", s.area_test / area},
                                {"parts", {{"lit", s.parts_lit}, {"shadowed", s.parts_shadowed}, {"test", s.parts_test}}},
                                {"splits", s.splits},
                                {"candidates", s.candidates}});
    }
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("%s: %zu triangles, %zu lights; depth limit %d\n", scene.source.c_str(), scene.triangles.size(),
              lights.size(), args.options.max_depth);
  std::printf("%5s %9s %9s %9s %10s %12s\n", "light", "lit", "shadowed", "test", "splits", "candidates");
  for (std::size_t l = 0; l < lights.size(); ++l) {
    const LightClassStats& s = r.lights[l];
    const double area = s.area_lit + s.area_shadowed + s.area_test;
    std::printf("%5zu %8.2f%% %8.2f%% %8.2f%% %10llu %12llu\n", l, 100 * s.area_lit / area,
                100 * s.area_shadowed / area, 100 * s.area_test / area, (unsigned long long)s.splits,
                (unsigned long long)s.candidates);
  }
  std::printf("preprocess %.3f s; table %.1f MiB%s (shares are of triangle area, each light's lit side)\n", r.seconds,
              double(r.table.memory_bytes()) / (1024 * 1024), r.budget_reached ? "; memory budget reached" : "");
}

}  // namespace

void register_classes(CLI::App& app) {
  auto args = std::make_shared<ClassesArgs>();
  CLI::App* cmd = app.add_subcommand("classes", "Compute the per-triangle visibility classes and report them per light");
  add_scene_options(*cmd, args->scene);
  add_kd_options(*cmd, args->kd);
  cmd->add_option("--depth", args->options.max_depth, "Subdivision levels below each triangle")
      ->check(CLI::Range(0, 12))
      ->capture_default_str();
  cmd->add_option("--min-edge", args->options.min_edge, "Parts with a shorter longest edge are not split (world units)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--max-memory", args->max_memory_mb, "Table memory limit in MiB (subdivision stops there)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON on stdout");
  cmd->callback([args] { run_classes(*args); });
}

}  // namespace lvbrt::cli
