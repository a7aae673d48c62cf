// `lvbrt sim SCENE [--config FILE.toml] [--lvb off|paper|exact] ...`: a whole frame on the
// simulated T&I engine (docs/sim.md "Units", "Frames"): simulated cycles and milliseconds per
// pass, rays, LVB culling per light, unit utilization, cache and DRAM statistics. The text
// report is the result (on stdout; on stderr when --json - takes stdout); with --json FILE
// the JSON holds the results and -q drops the report, as render's summary.

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "build_info.h"
#include "cli_common.h"
#include "cli_outputs.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/base/host_memory.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/sim/core/sim_error.h"
#include "lvbrt/sim/units/tni_config.h"
#include "lvbrt/sim/units/tni_frame.h"
#include "progress.h"

namespace lvbrt::cli {
namespace {

struct SimArgs {
  SceneArgs scene;
  KdArgs kd;
  std::string config, lvb = "off", bounds = kDefaultLvbBounds, json, schedule;
  bool verify = false, no_skip = false;
};

// The largest frame edge a configuration may give (tni_config.cpp, [frame]).
constexpr int kMaxFrameEdge = 1 << 15;

std::string fmt(const char* format, auto... values) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, values...);
  return buf;
}

std::uint64_t u64(const nlohmann::json& j, const char* key) { return j.contains(key) ? j[key].get<std::uint64_t>() : 0; }
double num(const nlohmann::json& j, const char* key) { return j.contains(key) ? j[key].get<double>() : 0.0; }

void print_text(std::FILE* out, const sim::TniConfig& cfg, const std::string& scene, LvbMode mode, const sim::FrameResult& r) {
  const nlohmann::json& s = r.stats;
  std::ostringstream os;
  os << "scene        " << scene << "  (" << cfg.frame.width << "x" << cfg.frame.height << ", LVB " << to_string(mode)
            << ", schedule " << to_string(cfg.frame.schedule) << ")\n";
  for (const sim::PassResult& p : r.passes)
    os << fmt("pass         %-22s %12llu cycles = %9.3f ms, %llu rays\n", p.name.c_str(), (unsigned long long)p.cycles,
                     static_cast<double>(p.cycles) / (cfg.memory.core_mhz * 1000.0), (unsigned long long)p.rays);
  os << fmt("frame        all %.3f ms, shadow %.3f ms at %u MHz\n", r.ms_all(), r.ms_shadow(), cfg.memory.core_mhz)
            << fmt("rays         %llu primary (%llu hits), %llu shadow, %llu leaf-only\n", (unsigned long long)r.primary_rays,
                   (unsigned long long)r.primary_hits, (unsigned long long)r.shadow_rays, (unsigned long long)r.leaf_only_rays);
  os << "light        tests   facing away     culled  culled facing   shadow rays  leaf-only\n";
  for (std::size_t l = 0; l < r.lights.size(); ++l) {
    const sim::LightCulling& c = r.lights[l];
    os << fmt("%5zu %12llu %13llu %10llu %14llu %13llu %10llu\n", l, (unsigned long long)c.tests,
                     (unsigned long long)c.facing_away, (unsigned long long)c.culled, (unsigned long long)c.culled_facing,
                     (unsigned long long)c.shadow_rays, (unsigned long long)c.leaf_only);
  }
  const double cycles = static_cast<double>(r.all_cycles);
  os << "\nunit   count   passes/ray   utilization   stalls   L1 hit%   L2 hit%   RAB merges\n";
  const std::uint64_t rays = r.primary_rays + r.shadow_rays + r.leaf_only_rays;
  for (const auto& u : cfg.memory.units) {
    const nlohmann::json& unit = s["units"][u.name];
    const double passes = static_cast<double>(u64(unit, "passes"));
    const double util = cycles > 0 ? static_cast<double>(u64(unit, "issue_cycles")) / (cycles * u.count) : 0;
    os << fmt("%-5s %6u %12.2f %12.1f%% %8llu %8.2f%% %8.2f%% %12llu\n", u.name.c_str(), u.count,
                     rays ? passes / static_cast<double>(rays) : 0.0, 100 * util, (unsigned long long)u64(unit, "stalls"),
                     100 * num(s["l1"][u.name], "hit_rate"), 100 * num(s["l2"][u.name], "hit_rate"),
                     (unsigned long long)u64(s["l1"][u.name], "merged_misses"));
  }
  const nlohmann::json& d = s["dram"]["total"];
  std::uint64_t reads = 0, row_hits = 0;  // summed over the channels
  for (std::uint32_t ch = 0; ch < cfg.memory.dram.channels; ++ch) {
    const nlohmann::json& c = s["dram"]["ch" + std::to_string(ch)];
    reads += u64(c, "reads"), row_hits += u64(c, "row_hits");
  }
  os << fmt("\nDRAM         %.2f GB/s, bus %.1f%%, %llu reads, row hits %.1f%%, latency mean %.1f DRAM cycles\n",
                   num(d, "bandwidth_gbps"), 100 * num(d, "bus_utilization"), (unsigned long long)reads,
                   reads > 0 ? 100.0 * static_cast<double>(row_hits) / static_cast<double>(reads) : 0.0,
                   num(d, "latency_mean_cycles"));
  if (r.verified)
    os << fmt("verify       %llu rays: %llu closest-hit and %llu shadow answers differ from the software kd-tree\n",
                     (unsigned long long)r.verified, (unsigned long long)r.closest_mismatches,
                     (unsigned long long)r.shadow_mismatches);
  os << fmt("host         %.2f s: %.2f M simulated cycles/s, %.2f M rays/s\n", r.host_seconds,
                   cycles / r.host_seconds / 1e6, static_cast<double>(rays) / r.host_seconds / 1e6);
  std::fputs(os.str().c_str(), out);
}

// The frame's size: --width and --height set the configuration's; one of them alone keeps its
// aspect ratio, as for the camera of the other subcommands.
void apply_frame_size(const SceneArgs& scene, sim::FrameConfig& frame) {
  int width = static_cast<int>(frame.width), height = static_cast<int>(frame.height);
  apply_image_size(scene, "the configuration's frame", kMaxFrameEdge, width, height);
  for (const auto& [option, edge] : {std::pair{"--width", width}, std::pair{"--height", height}})
    if (edge > kMaxFrameEdge)
      throw UsageError(std::string(option) + ": the simulated frame is at most " + std::to_string(kMaxFrameEdge) +
                       " pixels on a side, got " + std::to_string(edge));
  frame.width = static_cast<std::uint32_t>(width);
  frame.height = static_cast<std::uint32_t>(height);
}

void run(const CLI::App& cmd, const SimArgs& a) {
  const LvbMode mode = parse_lvb_mode(a.lvb);
  const LvbBounds bounds = parse_lvb_bounds(a.bounds);
  if (mode == LvbMode::kOff) refuse_if_given(cmd, {"--lvb-bounds"}, "only with --lvb paper or exact");
  const KdTreeConfig kd = kd_config(a.kd);  // an unknown preset fails before loading
  sim::TniConfig cfg = a.config.empty() ? sim::TniConfig{} : sim::load_tni_config(a.config);
  if (a.no_skip) cfg.memory.skip_idle = false;
  apply_frame_size(a.scene, cfg.frame);
  if (!a.schedule.empty())
    cfg.frame.schedule = a.schedule == "interleaved" ? sim::Schedule::kInterleaved : sim::Schedule::kTwoPass;
  // The memory system, rays and hits are allocated as the frame runs: a frame that cannot fit
  // is refused first, against the memory available now (as render's frames).
  const std::uint64_t need = sim::frame_host_bytes(cfg, 0);
  if (const auto available = available_memory_bytes(); available && need > *available)
    throw UsageError("a " + std::to_string(cfg.frame.width) + "x" + std::to_string(cfg.frame.height) + " frame (max depth " +
                     std::to_string(cfg.frame.max_depth) + ") needs about " + memory_text(need) +
                     " of host memory (the memory system, the rays and their hits), more than the " + memory_text(*available) +
                     " of memory available; lower --width/--height");
  Outputs outputs;
  OutputFile* json_out = a.json.empty() ? nullptr : &outputs.add("--json", a.json);

  // The frame's size is the configuration's: the camera keeps its own, which the simulator
  // replaces.
  SceneArgs scene_args = a.scene;
  scene_args.width.reset();
  scene_args.height.reset();
  const LoadedScene loaded = load(scene_args);
  const Scene& scene = loaded.scene;
  const KdTree tree = KdTree::build(scene.triangle_vertices(), kd);
  LvbTable bits;
  if (mode != LvbMode::kOff) bits = compute_lvb(tree, scene.light_positions(), {bounds, LvbMethod::kHierarchical}).table;
  sim::FrameOptions options;
  options.lvb = mode;
  options.verify = a.verify;
  sim::FrameResult result;
  {
    Progress progress("sim");
    options.progress = progress.callback();
    try {
      result = sim::simulate_frame(scene, tree, mode == LvbMode::kOff ? nullptr : &bits, cfg, options);
    } catch (const sim::SimulationError& e) {
      progress.finish();  // keep the one-line contract on stderr's first line; the dump follows
      throw std::runtime_error(std::string("simulation aborted: ") + e.what());
    }
  }
  if (json_out) {
    nlohmann::json j = json_document("lvbrt.sim", 1);
    j.update({{"scene", scene.source},
              {"lvb", {{"mode", to_string(mode)}, {"bounds", mode == LvbMode::kOff ? nlohmann::json(nullptr) : nlohmann::json(to_string(bounds))}}},
              {"kd_preset", a.kd.preset},
              {"leaves", tree.leaves().size()},
              {"config", sim::to_json(cfg)},
              {"result", sim::to_json(result)},
              {"host", host_json()}});
    json_out->write(j.dump(2) + '\n');
  }
  outputs.commit_all();
  if (!(json_out && quiet())) print_text(outputs.report(), cfg, scene.source, mode, result);
  if (a.verify && (result.closest_mismatches || result.shadow_mismatches))
    throw std::runtime_error("verify: " + std::to_string(result.closest_mismatches + result.shadow_mismatches) +
                             " answers differ from the software kd-tree (a bug)");
}

}  // namespace

void register_sim(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand("sim", "Simulate a frame on the T&I ray tracing hardware (cycles, caches, DRAM)");
  add_scene_options(*cmd, args->scene);
  add_kd_options(*cmd, args->kd);
  cmd->add_option("--config", args->config, "Simulator configuration (TOML; configs/tni_default.toml lists every key)");
  cmd->add_option("--lvb", args->lvb, "Shadow Culling Unit: off, paper (bit 0: no ray) or exact (bit 0: the leaf's own triangles)")
      ->check(CLI::IsMember({"off", "paper", "exact"}))
      ->capture_default_str();
  cmd->add_option("--lvb-bounds", args->bounds, "Leaf box for the bits: cell or tight (with --lvb paper or exact)")
      ->check(CLI::IsMember({"cell", "tight"}))
      ->capture_default_str();
  cmd->add_option("--schedule", args->schedule, "two_pass (default: primary pass, then shadow pass) or interleaved")
      ->check(CLI::IsMember({"two_pass", "interleaved"}));
  cmd->add_option("--json", args->json, "Write the configuration, result and statistics as JSON to FILE (- for stdout)");
  cmd->add_flag("--verify", args->verify, "Check every ray's answer against the software kd-tree (exit 1 on a difference)");
  cmd->add_flag("--no-skip", args->no_skip, "Tick every component every cycle (the reference for idle skipping)");
  cmd->callback([args, cmd] { run(*cmd, *args); });
}

}  // namespace lvbrt::cli
