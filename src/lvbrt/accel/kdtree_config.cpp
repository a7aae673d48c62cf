#include "lvbrt/accel/kdtree_config.h"

#include <algorithm>
#include <cmath>

#include "lvbrt/base/error.h"

namespace lvbrt {

int KdTreeConfig::depth_limit(std::size_t n) const {
  if (max_depth > 0) return std::min(max_depth, 60);
  const double d = depth_base + 1.3 * std::log2(static_cast<double>(std::max<std::size_t>(n, 1)));
  return std::clamp(static_cast<int>(std::lround(d)), 0, 60);
}

namespace {

struct Preset {
  const char* name;
  KdTreeConfig config;
};

// pbrt-v3 (KdTreeAccel): isectCost 80, traversalCost 1, emptyBonus 0.5, maxPrims 1.
// Wald & Havran 2006: K_T 15, K_I 20, empty-cut bonus 0.8 (their lambda).
// "default" uses Wald & Havran's costs, the faster of the two for rendering, with the depth
// rule 1.3·log2(N): the SAH with their bonus cuts empty corners off clipped triangles until
// the depth limit, and 7-8 fewer levels trace faster and build 3-5x faster
// (docs/DECISIONS.md, "kd-tree depth"; docs/BENCHMARKS.md). "paper" gives about
// the paper's leaf-to-triangle ratios (Table 3: 3,617 leaves / 10,125 triangles for the
// bunny, 30,660 / 102,142 for the kitchen, 34,509 / 71,581 for robots) so LVB can be compared
// at its granularity: pbrt's costs without an empty-space bonus, and nodes of up to 12
// triangles kept as leaves. Without the bonus the SAH stops cutting off empty slabs, and
// the leaf count follows the 12-triangle threshold on all three scenes (bunny.aff 0.361,
// kitchen 0.298, robots 0.459 leaves per triangle; docs/DECISIONS.md, "paper preset").
KdTreeConfig make(float traversal, float intersection, float bonus, bool bonus_all, int leaf_triangles,
                  float depth_base = 8) {
  KdTreeConfig c;
  c.depth_base = depth_base;
  c.traversal_cost = traversal;
  c.intersection_cost = intersection;
  c.empty_bonus = bonus;
  c.bonus_includes_traversal = bonus_all;
  c.leaf_triangles = leaf_triangles;
  return c;
}

const Preset kPresets[] = {
    {"default", make(15, 20, 0.2f, true, 0, 0)},
    {"wald-havran", make(15, 20, 0.2f, true, 0)},
    {"pbrt", make(1, 80, 0.5f, false, 1)},
    {"paper", make(1, 80, 0.0f, false, 12)},
};

}  // namespace

std::vector<std::string> kdtree_preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

KdTreeConfig kdtree_preset(const std::string& name) {
  for (const Preset& p : kPresets)
    if (name == p.name) return p.config;
  std::string known;
  for (const std::string& n : kdtree_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown kd-tree preset '" + name + "' (known: " + known + ")");
}

}  // namespace lvbrt
