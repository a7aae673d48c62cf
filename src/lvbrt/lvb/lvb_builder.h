#pragma once
// The LVB preprocess (lvb-method.md §2): for every non-empty leaf and light, is any other
// non-empty leaf's box inside the shaft between the light and the leaf's box?

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/lvb/lvb_table.h"
#include "lvbrt/lvb/shaft.h"

namespace lvbrt {

/// Which box stands for a leaf (lvb-method.md §5.2).
enum class LvbBounds { kCell, kTight };
/// The paper's O(n^2) loop with the candidate filter, or the kd-tree walk (§5.4).
enum class LvbMethod { kReference, kHierarchical };

LvbBounds parse_lvb_bounds(const std::string& name);  // "cell" | "tight"; InputError otherwise
const char* to_string(LvbBounds b);

/// "conservative" | "naive" | "all-corners" | "centre"; InputError otherwise.
BlockerTest parse_blocker_test(const std::string& name);
const char* to_string(BlockerTest t);
/// Only the conservative test gives bits that never cull a blocked shadow ray.
inline bool safe_for_rendering(BlockerTest t) { return t == BlockerTest::kConservative; }

struct LvbOptions {
  LvbBounds bounds = LvbBounds::kCell;
  LvbMethod method = LvbMethod::kHierarchical;
  BlockerTest test = BlockerTest::kConservative;  ///< the others are for study (safe_for_rendering)
};

/// Counts per light, gathered while computing the bits.
struct LvbLightStats {
  std::uint64_t culled_leaves = 0;        ///< non-empty leaves with bit 0
  std::uint64_t frustum_cases[4] = {};    ///< non-empty leaves by number of frustums (0 = light inside)
  std::uint64_t candidates = 0;           ///< boxes passing the candidate filter (reference)
  std::uint64_t box_tests = 0;            ///< frustum inclusion tests of boxes (both methods)
};

struct LvbResult {
  LvbTable table;
  std::vector<LvbLightStats> per_light;
  std::size_t nonempty_leaves = 0;
  double seconds = 0;
  double margin = 0;  ///< the widening used (absolute, scene units)
};

/// Computes the bits for all lights. Parallel over leaves; the result does not depend on the
/// thread count, and both methods give identical tables.
LvbResult compute_lvb(const KdTree& tree, std::span<const Vec3d> lights, const LvbOptions& options);

/// How far outside the leaf's box a shadow ray's segment may stray, relative to the tree's
/// largest coordinate, and still be covered by the bits. lvbrt's renderer moves the origin by
/// epsilon <= 2^-16 of it off the surface (the segment then lies within epsilon of the one
/// from the hit point; starting at tmin only shortens it), checked by a static_assert there;
/// this allows twice that, for the rounding of the origin and direction.
inline constexpr double kLvbRayStartSlack = 1.0 / 32768.0;

/// The widening used for a tree: the tree's hit-confirmation tolerance (a hit point can lie
/// that far outside its leaf's cell) plus kLvbRayStartSlack times its largest coordinate, so
/// that neither rounding nor the shadow ray's offset start produces a wrong cull.
double lvb_margin(const KdTree& tree);

}  // namespace lvbrt
