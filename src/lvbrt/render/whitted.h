#pragma once
// The Whitted integrator, a template over the ray engine and the shadow policy (so both are
// direct calls in the hot loop). Each tile is traced breadth-first: all rays of one bounce are
// intersected, then shaded, then their shadow rays are traced, then the next bounce. Whitted
// shading is a sum of weighted terms, so this gives the same image as recursion, and it lets
// the phases be timed per tile and bounce with a handful of clock reads instead of one per ray.
// Tiles share nothing mutable, and each tile's pixels and counters are summed in a fixed order:
// the image and the counters do not depend on the thread count.

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "lvbrt/base/stopwatch.h"
#include "lvbrt/render/image.h"
#include "lvbrt/render/light_test_map.h"
#include "lvbrt/geometry/optics.h"
#include "lvbrt/render/ray_engine.h"
#include "lvbrt/render/render_options.h"
#include "lvbrt/render/render_stats.h"
#include "lvbrt/render/shadow_policy.h"
#include "lvbrt/render/surface.h"
#include "lvbrt/scene/pinhole.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

struct RenderResult {
  Image image;  ///< linear RGB
  RenderStats stats;
  std::vector<LightTestTally> light_map;  ///< one per pixel when RenderOptions::light_map is set
};

namespace whitted_detail {

/// A ray of the current bounce: the product of the weights on its path and its pixel.
struct PathRay {
  Ray ray;
  Rgb weight;
  std::uint32_t pixel;  // index in the tile
  bool refraction;      // kind, for the counters (primary rays: false)
};

/// A light's contribution that holds unless the ray finds an occluder.
struct ShadowJob {
  Ray ray;
  Rgb contribution;
  std::uint32_t pixel;
  std::uint32_t light;
  bool trace;   ///< false: the policy already knows the light is visible
  bool mapped;  ///< a test of the light-test map (RenderOptions::light_map)
};

/// Per-thread buffers, reused from tile to tile.
struct TileScratch {
  std::vector<PathRay> current, next;
  std::vector<RayHit> hits;
  std::vector<ShadowJob> shadows;
  std::vector<Rgb> accum;
  std::vector<LightTestTally> map;    // per tile pixel, when the light-test map is on
  std::vector<Ray> rays;              // one bounce's rays, or the shadow rays to trace, as a batch
  std::vector<std::uint32_t> lights;  // the shadow batch's lights
  std::vector<std::uint8_t> blocked;  // the shadow batch's answers (kShadowClear, ...)
};

inline double since(std::chrono::steady_clock::time_point& last) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - last).count();
  last = now;
  return s;
}

}  // namespace whitted_detail

template <RayEngine E, ShadowPolicy P = TraceAllShadows>
class WhittedTracer {
 public:
  WhittedTracer(const Scene& scene, const E& engine, const P& policy, const RenderOptions& options)
      : scene_(scene), engine_(engine), policy_(policy), options_(options), pinhole_(scene.camera),
        pattern_(sample_pattern(options.spp)) {}

  /// Renders pixels [x0, x1) x [y0, y1) into `image` and adds its counters to `stats`;
  /// fills the tile's part of `light_map` (one tally per image pixel) unless it is empty.
  void render_tile(int x0, int y0, int x1, int y1, Image& image, RenderStats& stats,
                   std::span<LightTestTally> light_map, whitted_detail::TileScratch& s) const {
    using namespace whitted_detail;
    auto clock = std::chrono::steady_clock::now();
    begin_shadow_tile(policy_);
    const int w = x1 - x0;
    s.accum.assign(static_cast<std::size_t>(w) * (y1 - y0), Rgb{});
    s.map.assign(light_map.empty() ? 0 : s.accum.size(), LightTestTally{});
    s.current.clear();
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        for (const Vec2f& o : pattern_)
          s.current.push_back({pinhole_.ray(x + double(o.x), y + double(o.y)), Rgb{1, 1, 1},
                               static_cast<std::uint32_t>((y - y0) * w + (x - x0)), false});
    stats.primary_rays += s.current.size();
    trace(s);
    stats.times.primary += since(clock);

    for (int depth = 0;; ++depth) {
      s.next.clear();
      s.shadows.clear();
      for (std::size_t i = 0; i < s.current.size(); ++i) shade(s.current[i], s.hits[i], depth, s, stats);
      stats.times.shading += since(clock);

      // One batch call for the tile's shadow rays (the kd-tree groups coherent ones into
      // packets; a policy with a cache answers some itself); every answer equals the
      // single-ray call's, so the image does not change.
      s.rays.clear();
      s.lights.clear();
      for (const ShadowJob& job : s.shadows)
        if (job.trace) s.rays.push_back(job.ray), s.lights.push_back(job.light);
      s.blocked.resize(s.rays.size());
      trace_shadow_batch(engine_, policy_, std::span<const Ray>(s.rays), std::span<const std::uint32_t>(s.lights),
                         std::span<std::uint8_t>(s.blocked));
      std::size_t traced = 0;
      for (const ShadowJob& job : s.shadows) {
        const std::uint8_t answer = job.trace ? s.blocked[traced++] : kShadowClear;
        LightStats& ls = stats.lights[job.light];
        if (job.trace) ++(answer == kShadowCached ? ls.cache_hits : ls.traced);
        const bool blocked = answer != kShadowClear;
        if (!blocked)
          s.accum[job.pixel] += job.contribution;
        else if (answer == kShadowBlocked)
          ++ls.occluded;
        if (job.mapped) tally(job, blocked, s.map[job.pixel]);
      }
      stats.times.shadow += since(clock);

      if (s.next.empty()) break;
      std::swap(s.current, s.next);
      for (const PathRay& r : s.current) ++(r.refraction ? stats.refraction_rays : stats.reflection_rays);
      trace(s);
      stats.times.secondary += since(clock);
    }

    const float scale = 1.0f / static_cast<float>(pattern_.size());
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) image.at(x, y) = s.accum[static_cast<std::size_t>(y - y0) * w + (x - x0)] * scale;
    if (!light_map.empty())
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
          light_map[static_cast<std::size_t>(y) * image.width + x] = s.map[static_cast<std::size_t>(y - y0) * w + (x - x0)];
    stats.times.shading += since(clock);
  }

 private:
  // A mapped test's outcome; a culled one is checked against the full shadow ray.
  void tally(const whitted_detail::ShadowJob& job, bool blocked, LightTestTally& t) const {
    if (job.trace)
      ++(blocked ? t.traced_blocked : t.traced_lit);
    else
      ++(engine_.occluded(job.ray) ? t.culled_wrong : t.culled_lit);
  }

  void trace(whitted_detail::TileScratch& s) const {
    s.rays.resize(s.current.size());
    for (std::size_t i = 0; i < s.current.size(); ++i) s.rays[i] = s.current[i].ray;
    s.hits.resize(s.current.size());
    engine_.intersect(std::span<const Ray>(s.rays), std::span<RayHit>(s.hits));
  }

  void shade(const whitted_detail::PathRay& r, const RayHit& hit, int depth, whitted_detail::TileScratch& s,
             RenderStats& stats) const {
    using namespace whitted_detail;
    if (!hit.hit()) {
      s.accum[r.pixel] += r.weight * scene_.background;
      return;
    }
    ++(depth == 0 ? stats.primary_hits : r.refraction ? stats.refraction_hits : stats.reflection_hits);
    const SurfacePoint sp = surface_at(scene_, r.ray, hit);
    const Material& m = *sp.material;
    const Vec3f& ng = sp.geometric_normal;
    const Vec3f& ns = sp.shading_normal;
    s.accum[r.pixel] += r.weight * (scene_.ambient * m.ambient * sp.texture);

    // Direct light: Lambert and Phong (exponent = the file's shine) per unoccluded light.
    const Rgb diffuse = m.diffuse * sp.texture;
    const bool has_specular = max_component(m.specular) > 0;
    const Vec3f view = -r.ray.dir;
    for (std::uint32_t li = 0; li < scene_.lights.size(); ++li) {
      const PointLight& light = scene_.lights[li];
      LightStats& ls = stats.lights[li];
      const bool mapped = depth == 0 && !s.map.empty() && li == static_cast<std::uint32_t>(options_.light_map);
      ++ls.tests;
      const HitToLight test = toward_light(sp, Vec3f(light.position));
      // Behind the surface (geometrically or for the shading normal): no light, no ray.
      if (!test.faces_light) {
        ++ls.facing_away;
        if (mapped) ++s.map[r.pixel].facing_away;
        continue;
      }
      const Vec3f& l = test.to_light_unit;
      Rgb c = diffuse * test.n_dot_l;
      if (has_specular) {
        const float r_dot_v = dot(reflect(-l, ns), view);
        if (r_dot_v > 0) c += m.specular * std::pow(r_dot_v, m.shininess);
      }
      c = r.weight * light.color * c;
      Ray shadow = test.ray;
      const ShadowQuery query{sp.position, ng, hit.triangle, hit.u, hit.v, hit.leaf, li, depth};
      switch (policy_.decide(query, shadow)) {
        case ShadowDecision::kTrace:  // counted once answered (traced, or a cache hit)
          s.shadows.push_back({shadow, c, r.pixel, li, true, mapped});
          break;
        case ShadowDecision::kLit:
          // Queued like a traced ray so contributions are summed in the same order as
          // without culling: exact LVB must give a bit-identical image.
          ++ls.decided_lit;
          s.shadows.push_back({shadow, c, r.pixel, li, false, mapped});
          break;
        case ShadowDecision::kOccluded:
          ++ls.decided_occluded;
          if (mapped) ++(engine_.occluded(shadow) ? s.map[r.pixel].culled_blocked : s.map[r.pixel].culled_wrong);
          break;
      }
    }

    // Secondary rays: mirror reflection weighted by the specular colour, refraction by T.
    if (!has_specular && !(m.transmittance > 0)) return;
    if (depth >= options_.max_depth) {
      ++stats.depth_limited;
      return;
    }
    const SecondaryRays next = secondary_rays(m, sp, r.ray.dir, r.weight, options_.min_weight);
    if (next.refraction) s.next.push_back({next.refraction->ray, next.refraction->weight, r.pixel, true});
    if (next.reflection) {
      s.next.push_back({next.reflection->ray, next.reflection->weight, r.pixel, false});
      stats.total_internal_reflections += next.total_internal_reflection;
    }
    stats.cut_off += next.cut_off;
  }

  const Scene& scene_;
  const E& engine_;
  const P& policy_;
  RenderOptions options_;
  Pinhole pinhole_;
  std::vector<Vec2f> pattern_;
};

/// Renders `scene` (its camera's view and resolution) with `engine` and `policy`, tiles in
/// parallel on the current task arena. Throws std::invalid_argument for invalid options.
template <RayEngine E, ShadowPolicy P = TraceAllShadows>
RenderResult render_whitted(const Scene& scene, const E& engine, const RenderOptions& options,
                            const P& policy = {}, const RenderProgress& progress = {}) {
  if (options.spp < 1 || options.max_depth < 0 || options.tile_size < 1 || !(options.min_weight >= 0))
    throw std::invalid_argument("render: spp and tile size must be positive, max depth and min weight not negative");
  if (options.light_map >= 0 && (options.light_map >= static_cast<int>(scene.lights.size()) || options.spp > 0xffff))
    throw std::invalid_argument("render: the light-test map needs an existing light and at most 65535 spp");
  Stopwatch wall;
  const int width = scene.camera.width, height = scene.camera.height;
  const int ts = options.tile_size;
  const int tiles_x = (width + ts - 1) / ts, tiles_y = (height + ts - 1) / ts;
  const std::size_t tiles = static_cast<std::size_t>(tiles_x) * tiles_y;
  RenderResult result{Image(width, height), {}, {}};
  if (options.light_map >= 0) result.light_map.resize(static_cast<std::size_t>(width) * height);
  std::vector<RenderStats> tile_stats(tiles);
  for (RenderStats& t : tile_stats) t.lights.resize(scene.lights.size());
  const WhittedTracer<E, P> tracer(scene, engine, policy, options);
  tbb::enumerable_thread_specific<whitted_detail::TileScratch> scratch;
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, tiles, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        whitted_detail::TileScratch& s = scratch.local();
        for (std::size_t t = range.begin(); t != range.end(); ++t) {
          const int x0 = static_cast<int>(t % tiles_x) * ts, y0 = static_cast<int>(t / tiles_x) * ts;
          tracer.render_tile(x0, y0, std::min(x0 + ts, width), std::min(y0 + ts, height), result.image,
                             tile_stats[t], result.light_map, s);
          const std::size_t n = done.fetch_add(1) + 1;
          if (progress) progress(n, tiles);
        }
      },
      tbb::simple_partitioner());
  result.stats.lights.resize(scene.lights.size());
  for (const RenderStats& t : tile_stats) result.stats += t;  // tile order: deterministic sums
  result.stats.wall_seconds = wall.seconds();
  result.stats.threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()),
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  return result;
}

}  // namespace lvbrt
