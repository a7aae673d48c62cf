// `lvbrt render SCENE -o out.png`: the Whitted renderer (docs/render.md). The image and the
// summary paragraph are the results (summary on stdout, --json FILE for the statistics);
// warnings and progress go to stderr.

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvb_options.h"
#include "lvbrt/accel/embree_scene.h"
#include "lvbrt/accel/kdtree.h"
#include "lvbrt/base/host_memory.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/lvb/lvb_file.h"
#include "lvbrt/render/image_file.h"
#include "lvbrt/render/light_test_map.h"
#include "lvbrt/render/renderer.h"
#include "lvbrt/visibility/class_file.h"
#include "lvbrt/visibility/triangle_classes.h"
#include "progress.h"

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
  double exposure = 0;
  std::string exr_pixel = "half";
  std::string lvb = "off";
  std::string lvb_bounds = kDefaultLvbBounds;
  std::string lvb_test = kDefaultLvbTest;
  std::string lvb_file;
  bool lvb_verify = false;
  bool lvb_baseline = false;
  int lvb_debug_light = -1;
  std::string lvb_debug_image;
  int classes_depth = ClassOptions{}.max_depth;
  bool classes_depth_given = false;
  std::string classes_file;  ///< --classes-file: the table saved by 'lvbrt classes --save'
  int cache_grid = ShadowCacheOptions{}.grid;
};

/// The options once checked against each other.
struct RenderPlan {
  std::vector<std::string> engines;
  bool both = false;
  LvbMode lvb_mode = LvbMode::kOff;
  LvbBounds lvb_bounds = LvbBounds::kTight;
  BlockerTest lvb_test = BlockerTest::kConservative;
  bool classes = false;  ///< --lvb classes: the per-triangle visibility classes, on either engine
  bool cache = false;    ///< --lvb cache or classes+cache: the shadow cache (after the classes), either engine
  ImageEncoding encoding;
};

/// What LVB culling did in a kd-tree render (absent for --lvb off).
struct LvbRun {
  LvbMode mode = LvbMode::kOff;
  LvbBounds bounds = LvbBounds::kCell;
  BlockerTest test = BlockerTest::kConservative;  ///< --lvb-test; files hold conservative bits only
  bool verified = false;
  double preprocess_seconds = 0;  ///< 0 when the bits came from --lvb-file
  std::vector<LvbLightCounts> counts;
  std::optional<RenderStats> baseline;  ///< the same render with --lvb off (--lvb-baseline)
  bool identical_to_baseline = false;
};

/// What the per-triangle visibility classes did in a render (--lvb classes).
struct ClassRun {
  int depth = 0;
  double preprocess_seconds = 0;  ///< 0 when the classes came from --classes-file
  std::size_t memory_bytes = 0;
  bool verified = false;
  std::vector<ClassLightCounts> counts;
  std::optional<RenderStats> baseline;
  bool identical_to_baseline = false;
};

/// What the shadow cache did in a render (--lvb cache, classes+cache).
struct CacheRun {
  ShadowCacheOptions options;
  bool verified = false;
  std::vector<CacheLightCounts> counts;
  std::vector<ClassLightCounts> class_counts;  ///< classes+cache, verified: the classes' wrong decisions
  std::optional<RenderStats> baseline;
  bool identical_to_baseline = false;
};

struct EngineRun {
  std::string engine;
  double build_seconds = 0;
  std::filesystem::path output;
  RenderResult result;
  Image8 png;  ///< the 8-bit image (what a PNG holds; compared between engines)
  std::optional<LvbRun> lvb;
  std::optional<ClassRun> classes;
  std::optional<CacheRun> cache;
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
      row["wrong_share"] = share(c.wrong);
      row["wrong_of_culled"] = c.culled ? double(c.wrong) / double(c.culled) : 0.0;
      row["oracle_unoccluded"] = share(unoccluded);
      row["culled_over_oracle"] = unoccluded ? double(c.culled) / double(unoccluded) : 0.0;
    }
    lights.push_back(row);
  }
  nlohmann::json j = {{"mode", to_string(lvb.mode)}, {"bounds", to_string(lvb.bounds)}, {"verified", lvb.verified},
                      {"preprocess_seconds", lvb.preprocess_seconds}, {"per_light", lights},
                      {"shadow_seconds", s.times.shadow}};
  add_lvb_test_json(j, lvb.test);
  if (lvb.baseline) {
    j["shadow_seconds_without_lvb"] = lvb.baseline->times.shadow;
    j["identical_to_lvb_off"] = lvb.identical_to_baseline;
  }
  return j;
}

nlohmann::json classes_json(const ClassRun& c, const RenderStats& s) {
  nlohmann::json lights = nlohmann::json::array();
  for (std::size_t i = 0; i < c.counts.size(); ++i) {
    const ClassLightCounts& k = c.counts[i];
    const LightStats& l = s.lights[i];
    const std::uint64_t asked = k.decided_lit + k.decided_shadowed + k.traced;  // tests facing the light
    nlohmann::json row = {{"light", i},
                          {"tests", asked},
                          {"decided_lit", k.decided_lit},
                          {"decided_shadowed", k.decided_shadowed},
                          {"traced", k.traced},
                          {"decided_share", asked ? double(k.decided_lit + k.decided_shadowed) / double(asked) : 0.0}};
    if (c.verified) {
      row["wrong_lit"] = k.wrong_lit;
      row["wrong_shadowed"] = k.wrong_shadowed;
      // Truly unoccluded among the tests facing the light: traced and clear, decided lit and
      // clear, decided shadowed but clear.
      const std::uint64_t unoccluded = (l.traced - l.occluded) + (k.decided_lit - k.wrong_lit) + k.wrong_shadowed;
      row["oracle_unoccluded"] = asked ? double(unoccluded) / double(asked) : 0.0;
    }
    lights.push_back(row);
  }
  nlohmann::json j = {{"depth", c.depth},           {"preprocess_seconds", c.preprocess_seconds},
                      {"memory_bytes", c.memory_bytes}, {"verified", c.verified},
                      {"per_light", lights},        {"shadow_seconds", s.times.shadow}};
  if (c.baseline) {
    j["shadow_seconds_without_culling"] = c.baseline->times.shadow;
    j["identical_to_culling_off"] = c.identical_to_baseline;
  }
  return j;
}

nlohmann::json cache_json(const CacheRun& c, const RenderStats& s) {
  nlohmann::json lights = nlohmann::json::array();
  for (std::size_t i = 0; i < c.counts.size(); ++i) {
    const CacheLightCounts& k = c.counts[i];
    const LightStats& l = s.lights[i];
    const std::uint64_t asked = l.tests - l.facing_away;  // tests facing the light
    nlohmann::json row = {{"light", i},
                          {"tests", asked},
                          {"decided_lit", l.decided_lit},
                          {"decided_shadowed", l.decided_occluded},
                          {"cache_hits", l.cache_hits},
                          {"traced", l.traced},
                          {"cache_hit_share", k.probed ? double(l.cache_hits) / double(k.probed) : 0.0},
                          {"answered_without_a_ray",
                           asked ? double(l.decided_lit + l.decided_occluded + l.cache_hits) / double(asked) : 0.0}};
    if (c.verified) {
      const ClassLightCounts none;
      const ClassLightCounts& d = c.class_counts.empty() ? none : c.class_counts[i];
      row["wrong_cache_hits"] = k.wrong;
      row["wrong"] = k.wrong + d.wrong_lit + d.wrong_shadowed;
      // Truly unoccluded among the tests facing the light: traced and clear, decided lit and
      // clear, decided shadowed or answered by the cache but clear.
      const std::uint64_t unoccluded = (l.traced - l.occluded) + (l.decided_lit - d.wrong_lit) + d.wrong_shadowed + k.wrong;
      row["oracle_unoccluded"] = asked ? double(unoccluded) / double(asked) : 0.0;
    }
    lights.push_back(row);
  }
  nlohmann::json j = {{"grid", c.options.grid}, {"cells_per_light", ShadowCache::cells_for(c.options.grid)},
                      {"batch", c.options.batch}, {"verified", c.verified}, {"per_light", lights},
                      {"shadow_seconds", s.times.shadow}};
  if (c.baseline) {
    j["shadow_seconds_without_culling"] = c.baseline->times.shadow;
    j["identical_to_culling_off"] = c.identical_to_baseline;
  }
  return j;
}

// out.png -> out.lvb-light2.png, unless --lvb-debug-image names the file.
std::filesystem::path debug_image_path(const RenderArgs& args) {
  if (!args.lvb_debug_image.empty()) return args.lvb_debug_image;
  std::filesystem::path p = args.output;
  p.replace_filename(p.stem().string() + ".lvb-light" + std::to_string(args.lvb_debug_light) + ".png");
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

// Refuses combinations in which an option would do nothing or outputs would collide.
RenderPlan plan_render(const CLI::App& cmd, const RenderArgs& args) {
  RenderPlan plan;
  if (args.engine != "kdtree" && args.engine != "embree" && args.engine != "both")
    throw UsageError("--engine: expected kdtree, embree or both, got '" + args.engine + "'");
  plan.both = args.engine == "both";
  plan.engines = plan.both ? std::vector<std::string>{"kdtree", "embree"} : std::vector<std::string>{args.engine};
  plan.classes = args.lvb == "classes" || args.lvb == "classes+cache";
  plan.cache = args.lvb == "cache" || args.lvb == "classes+cache";
  plan.lvb_mode = plan.classes || plan.cache ? LvbMode::kOff : parse_lvb_mode(args.lvb);
  plan.lvb_bounds = parse_lvb_bounds(args.lvb_bounds);
  plan.lvb_test = parse_blocker_test(args.lvb_test);
  // The classes need a kd-tree for their candidates even when Embree traces the rays, and
  // the cache's verification traces with the kd-tree (it is exact).
  if (args.engine == "embree" && !plan.classes && !(plan.cache && args.lvb_verify))
    refuse_if_given(cmd, kd_option_names(), "Embree builds its own BVH (--engine embree)");
  if (!plan.classes) refuse_if_given(cmd, {"--classes-depth", "--classes-file"}, "only with --lvb classes or classes+cache");
  if (!plan.cache) refuse_if_given(cmd, {"--cache-grid"}, "only with --lvb cache or classes+cache");
  if (plan.classes || plan.cache) {
    // The classes need a kd-tree for their candidates even when Embree traces the rays.
    refuse_if_given(cmd, {"--lvb-file", "--lvb-bounds", "--lvb-test"}, "not with --lvb " + args.lvb + " (no leaf bits)");
  } else if (plan.lvb_mode == LvbMode::kOff) {
    refuse_if_given(cmd, {"--lvb-file", "--lvb-bounds", "--lvb-test"}, "only with --lvb paper or exact");
    refuse_if_given(cmd, {"--lvb-verify", "--lvb-baseline", "--lvb-debug-light"},
                    "only with --lvb paper, exact, classes, cache or classes+cache");
  } else if (args.engine != "kdtree") {
    throw UsageError("--lvb: LVB culling needs the kd-tree (--engine kdtree)");
  }
  if (!args.lvb_file.empty()) {
    refuse_if_given(cmd, {"--lvb-bounds"}, "the bits' bounds come from --lvb-file");
    refuse_if_given(cmd, {"--lvb-test"}, "the bits come from --lvb-file (saved with the conservative test)");
    refuse_if_given(cmd, kd_option_names(), "the kd-tree comes from --lvb-file");
  }
  if (args.lvb_debug_light < 0) refuse_if_given(cmd, {"--lvb-debug-image"}, "also give --lvb-debug-light K");
  try {
    // A device or FIFO (-o /dev/null) has no extension to go by: it gets a PNG.
    std::error_code ec;
    const auto status = std::filesystem::status(args.output, ec);
    const bool special = !ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
                         !std::filesystem::is_directory(status);
    plan.encoding.format = special ? ImageFormat::kPng : image_format_of(args.output);
  } catch (const InputError& e) {
    throw UsageError("-o: " + std::string(e.what()));
  }
  if (!args.lvb_debug_image.empty() && !std::filesystem::path(args.lvb_debug_image).extension().string().ends_with(".png"))
    throw UsageError("--lvb-debug-image: the picture is a PNG; name a .png file");
  if (plan.encoding.format != ImageFormat::kPng)
    refuse_if_given(cmd, {"--exposure"}, "applies to PNG output; " + std::string(to_string(plan.encoding.format)) +
                                             " holds the linear values");
  if (plan.encoding.format != ImageFormat::kExr) refuse_if_given(cmd, {"--exr-pixel"}, "only for .exr output");
  plan.encoding.exposure = args.exposure;
  plan.encoding.exr_pixel = args.exr_pixel == "float" ? ExrPixel::kFloat : ExrPixel::kHalf;
  if (args.output == "-" && plan.both) throw UsageError("-o -: --engine both writes two images; name a file");
  if (args.output == "-" && args.lvb_debug_light >= 0 && args.lvb_debug_image.empty())
    throw UsageError("--lvb-debug-light: with -o -, name the picture with --lvb-debug-image");
  return plan;
}

// The frame's buffers are allocated during the render; a frame that cannot fit is refused
// before any work, with the estimate (a process that outgrows memory is killed silently).
void check_frame_fits(const Camera& camera, const RenderArgs& args, const RenderPlan& plan) {
  const double pixels = double(camera.width) * double(camera.height);
  const double kept_per_engine = sizeof(Rgb) + 3;  // linear image + the 8-bit one
  const double extra_render = (args.lvb_baseline || args.lvb_verify) ? sizeof(Rgb) : 0;
  const double light_map = args.lvb_debug_light >= 0 ? sizeof(LightTestTally) + 3 : 0;
  constexpr double kTileStatistics = 2;  // per-tile counters, about 500 bytes per 16x16 tile
  const double bytes = pixels * (kept_per_engine * double(plan.engines.size()) + extra_render + light_map +
                                 kTileStatistics + encoding_bytes_per_pixel(plan.encoding));
  const auto available = available_memory_bytes();
  if (!available || bytes <= double(*available)) return;
  throw UsageError("a " + std::to_string(camera.width) + "x" + std::to_string(camera.height) + " frame needs about " +
                   memory_text(static_cast<std::uint64_t>(bytes)) + " for its image buffers, more than the " +
                   memory_text(*available) + " of memory available; lower --width/--height");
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
                      {"decided_occluded", l.decided_occluded}, {"cache_hits", l.cache_hits}});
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
          {"classes", run.classes ? classes_json(*run.classes, s) : nlohmann::json(nullptr)},
          {"cache", run.cache ? cache_json(*run.cache, s) : nlohmann::json(nullptr)},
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

// "12,345 of 518,400": counts in summaries are long.
std::string grouped(std::uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

// The end of a culling summary: the wrong decisions (when verified), the shadow phase's time,
// and the time without culling (--lvb-baseline).
std::string culling_tail(bool verified, std::uint64_t wrong, const char* how_checked, const RenderStats& s,
                         const std::optional<RenderStats>& baseline, bool identical, const char* without) {
  std::string text = verified ? count_of(wrong, "wrong decision") + " (" + how_checked + ", in a separate pass)"
                              : "wrong decisions not checked (--lvb-verify checks them)";
  char buf[256];
  std::snprintf(buf, sizeof buf, "; shadow phase %.3f thread-seconds", s.times.shadow);
  text += buf;
  if (baseline) {
    std::snprintf(buf, sizeof buf, ", %.3f without %s (image %s).", baseline->times.shadow, without,
                  identical ? "identical" : "different");
    return text + buf;
  }
  return text + " (--lvb-baseline times it without " + without + ").";
}

// What culling did, in one sentence: tests decided without a full ray, the wrong ones (when
// verified), the shadow time with and without.
std::string lvb_summary(const LvbRun& lvb, const RenderStats& s) {
  std::uint64_t culled = 0, wrong = 0;
  for (const LvbLightCounts& c : lvb.counts) {
    culled += c.culled;
    wrong += c.wrong;
  }
  const LightStats shadow = s.shadow_totals();
  char buf[512];
  std::snprintf(buf, sizeof buf, "LVB (%s mode, %s bounds%s): %s of %s shadow tests (%.2f%%) decided without a %s; ",
                to_string(lvb.mode), to_string(lvb.bounds), lvb_test_note(lvb.test).c_str(), grouped(culled).c_str(),
                grouped(shadow.tests).c_str(), shadow.tests ? 100.0 * double(culled) / double(shadow.tests) : 0.0,
                lvb.mode == LvbMode::kExact ? "full ray (only the leaf's own triangles tested)" : "ray");
  std::string text = buf + culling_tail(lvb.verified, wrong, "every culled test traced in full to check", s,
                                        lvb.baseline, lvb.identical_to_baseline, "LVB");
  if (!lvb.verified) return text;
  // Per light: culled and wrong, each as a share of the light's tests.
  text += " Per light, culled / wrong of its tests:";
  for (std::size_t l = 0; l < lvb.counts.size(); ++l) {
    const double tests = double(std::max<std::uint64_t>(s.lights[l].tests, 1));
    std::snprintf(buf, sizeof buf, "%s %zu: %.2f%% / %.3f%% (%s wrong)", l ? "," : "", l,
                  100.0 * double(lvb.counts[l].culled) / tests, 100.0 * double(lvb.counts[l].wrong) / tests,
                  grouped(lvb.counts[l].wrong).c_str());
    text += buf;
  }
  return text + ".";
}

// With `tail` false (classes+cache: the cache's sentence ends the summary) the sentence stops
// after the counts.
std::string classes_summary(const ClassRun& c, const RenderStats& s, bool tail = true) {
  std::uint64_t lit = 0, shadowed = 0, traced = 0, wrong = 0;
  for (const ClassLightCounts& k : c.counts) {
    lit += k.decided_lit, shadowed += k.decided_shadowed, traced += k.traced;
    wrong += k.wrong_lit + k.wrong_shadowed;
  }
  const std::uint64_t asked = lit + shadowed + traced;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Visibility classes (depth %d, %.3f s, %s): %s of %s shadow tests facing a light (%.2f%%) decided "
                "without a ray (%s lit, %s shadowed); ",
                c.depth, c.preprocess_seconds, memory_text(c.memory_bytes).c_str(), grouped(lit + shadowed).c_str(),
                grouped(asked).c_str(), asked ? 100.0 * double(lit + shadowed) / double(asked) : 0.0,
                grouped(lit).c_str(), grouped(shadowed).c_str());
  if (!tail) return std::string(buf, std::strlen(buf) - 2) + ".";
  return buf + culling_tail(c.verified, wrong, "every decided test traced to check", s, c.baseline,
                            c.identical_to_baseline, "culling");
}

std::string cache_summary(const CacheRun& c, const RenderStats& s) {
  std::uint64_t probed = 0, hits = 0, wrong = 0;
  for (const CacheLightCounts& k : c.counts) probed += k.probed, hits += k.hits, wrong += k.wrong;
  for (const ClassLightCounts& k : c.class_counts) wrong += k.wrong_lit + k.wrong_shadowed;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Shadow cache (grid %d, %s per light): %s of %s tests left to a ray (%.2f%%) answered by a "
                "cached occluder without tracing; ",
                c.options.grid, count_of(ShadowCache::cells_for(c.options.grid), "cell").c_str(), grouped(hits).c_str(),
                grouped(probed).c_str(),
                probed ? 100.0 * double(hits) / double(probed) : 0.0);
  return buf + culling_tail(c.verified, wrong, "every cache hit and decided test traced to check", s, c.baseline,
                            c.identical_to_baseline, "culling");
}

void print_summary(std::FILE* out, const EngineRun& run, const Scene& scene, const RenderArgs& args,
                   const std::string& written) {
  const RenderStats& s = run.result.stats;
  const LightStats shadow = s.shadow_totals();
  const PhaseTimes& t = s.times;
  const double sum = t.total() > 0 ? t.total() : 1;
  std::fprintf(out,
               "Rendered %s at %dx%d (t = %g), %d spp, max depth %d, with %s on %s in %.3f s (build %.3f s): "
               "%llu primary, %llu reflection, %llu refraction and %llu shadow rays (%s for %s, %llu skipped facing "
               "away, %llu occluded), %llu hits, %.2f Mrays/s. Time: primary %.1f%%, secondary %.1f%%, shadow %.1f%%, "
               "shading %.1f%% of %.3f thread-seconds.",
               scene.source.c_str(), scene.camera.width, scene.camera.height, scene.time, args.spp, args.max_depth,
               run.engine.c_str(), count_of(static_cast<std::uint64_t>(s.threads), "thread").c_str(), s.wall_seconds,
               run.build_seconds, (unsigned long long)s.primary_rays, (unsigned long long)s.reflection_rays,
               (unsigned long long)s.refraction_rays, (unsigned long long)shadow.traced,
               count_of(shadow.tests, "shadow test").c_str(), count_of(scene.lights.size(), "light").c_str(),
               (unsigned long long)shadow.facing_away, (unsigned long long)shadow.occluded,
               (unsigned long long)s.hits(), mrays(s), 100 * t.primary / sum, 100 * t.secondary / sum,
               100 * t.shadow / sum, 100 * t.shading / sum, t.total());
  if (run.lvb) std::fprintf(out, " %s", lvb_summary(*run.lvb, s).c_str());
  if (run.classes) std::fprintf(out, " %s", classes_summary(*run.classes, s, !run.cache).c_str());
  if (run.cache) std::fprintf(out, " %s", cache_summary(*run.cache, s).c_str());
  std::fprintf(out, " Wrote %s.\n", written.c_str());
  if (!run.debug_image.empty()) {
    const LightTestTotals& d = run.debug_totals;
    std::fprintf(out,
                 "Light %d at primary hits: %llu of %llu tests culled (%llu wrong), in %llu pixels; wrote %s "
                 "(green: decided lit, blue: decided shadowed, red: decided wrongly, amber: traced).\n",
                 args.lvb_debug_light, (unsigned long long)d.culled, (unsigned long long)d.tests,
                 (unsigned long long)d.wrong, (unsigned long long)d.pixels_culled, run.debug_image.string().c_str());
  }
}

// --lvb-baseline: the same render on run.engine without culling, for the shadow time and the
// image comparison.
template <class Engine>
void render_baseline(const Scene& scene, const Engine& engine, const RenderOptions& options, const EngineRun& run,
                     std::optional<RenderStats>& baseline, bool& identical) {
  Progress progress("render " + run.engine + ", culling off");
  const RenderResult off =
      render(scene, engine, options, progress.callback());
  baseline = off.stats;
  identical = off.image.pixels == run.result.image.pixels;
}

// The kd-tree render with LVB culling: bits computed here (or loaded with the tree from
// --lvb-file). The timed render never verifies: --lvb-verify traces the culled tests in a
// second pass, so that the shadow time is culling's own; --lvb-baseline renders again
// without LVB for the time without it and the image comparison.
void render_with_lvb(const Scene& scene, const std::vector<TriangleVertices>& triangles, const KdTreeConfig& kd,
                     const RenderOptions& options, const RenderArgs& args, const RenderPlan& plan, EngineRun& run) {
  const std::vector<Vec3d> lights = scene.light_positions();
  LvbRun lvb;
  lvb.mode = plan.lvb_mode;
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
    LvbResult r = compute_lvb(built, lights, {plan.lvb_bounds, LvbMethod::kHierarchical, plan.lvb_test});
    lvb.preprocess_seconds = r.seconds;
    lvb.bounds = plan.lvb_bounds;
    lvb.test = plan.lvb_test;
    computed = std::move(r.table);
  }
  {
    Progress progress("render kdtree, LVB " + std::string(to_string(plan.lvb_mode)));
    const LvbShadowPolicy policy(*tree, *table, plan.lvb_mode, /*verify=*/false);
    run.result = render(scene, *tree, options, policy, progress.callback());
    lvb.counts = policy.counts();
  }
  if (args.lvb_verify) {
    Progress progress("render kdtree, verifying LVB");
    RenderOptions plain = options;
    plain.light_map = -1;
    const LvbShadowPolicy checking(*tree, *table, plan.lvb_mode, /*verify=*/true);
    render(scene, *tree, plain, checking, progress.callback());
    const std::vector<LvbLightCounts> checked = checking.counts();
    for (std::size_t l = 0; l < checked.size(); ++l)
      if (checked[l].culled != lvb.counts[l].culled)
        throw std::runtime_error("the verifying render culled other tests than the timed one (a bug)");
    lvb.counts = checked;
  }
  if (args.lvb_baseline) render_baseline(scene, *tree, options, run, lvb.baseline, lvb.identical_to_baseline);
  run.lvb = std::move(lvb);
}

// A render on `engine` through the shadow cache, after the classes when `classes` is given
// (--lvb classes+cache). `tree` (may be null on Embree without --lvb-verify) verifies: as for
// the classes, a separate pass traces every cache hit and decided test with the exact kd-tree.
template <class Engine>
void render_through_cache(const Scene& scene, std::span<const TriangleVertices> triangles, const KdTree* tree,
                          const Engine& engine, const RenderOptions& options, const RenderArgs& args,
                          const ClassTable* classes, EngineRun& run) {
  CacheRun c;
  c.options.grid = args.cache_grid;
  c.verified = args.lvb_verify;
  const auto render_pass = [&](const std::string& what, const KdTree* verify, const RenderOptions& o) {
    Progress progress("render " + run.engine + ", " + what);
    std::optional<ClassShadowPolicy> deciding;
    if (classes) deciding.emplace(*classes, verify);
    const ShadowCachePolicy policy(triangles, scene.lights.size(), c.options, deciding ? &*deciding : nullptr, verify);
    RenderResult r =
        render(scene, engine, o, policy, progress.callback());
    c.counts = policy.counts();
    if (deciding) c.class_counts = deciding->counts();
    return r;
  };
  run.result = render_pass("shadow cache", nullptr, options);
  if (args.lvb_verify) {
    const std::vector<CacheLightCounts> timed = c.counts;
    RenderOptions plain = options;
    plain.light_map = -1;
    render_pass("verifying the shadow cache", tree, plain);
    for (std::size_t l = 0; l < timed.size(); ++l)
      if (timed[l].hits != c.counts[l].hits)
        throw std::runtime_error("the verifying render's cache hits differ from the timed one's (a bug)");
  }
  if (args.lvb_baseline) render_baseline(scene, engine, options, run, c.baseline, c.identical_to_baseline);
  run.cache = std::move(c);
}

// A render on `engine` culled by the per-triangle visibility classes, computed here over a
// kd-tree (which also verifies: it is exact), then through the shadow cache with --lvb
// classes+cache. As with LVB, verification and the baseline are separate passes, so the timed
// render's shadow time is culling's own.
template <class Engine>
void render_with_classes(const Scene& scene, const KdTree& tree, const Engine& engine, const RenderOptions& options,
                         const RenderArgs& args, EngineRun& run) {
  ClassRun c;
  c.depth = args.classes_depth;
  c.verified = args.lvb_verify;
  const std::vector<Vec3f> lights = scene.light_positions_float();
  ClassOptions co;
  co.max_depth = args.classes_depth;
  ClassResult classes;
  if (!args.classes_file.empty()) {
    // Made for this tree and these lights or refused; the depth is the file's unless asked for.
    ClassFile file = load_classes(args.classes_file, tree, lights);
    if (args.classes_depth_given && file.options.max_depth != args.classes_depth)
      throw InputError(FileLoc{args.classes_file, 0}, "made with depth " + std::to_string(file.options.max_depth) +
                                                          ", not the --classes-depth " +
                                                          std::to_string(args.classes_depth) + " asked for");
    c.depth = file.options.max_depth;
    classes.table = std::move(file.table);
  } else {
    Progress progress("visibility classes");
    classes = compute_triangle_classes(tree, lights, co, progress.callback());
  }
  c.preprocess_seconds = classes.seconds;
  c.memory_bytes = classes.table.memory_bytes();
  if (args.lvb == "classes+cache") {
    render_through_cache(scene, tree.triangles(), &tree, engine, options, args, &classes.table, run);
    c.counts = run.cache->class_counts;
    run.classes = std::move(c);
    return;
  }
  {
    Progress progress("render " + run.engine + ", visibility classes");
    const ClassShadowPolicy policy(classes.table, nullptr);
    run.result = render(scene, engine, options, policy, progress.callback());
    c.counts = policy.counts();
  }
  if (args.lvb_verify) {
    Progress progress("render " + run.engine + ", verifying the classes");
    RenderOptions plain = options;
    plain.light_map = -1;
    const ClassShadowPolicy checking(classes.table, &tree);
    render(scene, engine, plain, checking, progress.callback());
    c.counts = checking.counts();
  }
  if (args.lvb_baseline) render_baseline(scene, engine, options, run, c.baseline, c.identical_to_baseline);
  run.classes = std::move(c);
}

void run_render(const CLI::App& cmd, const RenderArgs& args) {
  const RenderPlan plan = plan_render(cmd, args);
  const KdTreeConfig kd = kd_config(args.kd);  // unknown preset: error before loading
  WorkerThreads workers(args.threads);

  // Every output is created (as a temporary file) before any work.
  Outputs outputs;
  std::vector<OutputFile*> images;
  for (const std::string& e : plan.engines)
    images.push_back(&outputs.add(e == "embree" && plan.both ? "-o (Embree's image)" : "-o",
                                  engine_output(args.output, e, plan.both)));
  OutputFile* debug_out = args.lvb_debug_light >= 0 ? &outputs.add("--lvb-debug-image", debug_image_path(args)) : nullptr;
  OutputFile* json_out = args.json.empty() ? nullptr : &outputs.add("--json", args.json);

  const LoadedScene loaded = load(args.scene);
  const Scene& scene = loaded.scene;
  if (args.lvb_debug_light >= static_cast<int>(scene.lights.size()))
    throw UsageError("--lvb-debug-light: " + std::to_string(args.lvb_debug_light) + " is not a light of " + scene.source +
                     " (it has " + count_of(scene.lights.size(), "light") + ", numbered from 0)");
  check_frame_fits(scene.camera, args, plan);
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  RenderOptions options;
  options.spp = args.spp;
  options.max_depth = args.max_depth;
  options.tile_size = args.tile_size;
  options.light_map = args.lvb_debug_light;

  std::vector<EngineRun> runs;
  workers.run([&] {
    for (std::size_t i = 0; i < plan.engines.size(); ++i) {
      const std::string& e = plan.engines[i];
      EngineRun& run = runs.emplace_back();
      run.engine = e;
      run.output = images[i]->path();
      if (e == "kdtree" && plan.lvb_mode != LvbMode::kOff) {
        render_with_lvb(scene, triangles, kd, options, args, plan, run);
      } else if (plan.classes) {
        const KdTree tree = KdTree::build(triangles, kd);
        if (e == "kdtree") {
          run.build_seconds = tree.stats().build_seconds;
          render_with_classes(scene, tree, tree, options, args, run);
        } else {
          const EmbreeScene embree(triangles, workers.count());
          run.build_seconds = embree.build_seconds();
          render_with_classes(scene, tree, embree, options, args, run);
        }
      } else if (plan.cache) {
        std::optional<KdTree> tree;  // the kd-tree engine's, or the verification's
        if (e == "kdtree" || args.lvb_verify) tree = KdTree::build(triangles, kd);
        if (e == "kdtree") {
          run.build_seconds = tree->stats().build_seconds;
          render_through_cache(scene, triangles, &*tree, *tree, options, args, nullptr, run);
        } else {
          const EmbreeScene embree(triangles, workers.count());
          run.build_seconds = embree.build_seconds();
          render_through_cache(scene, triangles, tree ? &*tree : nullptr, embree, options, args, nullptr, run);
        }
      } else {
        Progress progress("render " + e);
        const auto update = progress.callback();
        if (e == "kdtree") {
          const KdTree tree = KdTree::build(triangles, kd);
          run.build_seconds = tree.stats().build_seconds;
          run.result = render(scene, tree, options, update);
        } else {
          const EmbreeScene embree(triangles, workers.count());
          run.build_seconds = embree.build_seconds();
          run.result = render(scene, embree, options, update);
        }
      }
      run.png = to_srgb8(run.result.image, plan.encoding.exposure);
      images[i]->write(plan.encoding.format == ImageFormat::kPng ? encode_png(run.png)
                                                                 : encode_image(run.result.image, plan.encoding));
      if (!run.result.light_map.empty()) {
        run.debug_image = debug_out->path();
        run.debug_light = args.lvb_debug_light;
        run.debug_totals = light_test_totals(run.result.light_map);
        debug_out->write(encode_png(light_test_map_image(run.png, run.result.light_map)));
      }
    }
  });

  const auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
  if (json_out) {
    nlohmann::json j = json_document("lvbrt.render", 1);
    j.update({{"scene", scene.source}, {"time", scene.time}, {"width", scene.camera.width},
              {"height", scene.camera.height}, {"spp", args.spp}, {"max_depth", args.max_depth},
              {"tile_size", args.tile_size}, {"threads", workers.count()}, {"triangles", scene.triangles.size()},
              {"lights", scene.lights.size()}, {"kd_preset", args.kd.preset},
              {"image_format", to_string(plan.encoding.format)}, {"exposure", plan.encoding.exposure}});
    j["renders"] = nlohmann::json::array();
    for (const EngineRun& run : runs) j["renders"].push_back(run_json(run, scene));
    if (plan.both) {
      const RenderStats& a = runs[0].result.stats;
      const RenderStats& b = runs[1].result.stats;
      j["comparison"] = {{"psnr_db", psnr(runs[0].png, runs[1].png)},
                         {"time_ratio_kdtree_over_embree",
                          {{"primary", ratio(a.times.primary, b.times.primary)},
                           {"secondary", ratio(a.times.secondary, b.times.secondary)},
                           {"shadow", ratio(a.times.shadow, b.times.shadow)},
                           {"wall", ratio(a.wall_seconds, b.wall_seconds)}}}};
    }
    json_out->write(j.dump(2) + "\n");
  }
  outputs.commit_all();

  if (quiet()) return;
  std::FILE* report = outputs.report();
  for (const EngineRun& run : runs) {
    std::string written = run.output == "-" ? "the image to standard output" : run.output.string();
    if (json_out && &run == &runs.back()) written += std::string(" and ") + (args.json == "-" ? "the statistics to standard output" : args.json);
    print_summary(report, run, scene, args, written);
  }
  if (plan.both) {
    const PhaseTimes& a = runs[0].result.stats.times;
    const PhaseTimes& b = runs[1].result.stats.times;
    std::fprintf(report, "kdtree / embree time: primary %.2f, secondary %.2f, shadow %.2f, wall %.2f; PSNR %.1f dB.\n",
                 ratio(a.primary, b.primary), ratio(a.secondary, b.secondary), ratio(a.shadow, b.shadow),
                 ratio(runs[0].result.stats.wall_seconds, runs[1].result.stats.wall_seconds), psnr(runs[0].png, runs[1].png));
  }
}

}  // namespace

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene with the Whitted ray tracer");
  add_scene_options(*cmd, args->scene);
  add_kd_options(*cmd, args->kd);
  cmd->add_option("-o,--output", args->output,
                  "Output image: .png (8-bit sRGB), .exr (linear OpenEXR) or .pfm (linear float); - for a PNG on "
                  "stdout. With --engine both, Embree's goes to NAME.embree.EXT")
      ->required();
  cmd->add_option("--exposure", args->exposure, "PNG: scale the linear values by 2^EV before the sRGB curve")
      ->capture_default_str();
  cmd->add_option("--exr-pixel", args->exr_pixel, "OpenEXR pixels: half or float")
      ->check(CLI::IsMember({"half", "float"}))
      ->capture_default_str();
  cmd->add_option("--engine", args->engine, "Ray engine: kdtree, embree, or both (renders twice, compares)")
      ->capture_default_str();
  cmd->add_option("--spp", args->spp, "Samples per pixel, stratified on a fixed pattern")
      ->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--max-depth", args->max_depth, "Reflection/refraction bounces")
      ->check(CLI::Range(0, 64))->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads, used as given (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--tile-size", args->tile_size, "Tile edge in pixels")->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--json", args->json, "Write statistics as JSON to FILE (- for stdout)");
  auto* lvb = cmd->add_option_group("LVB", "Light visibility bit shadow-test culling (docs/lvb.md)");
  lvb->add_option("--lvb", args->lvb,
                  "off, paper (bit 0 skips the shadow ray), exact (bit 0 tests the leaf's own triangles), classes "
                  "(per-triangle visibility classes: proven lit or shadowed parts need no ray), cache (a ray to trace "
                  "first tests the last occluder found in its direction from the light) or classes+cache (the cache "
                  "for what the classes leave); classes and cache on either engine")
      ->check(CLI::IsMember({"off", "paper", "exact", "classes", "cache", "classes+cache"}))->capture_default_str();
  lvb->add_option("--classes-depth", args->classes_depth, "--lvb classes: subdivision levels below each triangle")
      ->check(CLI::Range(0, 12))->capture_default_str();
  lvb->add_option("--classes-file", args->classes_file,
                  "--lvb classes: use the classes saved by 'lvbrt classes --save' (made for this scene, kd-tree and lights)");
  lvb->add_option("--cache-grid", args->cache_grid,
                  "--lvb cache, classes+cache: cells per cube-face edge of each light's direction grid (6 x N^2 cells; "
                  "0: one, the last occluder only)")
      ->check(CLI::Range(0, kMaxShadowCacheGrid))->capture_default_str();
  lvb->add_option("--lvb-bounds", args->lvb_bounds, "Leaf box for the bits: cell or tight")
      ->check(CLI::IsMember({"cell", "tight"}))->capture_default_str();
  add_lvb_test_option(*lvb, args->lvb_test);
  lvb->add_option("--lvb-file", args->lvb_file, "Use the kd-tree and bits saved by 'lvbrt lvb --save'");
  lvb->add_flag("--lvb-verify", args->lvb_verify,
                "Also trace every culled shadow ray in full (a second pass) and count wrong culls per light");
  lvb->add_flag("--lvb-baseline", args->lvb_baseline, "Also render with --lvb off: shadow time without LVB, image identity");
  lvb->add_option("--lvb-debug-light", args->lvb_debug_light,
                  "Also write a picture of light K's tests at primary hits: green decided lit, blue decided shadowed, red decided wrongly (checked by a full ray), amber traced")
      ->check(CLI::NonNegativeNumber);
  lvb->add_option("--lvb-debug-image", args->lvb_debug_image, "PNG for --lvb-debug-light's picture (default OUT.lvb-lightK.png)");
  cmd->callback([args, cmd] {
    args->classes_depth_given = cmd->count("--classes-depth") > 0;
    run_render(*cmd, *args);
  });
}

}  // namespace lvbrt::cli
