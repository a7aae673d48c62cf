#include "lvbrt/render/shadow_cache.h"

#include <cmath>
#include <stdexcept>

namespace lvbrt {

std::uint32_t ShadowCache::cells_for(int grid) {
  if (grid < 0 || grid > kMaxShadowCacheGrid) throw std::invalid_argument("shadow cache: grid out of range");
  return grid == 0 ? 1u : 6u * static_cast<std::uint32_t>(grid) * static_cast<std::uint32_t>(grid);
}

ShadowCache::ShadowCache(std::size_t lights, int grid) : grid_(grid), cells_(cells_for(grid)) {
  occluder_.assign(lights * cells_, kNoHit);
}

std::uint32_t ShadowCache::cell(const Vec3f& dir) const {
  if (grid_ == 0) return 0;
  const float ax = std::abs(dir.x), ay = std::abs(dir.y), az = std::abs(dir.z);
  const int k = ax >= ay ? (ax >= az ? 0 : 2) : (ay >= az ? 1 : 2);
  const float major = std::abs(dir[k]);
  if (!(major > 0)) return 0;
  const std::uint32_t face = 2u * static_cast<std::uint32_t>(k) + (dir[k] < 0 ? 1u : 0u);
  // Position on the face in [0, grid): NaN and out-of-range values clamp without a cast of NaN.
  const auto square = [&](float c) {
    const float f = (c / major + 1.0f) * 0.5f * static_cast<float>(grid_);
    return f >= 1.0f ? std::min(static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(grid_ - 1)) : 0u;
  };
  const std::uint32_t g = static_cast<std::uint32_t>(grid_);
  return (face * g + square(dir[(k + 1) % 3])) * g + square(dir[(k + 2) % 3]);
}

ShadowCachePolicy::ShadowCachePolicy(std::span<const TriangleVertices> triangles, std::size_t lights,
                                     const ShadowCacheOptions& options, const ClassShadowPolicy* classes,
                                     const KdTree* verify_tree)
    : triangles_(triangles), lights_(lights), options_(options), classes_(classes), verify_tree_(verify_tree),
      local_([lights, grid = options.grid] {
        return Local{ShadowCache(lights, grid), 1, std::vector<CacheLightCounts>(lights), {}, {}, {}, {}};
      }) {
  if (options.batch < 1) throw std::invalid_argument("shadow cache: batch must be positive");
  ShadowCache::cells_for(options.grid);  // checks the grid here rather than on the first thread to use it
}

void ShadowCachePolicy::begin_tile() const {
  Local& s = local_.local();
  s.cache.clear();
  s.next_batch = 1;
}

bool ShadowCachePolicy::answer_from_cache(Local& s, const Ray& ray, std::uint32_t light, std::uint32_t cell) const {
  CacheLightCounts& c = s.counts[light];
  ++c.probed;
  const std::uint32_t tri = s.cache.entry(light, cell);
  if (tri == kNoHit || !blocks_segment(WatertightRay(ray), ray, triangles_[tri])) return false;
  ++c.hits;
  if (verify_tree_) c.wrong += !verify_tree_->occluded(ray);
  return true;
}

std::vector<CacheLightCounts> ShadowCachePolicy::counts() const {
  std::vector<CacheLightCounts> total(lights_);
  for (const Local& part : local_)
    for (std::size_t l = 0; l < total.size(); ++l) {
      total[l].probed += part.counts[l].probed;
      total[l].hits += part.counts[l].hits;
      total[l].wrong += part.counts[l].wrong;
    }
  return total;
}

}  // namespace lvbrt
