#include "lvbrt/render/lvb_shadow_policy.h"

#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/geometry/optics.h"

namespace lvbrt {

// A shadow ray's origin lies epsilon off its hit point (whitted.h), epsilon <= kRayEpsilon x
// the largest coordinate; the bits must cover that, with room for rounding.
static_assert(2 * double(kRayEpsilon) <= kLvbRayStartSlack);

LvbShadowPolicy::LvbShadowPolicy(const KdTree& tree, const LvbTable& table, LvbMode mode, bool verify)
    : tree_(tree), table_(table), mode_(mode), verify_(verify),
      local_(std::vector<LvbLightCounts>(table.light_count())) {}

bool LvbShadowPolicy::occluded_in_leaf(std::uint32_t leaf, const Ray& ray) const {
  // The same watertight test on the same ray as a full trace, so a triangle of this leaf
  // blocks here exactly when it would block there.
  const WatertightRay w(ray);
  for (const std::uint32_t tri : tree_.leaf_triangles(leaf))
    if (blocks_segment(w, ray, tree_.triangles()[tri])) return true;
  return false;
}

ShadowDecision LvbShadowPolicy::decide(const ShadowQuery& q, Ray& ray) const {
  if (mode_ == LvbMode::kOff || q.leaf == kNoHit || table_.bit(q.leaf, q.light)) return ShadowDecision::kTrace;
  LvbLightCounts& c = local_.local()[q.light];
  ++c.culled;
  const bool blocked = mode_ == LvbMode::kExact && occluded_in_leaf(q.leaf, ray);
  if (verify_) {
    const bool truth = tree_.occluded(ray);
    c.truly_blocked += truth;
    c.wrong += truth != blocked;
  }
  return blocked ? ShadowDecision::kOccluded : ShadowDecision::kLit;
}

std::vector<LvbLightCounts> LvbShadowPolicy::counts() const {
  std::vector<LvbLightCounts> total(table_.light_count());
  for (const auto& part : local_)
    for (std::size_t l = 0; l < total.size(); ++l) {
      total[l].culled += part[l].culled;
      total[l].truly_blocked += part[l].truly_blocked;
      total[l].wrong += part[l].wrong;
    }
  return total;
}

}  // namespace lvbrt
