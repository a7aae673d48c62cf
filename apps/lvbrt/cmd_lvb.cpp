// `lvbrt lvb SCENE`: the LVB preprocess and its per-light leaf-culling table (the paper's Table 4).

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvb_options.h"
#include "lvbrt/accel/kdtree_io.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/lvb/lvb_file.h"

namespace lvbrt::cli {
namespace {

struct LvbArgs {
  SceneArgs scene;
  KdArgs kd;
  std::string bounds = kDefaultLvbBounds;
  std::string test = kDefaultLvbTest;
  bool reference = false;
  bool json = false;
  std::string save;
};

void run_lvb(const LvbArgs& args) {
  const LvbBounds bounds = parse_lvb_bounds(args.bounds);
  const BlockerTest test = parse_blocker_test(args.test);
  if (!safe_for_rendering(test) && !args.save.empty())
    throw UsageError("--save: bits of --lvb-test " + args.test + " are not safe for rendering (a study mode); not saved");
  const KdTreeConfig config = kd_config(args.kd);  // an unknown preset fails before loading
  if (args.json && args.save == "-") throw UsageError("--save -: standard output carries --json's report; name a file");
  Outputs outputs;
  OutputFile* save = args.save.empty() ? nullptr : &outputs.add("--save", args.save);
  std::FILE* report = outputs.report();
  const LoadedScene loaded = load(args.scene);
  const Scene& scene = loaded.scene;
  const KdTree tree = KdTree::build(scene.triangle_vertices(), config);
  const std::vector<Vec3d> lights = scene.light_positions();

  const LvbResult hier = compute_lvb(tree, lights, {bounds, LvbMethod::kHierarchical, test});
  std::optional<LvbResult> ref;
  if (args.reference) {
    ref = compute_lvb(tree, lights, {bounds, LvbMethod::kReference, test});
    if (!(ref->table == hier.table)) throw std::runtime_error("reference and hierarchical LVB bits differ (a bug)");
  }
  const std::size_t all = tree.leaves().size(), nonempty = hier.nonempty_leaves;
  if (save) {
    const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
    save->write(encode_lvb(LvbFile{scene.source, triangles_fingerprint(triangles), lights, bounds, tree, hier.table}));
    outputs.commit_all();
    if (!quiet() && !save->is_stdout())
      std::fprintf(stderr, "lvbrt: wrote the kd-tree and its LVB bits to %s\n", args.save.c_str());
  }

  if (args.json) {
    nlohmann::json j = json_document("lvbrt.lvb", 1);
    j.update({{"scene", scene.source}, {"bounds", to_string(bounds)}, {"kd_preset", args.kd.preset},
              {"triangles", scene.triangles.size()}, {"leaves", all}, {"nonempty_leaves", nonempty},
              {"lights", lights.size()}, {"margin", hier.margin}, {"memory_bytes", hier.table.memory_bytes()},
              {"kd_build_seconds", tree.stats().build_seconds},
              {"seconds", {{"hierarchical", hier.seconds}, {"reference", ref ? nlohmann::json(ref->seconds) : nlohmann::json(nullptr)}}}});
    add_lvb_test_json(j, test);
    for (std::size_t l = 0; l < lights.size(); ++l) {
      const LvbLightStats& s = hier.per_light[l];
      j["per_light"].push_back({{"light", l},
                                {"position", {lights[l].x, lights[l].y, lights[l].z}},
                                {"culled_leaves", s.culled_leaves},
                                {"culled_of_nonempty", double(s.culled_leaves) / double(std::max<std::size_t>(nonempty, 1))},
                                {"culled_of_all", double(s.culled_leaves) / double(std::max<std::size_t>(all, 1))},
                                {"frustum_cases", {s.frustum_cases[0], s.frustum_cases[1], s.frustum_cases[2], s.frustum_cases[3]}},
                                {"box_tests_hierarchical", s.box_tests},
                                {"candidates_reference", ref ? nlohmann::json(ref->per_light[l].candidates) : nlohmann::json(nullptr)}});
    }
    write_stdout(j.dump(2) + '\n');
    return;
  }
  std::fprintf(report, "%s: %zu triangles; kd preset '%s': %zu leaves (%zu non-empty); %s; %s bounds%s\n",
               scene.source.c_str(), scene.triangles.size(), args.kd.preset.c_str(), all, nonempty,
               count_of(lights.size(), "light").c_str(), to_string(bounds), lvb_test_note(test).c_str());
  std::fprintf(report, "%5s %10s %9s %9s   %-27s %12s %s\n", "light", "culled", "/nonempty", "/all", "frustums 0/1/2/3",
               "box tests", ref ? "candidates (reference)" : "");
  for (std::size_t l = 0; l < lights.size(); ++l) {
    const LvbLightStats& s = hier.per_light[l];
    char cases[64];
    std::snprintf(cases, sizeof cases, "%llu/%llu/%llu/%llu", (unsigned long long)s.frustum_cases[0],
                  (unsigned long long)s.frustum_cases[1], (unsigned long long)s.frustum_cases[2],
                  (unsigned long long)s.frustum_cases[3]);
    std::fprintf(report, "%5zu %10llu %8.2f%% %8.2f%%   %-27s %12llu", l, (unsigned long long)s.culled_leaves,
                 100.0 * double(s.culled_leaves) / double(std::max<std::size_t>(nonempty, 1)),
                 100.0 * double(s.culled_leaves) / double(std::max<std::size_t>(all, 1)), cases,
                 (unsigned long long)s.box_tests);
    if (ref) std::fprintf(report, " %llu", (unsigned long long)ref->per_light[l].candidates);
    std::fprintf(report, "\n");
  }
  std::fprintf(report, "preprocess: hierarchical %.3f s", hier.seconds);
  if (ref) std::fprintf(report, ", reference %.3f s (%.1fx), bits identical", ref->seconds, ref->seconds / std::max(hier.seconds, 1e-9));
  std::fprintf(report, "; %zu bytes of bits; margin %.3g\n", hier.table.memory_bytes(), hier.margin);
}

}  // namespace

void register_lvb(CLI::App& app) {
  auto args = std::make_shared<LvbArgs>();
  CLI::App* cmd = app.add_subcommand("lvb", "Compute light visibility bits and report leaf culling per light");
  add_scene_options(*cmd, args->scene);
  add_kd_options(*cmd, args->kd);
  cmd->add_option("--lvb-bounds", args->bounds, "Leaf box: cell (the paper) or tight")->check(CLI::IsMember({"cell", "tight"}))->capture_default_str();
  add_lvb_test_option(*cmd, args->test);
  cmd->add_flag("--reference", args->reference, "Also run the paper's O(n^2) reference loop, time it and check the bits agree");
  cmd->add_option("--save", args->save, "Write the kd-tree and the bits to FILE (for render --lvb-file; - for stdout)");
  cmd->add_flag("--json", args->json, "Print JSON on stdout");
  cmd->callback([args] { run_lvb(*args); });
}

}  // namespace lvbrt::cli
