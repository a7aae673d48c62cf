#pragma once
// A whole frame on the simulated T&I engine (tni-simulator.md §2.4): the camera's primary
// rays, with max_depth > 0 each generation of reflection and refraction rays, then the
// shader's shadow rays of every hit with the Shadow Culling Unit in front (LVB off, paper or
// exact), in the configured schedule. "all" is every pass, "shadow" the shadow pass alone, as
// the paper's Table 6 (docs/sim.md "Frames").

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/lvb/lvb_mode.h"
#include "lvbrt/lvb/lvb_table.h"
#include "lvbrt/scene/scene.h"
#include "lvbrt/sim/core/time.h"
#include "lvbrt/sim/memsys/trace.h"
#include "lvbrt/sim/units/tni_config.h"

namespace lvbrt::sim {

struct FrameOptions {
  LvbMode lvb = LvbMode::kOff;
  /// Check every ray's answer against the software kd-tree (intersect, occluded, the leaf-only
  /// test of exact LVB) and count the differences.
  bool verify = false;
  /// Called now and then with rays finished and an estimate of all the frame's rays.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  /// When set, every lookup of the units is appended to it (TniMachine::record_accesses).
  std::vector<TraceEntry>* trace = nullptr;
};

/// One pass of the schedule: its name ("primary", "reflection/refraction N", "shadow", or for
/// the interleaved schedule "all rays" and "shadow (separate run)"), its simulated core
/// cycles and the rays it dispatched.
struct PassResult {
  std::string name;
  Cycle cycles = 0;
  std::uint64_t rays = 0;
};

/// The Shadow Culling Unit's view of one light: its tests (one per primary hit), those behind
/// the surface, those with bit 0 (culled; of them, those facing the light, which is what the
/// renderer counts), and what was traced: full shadow rays and exact mode's leaf-only tests.
struct LightCulling {
  std::uint64_t tests = 0, facing_away = 0, culled = 0, culled_facing = 0, shadow_rays = 0, leaf_only = 0;
};

struct FrameResult {
  std::vector<PassResult> passes;
  Cycle all_cycles = 0, shadow_cycles = 0;
  double core_mhz = 1000;
  double ms_all() const { return static_cast<double>(all_cycles) / (core_mhz * 1000); }
  double ms_shadow() const { return static_cast<double>(shadow_cycles) / (core_mhz * 1000); }
  std::uint64_t primary_rays = 0, primary_hits = 0, shadow_rays = 0, leaf_only_rays = 0;
  std::uint64_t secondary_rays = 0, secondary_hits = 0;  ///< reflection and refraction (max_depth > 0)
  std::vector<LightCulling> lights;
  /// Unit passes per ray kind, summed: what the traversal cost.
  std::uint64_t trv_passes = 0, list_passes = 0, ist_passes = 0, restarts = 0;
  /// With verify: rays checked and answers that differ from the software kd-tree's.
  std::uint64_t verified = 0, closest_mismatches = 0, shadow_mismatches = 0;
  double host_seconds = 0;
  std::uint64_t engine_steps = 0, engine_ticks = 0;
  nlohmann::json stats;  ///< the memory system's and the units' statistics (separate runs under "shadow_run")
};

/// Simulates a frame of `scene` (its camera at config.frame's resolution) traced through
/// `tree`, whose leaves `lvb` (needed unless options.lvb is off) holds the bits of, one bit
/// per scene light. Throws SimulationError on a hang and std::invalid_argument on bad input.
FrameResult simulate_frame(const Scene& scene, const KdTree& tree, const LvbTable* lvb, const TniConfig& config,
                           const FrameOptions& options);

/// About how many bytes of host memory simulating a frame of `config` with `lights` lights
/// takes beyond the scene and tree: the memory system (MemoryConfig::host_bytes), the ray
/// pool, and the closest-hit rays with their hits (every generation of a max_depth > 0 frame
/// counted as up to two rays per ray before it, the reflection and the refraction, capped at
/// 64 per pixel), so a caller can refuse a frame the machine cannot hold.
std::uint64_t frame_host_bytes(const TniConfig& config, std::size_t lights);

/// A frame's result as JSON (passes, ms, rays, culling per light, unit passes, verification,
/// host time, statistics).
nlohmann::json to_json(const FrameResult& r);

}  // namespace lvbrt::sim
