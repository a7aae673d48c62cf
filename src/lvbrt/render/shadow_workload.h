#pragma once
// The shadow tests a render would make, recorded instead of traced: the workload of the
// shadow-pass benchmark (`lvbrt bench lvb`), so that culling policies and engines are timed
// on exactly the rays and queries the renderer hands them.

#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/ray.h"
#include "lvbrt/render/render_options.h"
#include "lvbrt/render/shadow_policy.h"
#include "lvbrt/scene/scene.h"

namespace lvbrt {

/// One shadow test as the renderer proposes it to the shadow policy.
struct ShadowTest {
  ShadowQuery query;
  Ray ray;
};

/// Every shadow test (hits facing the light) of a kd-tree render of `scene` with `options`.
/// Nothing is traced for them, and the order is that of the tiles as the threads took them:
/// the set of tests is deterministic, their order is not.
std::vector<ShadowTest> record_shadow_tests(const Scene& scene, const KdTree& tree, const RenderOptions& options);

}  // namespace lvbrt
