#pragma once
// Shadow culling with the per-triangle visibility classes (visibility/triangle_classes.h):
// LIT answers lit, SHADOWED answers occluded, TEST traces the ray. Works with any engine,
// since it needs only the hit's triangle and barycentrics.

#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/render/shadow_policy.h"
#include "lvbrt/visibility/triangle_classes.h"

namespace lvbrt {

/// Per light: what the classes decided, and with verification how many decisions the full
/// ray (traced by the exact kd-tree) contradicts.
struct ClassLightCounts {
  std::uint64_t decided_lit = 0, decided_shadowed = 0, traced = 0;
  std::uint64_t wrong_lit = 0, wrong_shadowed = 0;  ///< verify only
};

class ClassShadowPolicy {
 public:
  /// `verify_tree` (may be null) traces every decided test to count wrong decisions.
  ClassShadowPolicy(const ClassTable& table, const KdTree* verify_tree);

  ShadowDecision decide(const ShadowQuery& query, Ray& ray) const;

  /// Totals over all threads (integer sums: independent of the thread count).
  std::vector<ClassLightCounts> counts() const;
  bool verify() const { return verify_tree_ != nullptr; }

 private:
  const ClassTable& table_;
  const KdTree* verify_tree_;
  mutable tbb::enumerable_thread_specific<std::vector<ClassLightCounts>> local_;
};

static_assert(ShadowPolicy<ClassShadowPolicy>);

}  // namespace lvbrt
