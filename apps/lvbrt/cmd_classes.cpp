// `lvbrt classes SCENE`: the per-triangle visibility classes (issue 20) and what they decide
// per light: the share of triangle area proven lit, proven shadowed and left to a ray, with
// the preprocess time and the table's memory; --save writes the table for render
// --classes-file (visibility/class_file.h); --ceiling measures, on the primary shadow tests of
// the scene's view, the share the classes decide and the ceiling (render/class_ceiling.h).

#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/render/class_ceiling.h"
#include "lvbrt/render/shadow_workload.h"
#include "lvbrt/visibility/class_file.h"
#include "lvbrt/visibility/triangle_classes.h"
#include "lvbrt/base/stopwatch.h"
#include "progress.h"

namespace lvbrt::cli {
namespace {

struct ClassesArgs {
  SceneArgs scene;
  KdArgs kd;
  ClassOptions options;
  double max_memory_mb = 1024;
  bool json = false;
  std::string save;
  bool ceiling = false;
  int ceiling_grid = CeilingOptions{}.grid;
};

// On the view's primary shadow tests: what the classes decide, and the ceiling.
struct ViewCounts {
  std::uint64_t decided_lit = 0, decided_shadowed = 0;
  CeilingCounts ceiling;
  double decided_share() const {
    return ceiling.tests ? double(decided_lit + decided_shadowed) / double(ceiling.tests) : 0.0;
  }
};

std::vector<ViewCounts> view_counts(const Scene& scene, const KdTree& tree, const ClassTable& table, int depth, int grid) {
  RenderOptions primary;
  primary.max_depth = 0;
  const std::vector<ShadowTest> tests = record_shadow_tests(scene, tree, primary);
  const std::vector<CeilingCounts> ceiling = measure_class_ceiling(scene, tree, tests, {depth, grid});
  std::vector<ViewCounts> out(scene.lights.size());
  for (std::size_t l = 0; l < out.size(); ++l) out[l].ceiling = ceiling[l];
  for (const ShadowTest& t : tests) {
    const ShadowClass c = table.lookup(t.query.triangle, t.query.light, t.query.u, t.query.v);
    out[t.query.light].decided_lit += c == ShadowClass::kLit;
    out[t.query.light].decided_shadowed += c == ShadowClass::kShadowed;
  }
  return out;
}

// Shares of the light's classified area (0 for a light no triangle faces).
struct Shares {
  double lit = 0, shadowed = 0, test = 0;
};
Shares shares_of(const LightClassStats& s) {
  const double area = s.area_lit + s.area_shadowed + s.area_test;
  if (area <= 0) return {};
  return {s.area_lit / area, s.area_shadowed / area, s.area_test / area};
}

ViewCounts total_of(const std::vector<ViewCounts>& view) {
  ViewCounts all;
  for (const ViewCounts& v : view) {
    all.decided_lit += v.decided_lit, all.decided_shadowed += v.decided_shadowed;
    all.ceiling.tests += v.ceiling.tests, all.ceiling.parts += v.ceiling.parts, all.ceiling.rays += v.ceiling.rays;
    all.ceiling.uniform_lit += v.ceiling.uniform_lit, all.ceiling.uniform_shadowed += v.ceiling.uniform_shadowed;
  }
  return all;
}

void run_classes(const CLI::App& cmd, ClassesArgs args) {
  if (!args.ceiling) refuse_if_given(cmd, {"--ceiling-grid"}, "only with --ceiling");
  if (args.options.max_depth == 0) refuse_if_given(cmd, {"--min-edge"}, "parts are split only with --depth 1 or more");
  const double bytes = args.max_memory_mb * 1024 * 1024;
  args.options.max_bytes = bytes >= double(std::numeric_limits<std::size_t>::max()) ? std::numeric_limits<std::size_t>::max()
                                                                                     : static_cast<std::size_t>(bytes);
  const KdTreeConfig kd = kd_config(args.kd);  // an unknown preset fails before loading
  if (args.json && args.save == "-") throw UsageError("--save -: standard output carries --json's report; name a file");
  Outputs outputs;
  OutputFile* save = args.save.empty() ? nullptr : &outputs.add("--save", args.save);
  std::FILE* report = outputs.report();
  const LoadedScene loaded = load(args.scene);
  const Scene& scene = loaded.scene;
  const std::vector<Vec3f> lights = scene.light_positions_float();
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  // The root entries are stored whatever the budget; a budget below them would be exceeded.
  const double root_bytes = double(triangles.size()) * double(lights.size()) * sizeof(std::uint32_t);
  if (double(args.options.max_bytes) < root_bytes) {
    char given[32], need[64];
    std::snprintf(given, sizeof given, "%g MiB", args.max_memory_mb);
    std::snprintf(need, sizeof need, "%.0f bytes, %.4g MiB", root_bytes, root_bytes / (1024 * 1024));
    throw UsageError(std::string("--max-memory: ") + given + " cannot hold the root classes (" +
                     count_of(triangles.size(), "triangle") + " x " + count_of(lights.size(), "light") +
                     " x 4 bytes = " + need + ")");
  }
  const KdTree tree = KdTree::build(triangles, kd);
  ClassResult r;
  {
    Progress progress("classes");
    r = compute_triangle_classes(tree, lights, args.options,
                                 progress.callback());
  }

  std::vector<ViewCounts> view;
  Stopwatch ceiling_clock;
  if (args.ceiling) {
    if (!quiet()) std::fprintf(stderr, "lvbrt: sampling the ceiling at %dx%d\n", scene.camera.width, scene.camera.height);
    view = view_counts(scene, tree, r.table, args.options.max_depth, args.ceiling_grid);
  }
  const double ceiling_seconds = ceiling_clock.seconds();

  if (save) {
    save->write(encode_classes(make_class_file(scene.source, tree, lights, args.options, r.table)));
    outputs.commit_all();
    if (!quiet() && !save->is_stdout()) std::fprintf(stderr, "lvbrt: wrote the classes to %s\n", args.save.c_str());
  }

  if (args.json) {
    nlohmann::json j = json_document("lvbrt.classes", 1);
    j.update({{"scene", scene.source},
              {"triangles", scene.triangles.size()},
              {"lights", lights.size()},
              {"kd_preset", args.kd.preset},
              {"max_depth", args.options.max_depth},
              {"min_edge", args.options.min_edge},
              {"max_bytes", args.options.max_bytes},
              {"saved", args.save.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.save)},
              {"memory_bytes", r.table.memory_bytes()},
              {"budget_reached", r.budget_reached},
              {"seconds", r.seconds},
              {"kd_build_seconds", tree.stats().build_seconds}});
    j["per_light"] = nlohmann::json::array();
    for (std::size_t l = 0; l < lights.size(); ++l) {
      const LightClassStats& s = r.lights[l];
      const Shares share = shares_of(s);
      j["per_light"].push_back({{"light", l},
                                {"area_lit", share.lit},
                                {"area_shadowed", share.shadowed},
                                {"area_test", share.test},
                                {"parts", {{"lit", s.parts_lit}, {"shadowed", s.parts_shadowed}, {"test", s.parts_test}}},
                                {"splits", s.splits},
                                {"merged", s.merged},
                                {"candidates", s.candidates}});
      if (args.ceiling) {
        const ViewCounts& v = view[l];
        j["per_light"].back()["view"] = {{"tests", v.ceiling.tests},
                                         {"decided_lit", v.decided_lit},
                                         {"decided_shadowed", v.decided_shadowed},
                                         {"decided_share", v.decided_share()},
                                         {"ceiling_lit", v.ceiling.uniform_lit},
                                         {"ceiling_shadowed", v.ceiling.uniform_shadowed},
                                         {"ceiling_share", v.ceiling.share()},
                                         {"ceiling_parts", v.ceiling.parts},
                                         {"ceiling_rays", v.ceiling.rays}};
      }
    }
    if (args.ceiling) {
      const ViewCounts all = total_of(view);
      j["view"] = {{"width", scene.camera.width},   {"height", scene.camera.height},
                   {"tests", all.ceiling.tests},    {"decided_share", all.decided_share()},
                   {"ceiling_share", all.ceiling.share()}, {"ceiling_grid", args.ceiling_grid},
                   {"ceiling_seconds", ceiling_seconds}};
    }
    write_stdout(j.dump(2) + '\n');
    return;
  }
  std::fprintf(report, "%s: %s, %s; depth limit %d\n", scene.source.c_str(), count_of(scene.triangles.size(), "triangle").c_str(),
              count_of(lights.size(), "light").c_str(), args.options.max_depth);
  std::fprintf(report, "%5s %9s %9s %9s %10s %12s\n", "light", "lit", "shadowed", "test", "splits", "candidates");
  for (std::size_t l = 0; l < lights.size(); ++l) {
    const LightClassStats& s = r.lights[l];
    const Shares share = shares_of(s);
    std::fprintf(report, "%5zu %8.2f%% %8.2f%% %8.2f%% %10llu %12llu\n", l, 100 * share.lit, 100 * share.shadowed, 100 * share.test,
                (unsigned long long)s.splits, (unsigned long long)s.candidates);
  }
  std::fprintf(report, "preprocess %.3f s; table %.1f MiB%s (shares are of triangle area, each light's lit side)\n", r.seconds,
              double(r.table.memory_bytes()) / (1024 * 1024), r.budget_reached ? "; memory budget reached" : "");
  if (!args.ceiling) return;
  std::fprintf(report, "primary shadow tests at %dx%d, decided by the classes and the ceiling (parts at depth %d found uniform by %d rays each):\n",
               scene.camera.width, scene.camera.height, args.options.max_depth,
               (args.ceiling_grid + 1) * (args.ceiling_grid + 2) / 2);
  std::fprintf(report, "%5s %10s %9s %9s %9s\n", "light", "tests", "decided", "ceiling", "of it");
  const auto row = [&](const char* name, const ViewCounts& v) {
    const double ceiling = v.ceiling.share();
    std::fprintf(report, "%5s %10llu %8.2f%% %8.2f%% %8.2f%%\n", name, (unsigned long long)v.ceiling.tests,
                 100 * v.decided_share(), 100 * ceiling, ceiling > 0 ? 100 * v.decided_share() / ceiling : 0.0);
  };
  for (std::size_t l = 0; l < view.size(); ++l) row(std::to_string(l).c_str(), view[l]);
  row("all", total_of(view));
  std::fprintf(report, "ceiling sampled in %.3f s\n", ceiling_seconds);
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
  cmd->add_option("--save", args->save, "Write the classes to FILE (for render --classes-file; - for stdout)");
  cmd->add_flag("--ceiling", args->ceiling,
                "Also measure, on the view's primary shadow tests, the share decided and the ceiling (parts at the depth limit found uniform by sampling)");
  cmd->add_option("--ceiling-grid", args->ceiling_grid, "Ceiling samples per part edge ((G+1)(G+2)/2 rays per part)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print JSON on stdout");
  cmd->callback([args, cmd] { run_classes(*cmd, *args); });
}

}  // namespace lvbrt::cli
