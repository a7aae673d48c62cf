#pragma once
// LVB shadow-test culling at render time (lvb-method.md §3, §5.1): the shadow policy that
// answers from the light visibility bits of the leaf in which the hit was confirmed.

#include <tbb/enumerable_thread_specific.h>

#include <string>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/lvb/lvb_mode.h"
#include "lvbrt/lvb/lvb_table.h"
#include "lvbrt/render/shadow_policy.h"

namespace lvbrt {

/// Per-light outcome of culled tests. With verification every culled ray is also traced in
/// full, so `truly_blocked` is known: paper mode's wrong culls, and the oracle.
struct LvbLightCounts {
  std::uint64_t culled = 0;         ///< tests answered without a full shadow ray (bit 0)
  std::uint64_t truly_blocked = 0;  ///< of those, blocked when traced in full (verify only)
  std::uint64_t wrong = 0;          ///< answers that differ from the full ray (verify only)
};

class LvbShadowPolicy {
 public:
  LvbShadowPolicy(const KdTree& tree, const LvbTable& table, LvbMode mode, bool verify);

  ShadowDecision decide(const ShadowQuery& query, Ray& ray) const;

  /// Totals over all threads (integer sums: independent of the thread count).
  std::vector<LvbLightCounts> counts() const;
  LvbMode mode() const { return mode_; }
  bool verify() const { return verify_; }

 private:
  bool occluded_in_leaf(std::uint32_t leaf, const Ray& ray) const;

  const KdTree& tree_;
  const LvbTable& table_;
  LvbMode mode_;
  bool verify_;
  // decide() runs on all threads at once; each keeps its own counters.
  mutable tbb::enumerable_thread_specific<std::vector<LvbLightCounts>> local_;
};

static_assert(ShadowPolicy<LvbShadowPolicy>);

}  // namespace lvbrt
