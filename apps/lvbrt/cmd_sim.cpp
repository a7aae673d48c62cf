// `lvbrt sim SCENE [--config FILE.toml] [--lvb off|paper|exact] ...`: a whole frame on the
// simulated T&I engine (docs/sim.md "Units", "Frames"): simulated cycles and milliseconds per
// pass, rays, LVB culling per light, unit utilization, cache and DRAM statistics.

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "kd_options.h"
#include "lvbrt/base/host_memory.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/sim/core/sim_error.h"
#include "lvbrt/sim/units/tni_config.h"
#include "lvbrt/sim/units/tni_frame.h"

namespace lvbrt::cli {
namespace {

struct SimArgs {
  SceneArgs scene;
  KdArgs kd;
  std::string config, lvb = "off", bounds = "cell", json, schedule;
  bool verify = false, no_skip = false, quiet = false;
};

std::string fmt(const char* format, auto... values) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, values...);
  return buf;
}

std::uint64_t u64(const nlohmann::json& j, const char* key) { return j.contains(key) ? j[key].get<std::uint64_t>() : 0; }
double num(const nlohmann::json& j, const char* key) { return j.contains(key) ? j[key].get<double>() : 0.0; }

void print_text(const sim::TniConfig& cfg, const std::string& scene, LvbMode mode, const sim::FrameResult& r) {
  const nlohmann::json& s = r.stats;
  std::cout << "scene        " << scene << "  (" << cfg.frame.width << "x" << cfg.frame.height << ", LVB " << to_string(mode)
            << ", schedule " << to_string(cfg.frame.schedule) << ")\n";
  for (const sim::PassResult& p : r.passes)
    std::cout << fmt("pass         %-22s %12llu cycles = %9.3f ms, %llu rays\n", p.name.c_str(), (unsigned long long)p.cycles,
                     static_cast<double>(p.cycles) / (cfg.memory.core_mhz * 1000.0), (unsigned long long)p.rays);
  std::cout << fmt("frame        all %.3f ms, shadow %.3f ms at %u MHz\n", r.ms_all(), r.ms_shadow(), cfg.memory.core_mhz)
            << fmt("rays         %llu primary (%llu hits), %llu shadow, %llu leaf-only\n", (unsigned long long)r.primary_rays,
                   (unsigned long long)r.primary_hits, (unsigned long long)r.shadow_rays, (unsigned long long)r.leaf_only_rays);
  std::cout << "light        tests   facing away     culled  culled facing   shadow rays  leaf-only\n";
  for (std::size_t l = 0; l < r.lights.size(); ++l) {
    const sim::LightCulling& c = r.lights[l];
    std::cout << fmt("%5zu %12llu %13llu %10llu %14llu %13llu %10llu\n", l, (unsigned long long)c.tests,
                     (unsigned long long)c.facing_away, (unsigned long long)c.culled, (unsigned long long)c.culled_facing,
                     (unsigned long long)c.shadow_rays, (unsigned long long)c.leaf_only);
  }
  const double cycles = static_cast<double>(r.all_cycles);
  std::cout << "\nunit   count   passes/ray   utilization   stalls   L1 hit%   L2 hit%   RAB merges\n";
  const std::uint64_t rays = r.primary_rays + r.shadow_rays + r.leaf_only_rays;
  for (const auto& u : cfg.memory.units) {
    const nlohmann::json& unit = s["units"][u.name];
    const double passes = static_cast<double>(u64(unit, "passes"));
    const double util = cycles > 0 ? static_cast<double>(u64(unit, "issue_cycles")) / (cycles * u.count) : 0;
    std::cout << fmt("%-5s %6u %12.2f %12.1f%% %8llu %8.2f%% %8.2f%% %12llu\n", u.name.c_str(), u.count,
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
  std::cout << fmt("\nDRAM         %.2f GB/s, bus %.1f%%, %llu reads, row hits %.1f%%, latency mean %.1f DRAM cycles\n",
                   num(d, "bandwidth_gbps"), 100 * num(d, "bus_utilization"), (unsigned long long)reads,
                   reads > 0 ? 100.0 * static_cast<double>(row_hits) / static_cast<double>(reads) : 0.0,
                   num(d, "latency_mean_cycles"));
  if (r.verified)
    std::cout << fmt("verify       %llu rays: %llu closest-hit and %llu shadow answers differ from the software kd-tree\n",
                     (unsigned long long)r.verified, (unsigned long long)r.closest_mismatches,
                     (unsigned long long)r.shadow_mismatches);
  std::cout << fmt("host         %.2f s: %.2f M simulated cycles/s, %.2f M rays/s\n", r.host_seconds,
                   cycles / r.host_seconds / 1e6, static_cast<double>(rays) / r.host_seconds / 1e6);
}

void run(const SimArgs& a) {
  sim::TniConfig cfg = a.config.empty() ? sim::TniConfig{} : sim::load_tni_config(a.config);
  if (a.no_skip) cfg.memory.skip_idle = false;
  if (a.scene.width) cfg.frame.width = static_cast<std::uint32_t>(*a.scene.width);
  if (a.scene.height) cfg.frame.height = static_cast<std::uint32_t>(*a.scene.height);
  if (!a.schedule.empty())
    cfg.frame.schedule = a.schedule == "interleaved" ? sim::Schedule::kInterleaved : sim::Schedule::kTwoPass;
  const std::uint64_t host = physical_memory_bytes().value_or(0), need = sim::frame_host_bytes(cfg, 0);
  if (host != 0 && need > host)
    throw UsageError(fmt("sim: a %ux%u frame (max depth %u) needs about %.1f GiB of host memory, more than this machine's %.1f GiB",
                         cfg.frame.width, cfg.frame.height, cfg.frame.max_depth, static_cast<double>(need) / (1u << 30),
                         static_cast<double>(host) / (1u << 30)));
  const LvbMode mode = parse_lvb_mode(a.lvb);
  const LvbBounds bounds = parse_lvb_bounds(a.bounds);
  std::ofstream json_out;
  if (!a.json.empty()) {
    json_out.open(a.json);
    if (!json_out) throw InputError(FileLoc{a.json, 0}, "cannot write the JSON file");
  }
  const LoadedScene loaded = load(a.scene);
  const Scene& scene = loaded.scene;
  const KdTree tree = KdTree::build(scene.triangle_vertices(), kd_config(a.kd));
  LvbTable bits;
  if (mode != LvbMode::kOff) bits = compute_lvb(tree, scene.light_positions(), {bounds, LvbMethod::kHierarchical}).table;
  sim::FrameOptions options;
  options.lvb = mode;
  options.verify = a.verify;
  const bool tty = ::isatty(STDERR_FILENO) == 1 && !a.quiet;
  int last = -1;
  if (tty)
    options.progress = [&](std::uint64_t done, std::uint64_t total) {
      const int percent = static_cast<int>(std::min<std::uint64_t>(100, 100 * done / std::max<std::uint64_t>(total, 1)));
      if (percent == last) return;
      last = percent;
      std::fprintf(stderr, "\rsim: [%-40s] %3d%% of about %llu rays", std::string(percent * 40 / 100, '#').c_str(), percent,
                   (unsigned long long)total);
      std::fflush(stderr);
    };
  sim::FrameResult result;
  try {
    result = sim::simulate_frame(scene, tree, mode == LvbMode::kOff ? nullptr : &bits, cfg, options);
  } catch (const sim::SimulationError& e) {
    if (last >= 0) std::fputc('\n', stderr);
    throw std::runtime_error(std::string("simulation aborted: ") + e.what());
  }
  if (last >= 0) std::fprintf(stderr, "\r\033[K");
  if (!a.json.empty()) {
    nlohmann::json j = {{"scene", scene.source},
                        {"lvb", {{"mode", to_string(mode)}, {"bounds", to_string(bounds)}}},
                        {"kd_preset", a.kd.preset},
                        {"leaves", tree.leaves().size()},
                        {"config", sim::to_json(cfg)},
                        {"result", sim::to_json(result)}};
    json_out << j.dump(2) << '\n';
    if (!json_out.flush()) throw InputError(FileLoc{a.json, 0}, "writing the JSON file failed");
  }
  if (!a.quiet) print_text(cfg, scene.source, mode, result);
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
  cmd->add_option("--lvb-bounds", args->bounds, "Leaf box for the bits: cell or tight")
      ->check(CLI::IsMember({"cell", "tight"}))
      ->capture_default_str();
  cmd->add_option("--schedule", args->schedule, "two_pass (default: primary pass, then shadow pass) or interleaved")
      ->check(CLI::IsMember({"two_pass", "interleaved"}));
  cmd->add_option("--json", args->json, "Write the configuration, result and statistics as JSON to FILE");
  cmd->add_flag("--verify", args->verify, "Check every ray's answer against the software kd-tree (exit 1 on a difference)");
  cmd->add_flag("--no-skip", args->no_skip, "Tick every component every cycle (the reference for idle skipping)");
  cmd->add_flag("--quiet,-q", args->quiet, "No summary and no progress bar");
  cmd->callback([args] { run(*args); });
}

}  // namespace lvbrt::cli
