#pragma once
// The shadow cache (the light buffer of Haines and Greenberg, 1986, and Radiance's per-light
// occluder cache): per light, a small grid of directions from the light, each cell holding the
// last triangle found blocking a shadow ray through it. A ray that must be traced first tests
// its cell's triangle with the traversal's own watertight test on the ray's exact [tmin, tmax]
// (blocks_segment, geometry/triangle.h); if that triangle blocks it, the answer is "occluded",
// which is exactly what a full traversal would answer; otherwise the ray is traced and the
// occluder the engine reports replaces the cell's entry. It combines with any shadow policy
// (the per-triangle classes decide first, the cache only sees what they leave to a ray).
//
// Each thread has its own cache, cleared at the start of every tile: no races, and what a
// tile's rays find in the cache depends only on the tile, so the counters (and the images,
// which no cache decision can change) do not depend on the thread count.

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/triangle.h"
#include "lvbrt/render/class_shadow_policy.h"
#include "lvbrt/render/ray_engine.h"
#include "lvbrt/render/shadow_policy.h"

namespace lvbrt {

struct ShadowCacheOptions {
  /// Cells per edge of each cube face of a light's directional grid (6 x grid^2 cells per
  /// light); 0: one cell per light, the last occluder found for that light. 0 measured best:
  /// a tile's rays to one light span a small cone, and with the cache cleared per tile a grid
  /// finds no more hits (kitchen_paper 14.07% at 0 and at 8, 13.17% at 32) and costs its
  /// cell lookups (docs/BENCHMARKS.md, "Shadow cache").
  int grid = 0;
  /// The most rays answered per engine call: a batch's rays see the occluders found by the
  /// batches before it (in the same tile) and are traced together (packets form within a
  /// batch). Each tile starts with a batch of one ray, and each batch doubles the next, so
  /// an empty cache fills after a few rays rather than after a whole batch of misses.
  /// 1024 (a tile's worth) measured best: smaller batches find a few more hits but cost the
  /// kd-tree its packets (docs/BENCHMARKS.md, "Shadow cache").
  int batch = 1024;
};

inline constexpr int kMaxShadowCacheGrid = 64;

/// One thread's cache: per light and direction cell, a triangle index (kNoHit: empty).
class ShadowCache {
 public:
  ShadowCache(std::size_t lights, int grid);
  /// Cells per light for a grid (throws std::invalid_argument outside 0..kMaxShadowCacheGrid).
  static std::uint32_t cells_for(int grid);

  /// The cell of a shadow ray's direction (toward the light): cube-map face of its largest
  /// component, then a grid x grid square on that face. NaN components land in cell 0.
  std::uint32_t cell(const Vec3f& dir) const;
  std::uint32_t& entry(std::uint32_t light, std::uint32_t cell) { return occluder_[light * cells_ + cell]; }
  std::uint32_t cells_per_light() const { return cells_; }
  void clear() { std::fill(occluder_.begin(), occluder_.end(), kNoHit); }

 private:
  int grid_;
  std::uint32_t cells_;
  std::vector<std::uint32_t> occluder_;
};

/// Per light: what the cache did with the tests that reached it (the ones to be traced).
struct CacheLightCounts {
  std::uint64_t probed = 0;  ///< tests that reached the cache
  std::uint64_t hits = 0;    ///< of those, answered occluded by the cell's triangle, no traversal
  std::uint64_t wrong = 0;   ///< hits whose full ray (exact kd-tree) is clear (verify only; must stay 0)
};

/// The shadow policy with a cache: decisions are the class policy's (or none: every test goes
/// to the cache), and the rays left to trace go through the cache (trace()).
class ShadowCachePolicy {
 public:
  /// `triangles`: the scene's (Scene::triangle_vertices(), which both engines were built
  /// from). `classes` (may be null) decides first; `verify_tree` (may be null) traces every
  /// cache hit to count wrong ones.
  ShadowCachePolicy(std::span<const TriangleVertices> triangles, std::size_t lights, const ShadowCacheOptions& options,
                    const ClassShadowPolicy* classes = nullptr, const KdTree* verify_tree = nullptr);

  ShadowDecision decide(const ShadowQuery& query, Ray& ray) const {
    return classes_ ? classes_->decide(query, ray) : ShadowDecision::kTrace;
  }
  /// Clears the calling thread's cache.
  void begin_tile() const;
  /// Answers rays[i] (to light lights[i]) in `answers`: kShadowCached, kShadowBlocked or kShadowClear.
  template <OccluderEngine E>
  void trace(const E& engine, std::span<const Ray> rays, std::span<const std::uint32_t> lights,
             std::span<std::uint8_t> answers) const;

  /// Totals over all threads (integer sums: independent of the thread count).
  std::vector<CacheLightCounts> counts() const;
  const ShadowCacheOptions& options() const { return options_; }
  std::uint32_t cells_per_light() const { return ShadowCache::cells_for(options_.grid); }
  bool verify() const { return verify_tree_ != nullptr; }

 private:
  struct Local {
    ShadowCache cache;
    std::size_t next_batch = 1;         // rays in the next batch (doubling up to options_.batch)
    std::vector<CacheLightCounts> counts;
    std::vector<Ray> rays;              // a batch's rays to trace
    std::vector<std::uint32_t> slots;   // their index in the call's rays
    std::vector<std::uint32_t> cells;   // their cache cell
    std::vector<std::uint32_t> found;   // the engine's occluders
  };
  /// Whether the cell's triangle answers the ray (counted); otherwise the ray is queued.
  bool answer_from_cache(Local& local, const Ray& ray, std::uint32_t light, std::uint32_t cell) const;

  std::span<const TriangleVertices> triangles_;
  std::size_t lights_;
  ShadowCacheOptions options_;
  const ClassShadowPolicy* classes_;
  const KdTree* verify_tree_;
  mutable tbb::enumerable_thread_specific<Local> local_;
};

static_assert(ShadowPolicy<ShadowCachePolicy>);
static_assert(TracesShadowRays<ShadowCachePolicy, KdTreeEngine> && TracesShadowRays<ShadowCachePolicy, EmbreeEngine>);

template <OccluderEngine E>
void ShadowCachePolicy::trace(const E& engine, std::span<const Ray> rays, std::span<const std::uint32_t> lights,
                              std::span<std::uint8_t> answers) const {
  Local& s = local_.local();
  const std::size_t most = static_cast<std::size_t>(options_.batch);
  for (std::size_t begin = 0, end = 0; begin < rays.size(); begin = end) {
    end = std::min(rays.size(), begin + s.next_batch);
    s.next_batch = std::min(most, 2 * s.next_batch);
    s.rays.clear();
    s.slots.clear();
    s.cells.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t cell = s.cache.cell(rays[i].dir);
      if (answer_from_cache(s, rays[i], lights[i], cell)) {
        answers[i] = kShadowCached;
        continue;
      }
      s.rays.push_back(rays[i]);
      s.slots.push_back(static_cast<std::uint32_t>(i));
      s.cells.push_back(cell);
    }
    s.found.resize(s.rays.size());
    engine.occluders(std::span<const Ray>(s.rays), std::span<std::uint32_t>(s.found));
    for (std::size_t j = 0; j < s.found.size(); ++j) {
      const std::uint32_t i = s.slots[j];
      answers[i] = s.found[j] == kNoHit ? kShadowClear : kShadowBlocked;
      if (s.found[j] != kNoHit) s.cache.entry(lights[i], s.cells[j]) = s.found[j];
    }
  }
}

}  // namespace lvbrt
