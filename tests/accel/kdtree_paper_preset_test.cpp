// The `paper` preset lands at the leaf-to-triangle ratios of the paper's trees (Table 3) on
// our versions of its three scenes, where docs/DECISIONS.md ("paper preset") says it does.

#include <gtest/gtest.h>

#include <cstdio>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/scene/scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

struct Expected {
  double paper_ratio;     // the paper's leaves / triangles
  double measured_ratio;  // ours, all leaves (empty ones included), as documented
};

void expect_paper_granularity(const std::filesystem::path& path, const Expected& expected) {
  Diagnostics diag;
  const Scene scene = snapshot(load_scene(path.string(), {}, diag), 0);
  const KdTree tree = KdTree::build(scene.triangle_vertices(), kdtree_preset("paper"));
  const KdTreeStats& s = tree.stats();
  const double ratio = double(s.leaves) / double(s.triangles);
  std::printf("%s: %zu triangles, %zu leaves (%zu empty): %.3f leaves per triangle (paper %.3f)\n",
              path.filename().string().c_str(), s.triangles, s.leaves, s.empty_leaves, ratio, expected.paper_ratio);
  // The requirement: within 15% of the paper's ratio.
  EXPECT_NEAR(ratio, expected.paper_ratio, 0.15 * expected.paper_ratio);
  // And where we documented it (a change to the preset or the builder shows up here).
  EXPECT_NEAR(ratio, expected.measured_ratio, 0.005);
}

// Paper: 3,617 leaves for 10,125 triangles.
TEST(KdTreePaperPreset, BunnyLeafRatio) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  expect_paper_granularity(path, {3617.0 / 10125, 0.361});
}

// Paper: 30,660 leaves for 102,142 triangles.
TEST(KdTreePaperPreset, KitchenLeafRatio) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen_paper.aff");
  expect_paper_granularity(path, {30660.0 / 102142, 0.298});
}

// Paper: 34,509 leaves for 71,581 triangles.
TEST(KdTreePaperPreset, RobotsLeafRatio) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  expect_paper_granularity(path, {34509.0 / 71581, 0.459});
}

}  // namespace
}  // namespace lvbrt
