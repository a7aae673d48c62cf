#pragma once
// Counters and phase times of a render. Each tile fills its own RenderStats; the renderer
// merges them in tile order, so the totals do not depend on the thread count (times do).

#include <cstdint>
#include <vector>

namespace lvbrt {

/// Shadow work for one light. tests = facing_away + decided_lit + decided_occluded + cache_hits
/// + traced: the paper's convention counts `tests` (one per hit per light), ray counts use `traced`.
struct LightStats {
  std::uint64_t tests = 0;             ///< hits considered for this light
  std::uint64_t facing_away = 0;       ///< light behind the surface: no ray, no light
  std::uint64_t traced = 0;            ///< shadow rays traced
  std::uint64_t occluded = 0;          ///< ... of which found blocked
  std::uint64_t decided_lit = 0;       ///< answered lit by the shadow policy without a ray
  std::uint64_t decided_occluded = 0;  ///< answered occluded by the shadow policy without a ray
  std::uint64_t cache_hits = 0;        ///< to be traced, answered occluded by a cached occluder (shadow_cache.h)

  LightStats& operator+=(const LightStats& o);
};

/// Phase times, summed over tiles (thread-seconds; with n busy threads they add up to about n
/// times the wall time). Measured per tile and bounce with a steady clock around each phase.
struct PhaseTimes {
  double primary = 0;    ///< generating and tracing camera rays (closest hit)
  double secondary = 0;  ///< tracing reflection and refraction rays (closest hit)
  double shadow = 0;     ///< tracing shadow rays (any hit)
  double shading = 0;    ///< everything else: surface evaluation, lights, spawning rays
  double total() const { return primary + secondary + shadow + shading; }
  PhaseTimes& operator+=(const PhaseTimes& o);
};

struct RenderStats {
  std::uint64_t primary_rays = 0, primary_hits = 0;
  std::uint64_t reflection_rays = 0, reflection_hits = 0;
  std::uint64_t refraction_rays = 0, refraction_hits = 0;
  std::uint64_t total_internal_reflections = 0;  ///< included in reflection_rays
  std::uint64_t cut_off = 0;       ///< secondary rays not traced: weight below min_weight
  std::uint64_t depth_limited = 0; ///< hits that would have spawned rays beyond max_depth
  std::vector<LightStats> lights;  ///< one per scene light
  PhaseTimes times;
  double wall_seconds = 0;  ///< of the whole render (set by the renderer, not merged)
  int threads = 0;          ///< worker threads available to the render

  LightStats shadow_totals() const;
  std::uint64_t closest_hit_rays() const { return primary_rays + reflection_rays + refraction_rays; }
  std::uint64_t hits() const { return primary_hits + reflection_hits + refraction_hits; }
  /// Every ray handed to the engine (closest hit and shadow).
  std::uint64_t rays_traced() const { return closest_hit_rays() + shadow_totals().traced; }
  /// Adds counters and times (not wall_seconds or threads).
  RenderStats& operator+=(const RenderStats& o);
};

}  // namespace lvbrt
