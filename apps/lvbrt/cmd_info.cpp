// `lvbrt info SCENE [--time T] [--json]`

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/accel/kdtree.h"

namespace lvbrt::cli {
namespace {

struct InfoArgs {
  SceneArgs scene;
  KdArgs kd;
  bool accel = false;
  bool json = false;
};

nlohmann::json accel_json(const KdTree& tree, const std::string& preset) {
  const KdTreeStats& s = tree.stats();
  const KdTreeConfig& c = tree.config();
  return {{"preset", preset},
          {"config",
           {{"traversal_cost", c.traversal_cost}, {"intersection_cost", c.intersection_cost},
            {"empty_bonus", c.empty_bonus}, {"bonus_includes_traversal", c.bonus_includes_traversal},
            {"max_depth", c.depth_limit(s.triangles)}, {"depth_base", c.depth_base}, {"leaf_triangles", c.leaf_triangles},
            {"max_leaf_triangles", c.max_leaf_triangles}, {"bad_refine_limit", c.bad_refine_limit}}},
          {"nodes", s.nodes},
          {"leaves", s.leaves},
          {"empty_leaves", s.empty_leaves},
          {"nonempty_leaves", s.leaves - s.empty_leaves},
          {"max_leaf_depth", s.max_leaf_depth},
          {"mean_leaf_depth", s.mean_leaf_depth},
          {"mean_triangles_per_nonempty_leaf", s.mean_triangles_per_nonempty_leaf},
          {"references_per_triangle", s.references_per_triangle},
          {"sah_cost", s.sah_cost},
          {"build_seconds", s.build_seconds},
          {"memory_bytes", s.memory_bytes}};
}

void print_accel(const KdTree& tree, const std::string& preset) {
  const KdTreeStats& s = tree.stats();
  std::printf("kd-tree      preset '%s': %zu nodes, %zu leaves (%zu empty, %zu non-empty)\n", preset.c_str(), s.nodes,
              s.leaves, s.empty_leaves, s.leaves - s.empty_leaves);
  std::printf("             leaf depth max %u, mean %.2f; %.2f triangles per non-empty leaf; %.2f references per triangle\n",
              s.max_leaf_depth, s.mean_leaf_depth, s.mean_triangles_per_nonempty_leaf, s.references_per_triangle);
  std::printf("             SAH cost %.2f; build %.3f s; %.1f MiB\n", s.sah_cost, s.build_seconds,
              double(s.memory_bytes) / (1 << 20));
}

nlohmann::json vec_json(const Vec3d& v) { return {v.x, v.y, v.z}; }
nlohmann::json vec_json(const Vec3f& v) { return {v.x, v.y, v.z}; }

nlohmann::json info_json(const LoadedScene& s) {
  const SceneDescription& d = s.description;
  const Scene& sc = s.scene;
  const Aabbf b = sc.bounds();
  nlohmann::json lights = nlohmann::json::array();
  for (const PointLight& l : sc.lights)
    lights.push_back({{"position", vec_json(l.position)}, {"color", {l.color.r, l.color.g, l.color.b}}, {"name", l.name}});
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& w : s.diagnostics.warnings())
    warnings.push_back({{"kind", w.kind}, {"where", w.first.str()}, {"message", w.message}, {"count", w.count}});
  const Camera& c = sc.camera;
  return {
      {"scene", d.source},
      {"time", sc.time},
      {"triangles", sc.triangles.size()},
      {"triangles_in_files", d.stats.triangles_in_files},
      {"zero_area_dropped", d.stats.zero_area_dropped},
      {"hidden_at_time", sc.stats.hidden_triangles},
      {"degenerate_after_transform", sc.stats.degenerate_dropped},
      {"vertices", sc.positions.size()},
      {"meshes", sc.meshes.size()},
      {"materials", sc.materials.size()},
      {"textures", sc.textures.size()},
      {"animations", d.animations.size()},
      {"transform_nodes", d.nodes.size()},
      {"files_read", d.stats.files_read},
      {"includes_expanded", d.stats.includes_expanded},
      {"lights", lights},
      {"camera",
       {{"from", vec_json(c.from)}, {"at", vec_json(c.at)}, {"up", vec_json(c.up)}, {"fov_y_deg", c.fov_y_deg},
        {"hither", c.hither}, {"width", c.width}, {"height", c.height}, {"animated", d.camera_animation != kNoIndex}}},
      {"bounds", b.empty() ? nlohmann::json(nullptr) : nlohmann::json{{"min", vec_json(b.lo)}, {"max", vec_json(b.hi)}}},
      {"load_seconds", d.stats.load_seconds},
      {"snapshot_seconds", s.snapshot_seconds},
      {"warnings", warnings},
  };
}

std::string fmt(const char* format, auto... values) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, values...);
  return buf;
}

std::string vec_text(const Vec3d& v) { return fmt("(%.6g, %.6g, %.6g)", v.x, v.y, v.z); }
std::string vec_text(const Vec3f& v) { return vec_text(Vec3d(v)); }

void print_text(const LoadedScene& s) {
  const SceneDescription& d = s.description;
  const Scene& sc = s.scene;
  const Camera& c = sc.camera;
  const Aabbf b = sc.bounds();
  std::cout << "scene        " << d.source << "  (t = " << sc.time << ")\n"
            << "triangles    " << sc.triangles.size() << "  (in files " << d.stats.triangles_in_files
            << ", zero-area dropped " << d.stats.zero_area_dropped;
  if (sc.stats.hidden_triangles) std::cout << ", hidden at this time " << sc.stats.hidden_triangles;
  if (sc.stats.degenerate_dropped) std::cout << ", degenerate after transform " << sc.stats.degenerate_dropped;
  std::cout << ")\n"
            << "vertices     " << sc.positions.size() << '\n'
            << "meshes       " << sc.meshes.size() << "  (" << d.nodes.size() << " transform blocks, "
            << d.animations.size() << " animations)\n"
            << "materials    " << sc.materials.size() << '\n'
            << "textures     " << sc.textures.size() << '\n'
            << "lights       " << sc.lights.size() << '\n';
  for (std::size_t i = 0; i < sc.lights.size(); ++i) {
    const PointLight& l = sc.lights[i];
    std::cout << "  " << i << ": " << vec_text(l.position) << fmt("  colour (%.3g, %.3g, %.3g)", l.color.r, l.color.g, l.color.b)
              << (l.name.empty() ? "" : "  '" + l.name + "'") << '\n';
  }
  std::cout << "camera       from " << vec_text(c.from) << " at " << vec_text(c.at) << " up " << vec_text(c.up) << '\n'
            << "             fov " << c.fov_y_deg << " deg, hither " << c.hither << ", " << c.width << "x" << c.height
            << (d.camera_animation != kNoIndex ? ", keyframed" : "") << '\n'
            << "bounds       " << (b.empty() ? std::string("(empty)") : vec_text(b.lo) + " - " + vec_text(b.hi)) << '\n'
            << "load time    " << fmt("%.3f s", d.stats.load_seconds) << "  (" << d.stats.files_read << " files, "
            << d.stats.includes_expanded << " includes; snapshot " << fmt("%.3f s", s.snapshot_seconds) << ")\n";
}

}  // namespace

void register_info(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Load a scene and print what it holds");
  add_scene_options(*cmd, args->scene);
  cmd->add_flag("--accel", args->accel, "Also build the kd-tree and print its statistics");
  add_kd_options(*cmd, args->kd);
  cmd->add_flag("--json", args->json, "Print JSON on stdout instead of text");
  cmd->callback([args, cmd] {
    if (!args->accel) refuse_if_given(*cmd, kd_option_names(), "only with --accel (info builds no kd-tree without it)");
    const KdTreeConfig config = kd_config(args->kd);  // an unknown preset fails before loading
    const LoadedScene s = load(args->scene);
    std::optional<KdTree> tree;
    if (args->accel) tree = KdTree::build(s.scene.triangle_vertices(), config);
    if (args->json) {
      nlohmann::json j = json_document("lvbrt.info", 1);
      j.update(info_json(s));
      if (tree) j["accel"] = accel_json(*tree, args->kd.preset);
      write_stdout(j.dump(2) + '\n');
    } else {
      print_text(s);
      if (tree) print_accel(*tree, args->kd.preset);
    }
  });
}

}  // namespace lvbrt::cli
