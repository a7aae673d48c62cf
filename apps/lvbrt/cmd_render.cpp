// `lvbrt render SCENE -o out.png`: the Whitted renderer (docs/render.md). The PNG and the
// summary paragraph are the results (summary on stdout, --json FILE for the statistics);
// warnings and the progress bar go to stderr.

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/base/stopwatch.h"
#include "lvbrt/render/image.h"
#include "lvbrt/render/light_test_map.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/lvb/lvb_file.h"
#include "lvbrt/render/renderer.h"

namespace lvbrt::cli {
namespace {

struct RenderArgs {
  SceneArgs scene;
  KdArgs kd;
  std::string output;
  std::string json;
  std::string engine = "kdtree";
  int spp = 1;
  int max_depth = 5;
  int threads = 0;
  int tile_size = 16;
  bool quiet = false;
  std::string lvb = "off";
  std::string lvb_bounds = "cell";
  std::string lvb_file;
  bool lvb_verify = false;
  bool lvb_baseline = false;
  int lvb_debug_light = -1;
  std::string lvb_debug_image;
};

/// What LVB culling did in a kd-tree render (absent for --lvb off).
struct LvbRun {
  LvbMode mode = LvbMode::kOff;
  LvbBounds bounds = LvbBounds::kCell;
  bool verified = false;
  double preprocess_seconds = 0;  ///< 0 when the bits came from --lvb-file
  std::vector<LvbLightCounts> counts;
  std::optional<RenderStats> baseline;  ///< the same render with --lvb off (--lvb-baseline)
  bool identical_to_baseline = false;
};

struct EngineRun {
  std::string engine;
  double build_seconds = 0;
  std::filesystem::path output;
  RenderResult result;
  Image8 png;
  std::optional<LvbRun> lvb;
  std::filesystem::path debug_image;  ///< --lvb-debug-light's picture (kd-tree run only)
  int debug_light = -1;
  LightTestTotals debug_totals;
};

nlohmann::json lvb_json(const LvbRun& lvb, const RenderStats& s) {
  nlohmann::json lights = nlohmann::json::array();
  for (std::size_t i = 0; i < lvb.counts.size(); ++i) {
    const LvbLightCounts& c = lvb.counts[i];
    const LightStats& l = s.lights[i];
    const auto share = [&](std::uint64_t n) { return l.tests ? double(n) / double(l.tests) : 0.0; };
    nlohmann::json row = {{"light", i}, {"shadow_tests", l.tests}, {"culled", c.culled}, {"culling_rate", share(c.culled)}};
    if (lvb.verified) {
      // Truly unoccluded tests: traced and clear, plus culled and clear (facing away: not lit).
      const std::uint64_t unoccluded = (l.traced - l.occluded) + (c.culled - c.truly_blocked);
      row["wrong_culls"] = c.wrong;
      row["oracle_unoccluded"] = share(unoccluded);
      row["culled_over_oracle"] = unoccluded ? double(c.culled) / double(unoccluded) : 0.0;
    }
    lights.push_back(row);
  }
  nlohmann::json j = {{"mode", to_string(lvb.mode)}, {"bounds", to_string(lvb.bounds)}, {"verified", lvb.verified},
                      {"preprocess_seconds", lvb.preprocess_seconds}, {"per_light", lights},
                      {"shadow_seconds", s.times.shadow}};
  if (lvb.baseline) {
    j["shadow_seconds_without_lvb"] = lvb.baseline->times.shadow;
    j["identical_to_lvb_off"] = lvb.identical_to_baseline;
  }
  return j;
}

/// A one-line bar on stderr, redrawn when the percentage changes; only on a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
  }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  RenderProgress callback() {
    if (!enabled_) return {};
    return [this](std::size_t done, std::size_t total) {
      const int percent = static_cast<int>(100 * done / total);
      const std::lock_guard lock(mutex_);
      if (percent == last_) return;
      last_ = percent;
      drawn_ = true;
      constexpr int kWidth = 40;
      const int fill = percent * kWidth / 100;
      std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(fill, '#').c_str(),
                   std::string(kWidth - fill, '.').c_str(), percent);
      std::fflush(stderr);
    };
  }

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  int last_ = -1;
  std::mutex mutex_;
};

// out.png -> out.lvb-light2.png, unless --lvb-debug-image names the file.
std::filesystem::path debug_image_path(const RenderArgs& args) {
  if (!args.lvb_debug_image.empty()) return args.lvb_debug_image;
  std::filesystem::path p = args.output;
  p.replace_filename(p.stem().string() + ".lvb-light" + std::to_string(args.lvb_debug_light) + p.extension().string());
  return p;
}

nlohmann::json debug_json(const EngineRun& run) {
  const LightTestTotals& t = run.debug_totals;
  return {{"light", run.debug_light}, {"image", run.debug_image.string()}, {"primary_tests", t.tests},
          {"culled", t.culled}, {"wrong_culls", t.wrong}, {"pixels_with_culls", t.pixels_culled}};
}

std::filesystem::path engine_output(const std::filesystem::path& out, const std::string& engine, bool both) {
  if (!both || engine == "kdtree") return out;
  std::filesystem::path p = out;
  p.replace_filename(out.stem().string() + "." + engine + out.extension().string());
  return p;
}

// Fails before a long render rather than after it.
void check_writable(const std::filesystem::path& path) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  std::ofstream probe(path, std::ios::binary | std::ios::app);
  if (!probe) throw UsageError("cannot write '" + path.string() + "'");
}

double mrays(const RenderStats& s) { return s.wall_seconds > 0 ? double(s.rays_traced()) / s.wall_seconds / 1e6 : 0; }

nlohmann::json run_json(const EngineRun& run, const Scene& scene) {
  const RenderStats& s = run.result.stats;
  const LightStats shadow = s.shadow_totals();
  nlohmann::json lights = nlohmann::json::array();
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const LightStats& l = s.lights[i];
    const PointLight& p = scene.lights[i];
    lights.push_back({{"light", i}, {"name", p.name}, {"position", {p.position.x, p.position.y, p.position.z}},
                      {"tests", l.tests}, {"traced", l.traced}, {"occluded", l.occluded},
                      {"skipped_facing_away", l.facing_away}, {"decided_lit", l.decided_lit},
                      {"decided_occluded", l.decided_occluded}});
  }
  const PhaseTimes& t = s.times;
  const double sum = t.total() > 0 ? t.total() : 1;
  return {{"engine", run.engine},
          {"output", run.output.string()},
          {"build_seconds", run.build_seconds},
          {"wall_seconds", s.wall_seconds},
          {"threads", s.threads},
          {"mrays_per_second", mrays(s)},
          {"rays",
           {{"primary", s.primary_rays}, {"reflection", s.reflection_rays}, {"refraction", s.refraction_rays},
            {"shadow", shadow.traced}, {"total", s.rays_traced()}}},
          {"shadow_tests", shadow.tests},
          {"shadow_skipped_facing_away", shadow.facing_away},
          {"shadow_occluded", shadow.occluded},
          {"shadow_per_light", lights},
          {"lvb", run.lvb ? lvb_json(*run.lvb, s) : nlohmann::json(nullptr)},
          {"lvb_debug", run.debug_image.empty() ? nlohmann::json(nullptr) : debug_json(run)},
          {"hits",
           {{"primary", s.primary_hits}, {"reflection", s.reflection_hits}, {"refraction", s.refraction_hits},
            {"total", s.hits()}}},
          {"total_internal_reflections", s.total_internal_reflections},
          {"cut_off", s.cut_off},
          {"depth_limited", s.depth_limited},
          {"thread_seconds",
           {{"primary", t.primary}, {"secondary", t.secondary}, {"shadow", t.shadow}, {"shading", t.shading},
            {"total", t.total()}}},
          {"time_share",
           {{"primary", t.primary / sum}, {"secondary", t.secondary / sum}, {"shadow", t.shadow / sum},
            {"shading", t.shading / sum}}}};
}

void print_summary(const EngineRun& run, const Scene& scene, const RenderArgs& args) {
  const RenderStats& s = run.result.stats;
  const LightStats shadow = s.shadow_totals();
  const PhaseTimes& t = s.times;
  const double sum = t.total() > 0 ? t.total() : 1;
  std::printf(
      "Rendered %s at %dx%d (t = %g), %d spp, max depth %d, with %s on %d threads in %.3f s (build %.3f s): "
      "%llu primary, %llu reflection, %llu refraction and %llu shadow rays (%llu shadow tests for %zu lights, "
      "%llu skipped facing away, %llu occluded), %llu hits, %.2f Mrays/s. Time: primary %.1f%%, secondary %.1f%%, "
      "shadow %.1f%%, shading %.1f%% of %.3f thread-seconds. Wrote %s.\n",
      scene.source.c_str(), scene.camera.width, scene.camera.height, scene.time, args.spp, args.max_depth,
      run.engine.c_str(), s.threads, s.wall_seconds, run.build_seconds, (unsigned long long)s.primary_rays,
      (unsigned long long)s.reflection_rays, (unsigned long long)s.refraction_rays,
      (unsigned long long)shadow.traced, (unsigned long long)shadow.tests, scene.lights.size(),
      (unsigned long long)shadow.facing_away, (unsigned long long)shadow.occluded, (unsigned long long)s.hits(),
      mrays(s), 100 * t.primary / sum, 100 * t.secondary / sum, 100 * t.shadow / sum, 100 * t.shading / sum,
      t.total(), run.output.string().c_str());
  if (!run.debug_image.empty()) {
    const LightTestTotals& d = run.debug_totals;
    std::printf("Light %d at primary hits: %llu of %llu tests culled (%llu wrong), in %llu pixels; wrote %s "
                "(green: culled correctly, red: culled wrongly, grey: traced).\n",
                args.lvb_debug_light, (unsigned long long)d.culled, (unsigned long long)d.tests,
                (unsigned long long)d.wrong, (unsigned long long)d.pixels_culled, run.debug_image.string().c_str());
  }
}

// The kd-tree render with LVB culling: bits computed here (or loaded with the tree from
// --lvb-file), optionally verified ray by ray and compared with an unculled render.
void render_with_lvb(const Scene& scene, const std::vector<TriangleVertices>& triangles, const KdTreeConfig& kd,
                     const RenderOptions& options, const RenderArgs& args, LvbMode mode, LvbBounds bounds,
                     EngineRun& run, ProgressBar& bar) {
  const std::vector<Vec3d> lights = scene.light_positions();
  LvbRun lvb;
  lvb.mode = mode;
  lvb.verified = args.lvb_verify;
  KdTree built;
  LvbTable computed;
  std::optional<LvbFile> file;
  const KdTree* tree = &built;
  const LvbTable* table = &computed;
  if (!args.lvb_file.empty()) {
    file = load_lvb(args.lvb_file, triangles, lights);
    tree = &file->tree;
    table = &file->table;
    lvb.bounds = file->bounds;
  } else {
    built = KdTree::build(triangles, kd);
    run.build_seconds = built.stats().build_seconds;
    LvbResult r = compute_lvb(built, lights, {bounds, LvbMethod::kHierarchical});
    lvb.preprocess_seconds = r.seconds;
    lvb.bounds = bounds;
    computed = std::move(r.table);
  }
  const LvbShadowPolicy policy(*tree, *table, mode, args.lvb_verify);
  run.result = render(scene, *tree, options, policy, bar.callback());
  lvb.counts = policy.counts();
  if (args.lvb_baseline) {
    const RenderResult off = render(scene, *tree, options);
    lvb.baseline = off.stats;
    lvb.identical_to_baseline = off.image.pixels == run.result.image.pixels;
  }
  run.lvb = std::move(lvb);
}

void run_render(const RenderArgs& args) {
  if (args.engine != "kdtree" && args.engine != "embree" && args.engine != "both")
    throw UsageError("--engine: expected kdtree, embree or both, got '" + args.engine + "'");
  const int threads = args.threads > 0 ? args.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const bool both = args.engine == "both";
  const std::vector<std::string> engines = both ? std::vector<std::string>{"kdtree", "embree"}
                                                : std::vector<std::string>{args.engine};
  for (const std::string& e : engines) check_writable(engine_output(args.output, e, both));
  const KdTreeConfig kd = kd_config(args.kd);  // unknown preset: error before loading
  const LvbMode lvb_mode = parse_lvb_mode(args.lvb);
  const LvbBounds lvb_bounds = parse_lvb_bounds(args.lvb_bounds);
  if (lvb_mode != LvbMode::kOff && args.engine != "kdtree")
    throw UsageError("--lvb: LVB culling needs the kd-tree (--engine kdtree)");
  if (!args.lvb_file.empty() && lvb_mode == LvbMode::kOff) throw UsageError("--lvb-file: also give --lvb paper or exact");
  if (args.lvb_debug_light >= 0 && args.engine != "kdtree")
    throw UsageError("--lvb-debug-light: needs the kd-tree (--engine kdtree)");
  if (!args.lvb_debug_image.empty() && args.lvb_debug_light < 0)
    throw UsageError("--lvb-debug-image: also give --lvb-debug-light K");
  if (args.lvb_debug_light >= 0) check_writable(debug_image_path(args));

  const LoadedScene loaded = load(args.scene);
  const Scene& scene = loaded.scene;
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  RenderOptions options;
  options.spp = args.spp;
  options.max_depth = args.max_depth;
  options.tile_size = args.tile_size;
  if (args.lvb_debug_light >= static_cast<int>(scene.lights.size()))
    throw UsageError("--lvb-debug-light: " + std::to_string(args.lvb_debug_light) + " is not a light of " + scene.source +
                     " (it has " + std::to_string(scene.lights.size()) + ", numbered from 0)");
  options.light_map = args.lvb_debug_light;

  std::vector<EngineRun> runs;
  for (const std::string& e : engines) {
    EngineRun& run = runs.emplace_back();
    run.engine = e;
    run.output = engine_output(args.output, e, both);
    ProgressBar bar("render " + e);
    if (e == "kdtree" && lvb_mode != LvbMode::kOff) {
      render_with_lvb(scene, triangles, kd, options, args, lvb_mode, lvb_bounds, run, bar);
    } else if (e == "kdtree") {
      const KdTree tree = KdTree::build(triangles, kd);
      run.build_seconds = tree.stats().build_seconds;
      run.result = render(scene, tree, options, bar.callback());
    } else {
      const EmbreeScene embree(triangles, threads);
      run.build_seconds = embree.build_seconds();
      run.result = render(scene, embree, options, bar.callback());
    }
    run.png = to_srgb8(run.result.image);
    write_png(run.output, run.png);
    if (!run.result.light_map.empty()) {
      run.debug_image = debug_image_path(args);
      run.debug_light = args.lvb_debug_light;
      run.debug_totals = light_test_totals(run.result.light_map);
      write_png(run.debug_image, light_test_map_image(run.png, run.result.light_map));
    }
  }

  if (!args.quiet) {
    for (const EngineRun& run : runs) print_summary(run, scene, args);
    if (both) {
      const PhaseTimes& a = runs[0].result.stats.times;
      const PhaseTimes& b = runs[1].result.stats.times;
      const auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
      std::printf("kdtree / embree time: primary %.2f, secondary %.2f, shadow %.2f, wall %.2f; PSNR %.1f dB.\n",
                  ratio(a.primary, b.primary), ratio(a.secondary, b.secondary), ratio(a.shadow, b.shadow),
                  ratio(runs[0].result.stats.wall_seconds, runs[1].result.stats.wall_seconds),
                  psnr(runs[0].png, runs[1].png));
    }
  }

  if (!args.json.empty()) {
    nlohmann::json j = {{"scene", scene.source}, {"time", scene.time}, {"width", scene.camera.width},
                        {"height", scene.camera.height}, {"spp", args.spp}, {"max_depth", args.max_depth},
                        {"tile_size", args.tile_size}, {"threads", threads}, {"triangles", scene.triangles.size()},
                        {"lights", scene.lights.size()}, {"kd_preset", args.kd.preset}};
    j["renders"] = nlohmann::json::array();
    for (const EngineRun& run : runs) j["renders"].push_back(run_json(run, scene));
    if (both) {
      const RenderStats& a = runs[0].result.stats;
      const RenderStats& b = runs[1].result.stats;
      const auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
      j["comparison"] = {{"psnr_db", psnr(runs[0].png, runs[1].png)},
                         {"time_ratio_kdtree_over_embree",
                          {{"primary", ratio(a.times.primary, b.times.primary)},
                           {"secondary", ratio(a.times.secondary, b.times.secondary)},
                           {"shadow", ratio(a.times.shadow, b.times.shadow)},
                           {"wall", ratio(a.wall_seconds, b.wall_seconds)}}}};
    }
    std::ofstream out(args.json);
    if (!out) throw UsageError("--json: cannot write '" + args.json + "'");
    out << j.dump(2) << '\n';
  }
}

}  // namespace

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene to PNG with the Whitted ray tracer");
  add_scene_options(*cmd, args->scene);
  add_kd_options(*cmd, args->kd);
  cmd->add_option("-o,--output", args->output, "Output PNG (with --engine both, Embree's goes to NAME.embree.png)")
      ->required();
  cmd->add_option("--engine", args->engine, "Ray engine: kdtree, embree, or both (renders twice, compares)")
      ->capture_default_str();
  cmd->add_option("--spp", args->spp, "Samples per pixel, stratified on a fixed pattern")
      ->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--max-depth", args->max_depth, "Reflection/refraction bounces")
      ->check(CLI::Range(0, 64))->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--tile-size", args->tile_size, "Tile edge in pixels")->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--json", args->json, "Write statistics as JSON to FILE");
  cmd->add_flag("--quiet,-q", args->quiet, "Do not print the summary");
  auto* lvb = cmd->add_option_group("LVB", "Light visibility bit shadow-test culling (docs/lvb.md)");
  lvb->add_option("--lvb", args->lvb, "off, paper (bit 0 skips the shadow ray) or exact (bit 0 tests the leaf's own triangles)")
      ->check(CLI::IsMember({"off", "paper", "exact"}))->capture_default_str();
  lvb->add_option("--lvb-bounds", args->lvb_bounds, "Leaf box for the bits: cell or tight")
      ->check(CLI::IsMember({"cell", "tight"}))->capture_default_str();
  lvb->add_option("--lvb-file", args->lvb_file, "Use the kd-tree and bits saved by 'lvbrt lvb --save'");
  lvb->add_flag("--lvb-verify", args->lvb_verify, "Also trace every culled shadow ray and count wrong culls per light");
  lvb->add_flag("--lvb-baseline", args->lvb_baseline, "Also render with --lvb off: shadow time without LVB, image identity");
  lvb->add_option("--lvb-debug-light", args->lvb_debug_light,
                  "Also write a picture of light K's tests at primary hits: green culled, red culled wrongly (checked by a full ray), grey traced")
      ->check(CLI::NonNegativeNumber);
  lvb->add_option("--lvb-debug-image", args->lvb_debug_image, "File for --lvb-debug-light's picture (default OUT.lvb-lightK.png)");
  cmd->callback([args] { run_render(*args); });
}

}  // namespace lvbrt::cli
