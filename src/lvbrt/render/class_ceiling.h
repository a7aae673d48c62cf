#pragma once
// The ceiling of the per-triangle visibility classes (issue 20): of the shadow tests a render
// makes, how many fall in a part, at the subdivision depth limit, that is in fact uniformly lit
// or uniformly shadowed. No exact classifier at that depth can decide more; the classes'
// decided share is measured against it. "In fact" is judged by dense sampling with the
// renderer's own shadow rays (a grid of points over the closed part), so it is an estimate
// from above: a shadow smaller than the grid's spacing goes unseen.

#include <cstdint>
#include <span>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/render/shadow_workload.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

struct CeilingOptions {
  int depth = 3;           ///< the classes' subdivision depth limit
  int grid = 8;            ///< samples per part: (grid + 1)(grid + 2) / 2 points, corners and edges included
};

/// Per light: the tests, and those whose depth-limit part every facing sample of finds lit,
/// or finds shadowed; the distinct parts sampled and the rays traced for them.
struct CeilingCounts {
  std::uint64_t tests = 0, uniform_lit = 0, uniform_shadowed = 0;
  std::uint64_t parts = 0, rays = 0;
  double share() const { return tests ? double(uniform_lit + uniform_shadowed) / double(tests) : 0.0; }
};

/// The ceiling for `tests` (as record_shadow_tests gives them) in `scene`, whose triangles
/// `tree` was built from. Multithreaded; the counts do not depend on the thread count.
std::vector<CeilingCounts> measure_class_ceiling(const Scene& scene, const KdTree& tree,
                                                 std::span<const ShadowTest> tests, const CeilingOptions& options);

}  // namespace lvbrt
