// Render-time LVB culling: exact mode never culls wrongly and gives the image of --lvb off,
// on random scenes and on the shared scenes at reduced resolution.

#include <gtest/gtest.h>

#include <random>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/render/light_test_map.h"
#include "lvbrt/render/renderer.h"
#include "support/random_scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kRandomScenes = 200;
#else
constexpr int kRandomScenes = 25;
#endif

struct Outcome {
  std::uint64_t culled = 0, wrong = 0;
  bool identical = false;
};

Outcome render_both_ways(const Scene& scene, LvbMode mode, LvbBounds bounds, const KdTreeConfig& config, int max_depth) {
  const KdTree tree = KdTree::build(scene.triangle_vertices(), config);
  const std::vector<Vec3d> lights = scene.light_positions();
  const LvbResult bits = compute_lvb(tree, lights, {bounds, LvbMethod::kHierarchical});
  RenderOptions options;
  options.max_depth = max_depth;
  const RenderResult off = render(scene, tree, options);
  const LvbShadowPolicy policy(tree, bits.table, mode, /*verify=*/true);
  const RenderResult on = render(scene, tree, options, policy);
  Outcome o;
  for (const LvbLightCounts& c : policy.counts()) {
    o.culled += c.culled;
    o.wrong += c.wrong;
  }
  o.identical = off.image.pixels == on.image.pixels;
  return o;
}

TEST(LvbRender, ExactModeIsExactOnRandomScenes) {
  std::mt19937_64 rng(17);
  std::uint64_t culled = 0;
  for (int i = 0; i < kRandomScenes; ++i) {
    const Scene scene = testing::random_scene(rng);
    const LvbBounds bounds = i % 2 ? LvbBounds::kTight : LvbBounds::kCell;
    const Outcome o = render_both_ways(scene, LvbMode::kExact, bounds, kdtree_preset(i % 3 ? "default" : "paper"), 2);
    ASSERT_EQ(o.wrong, 0u) << "scene " << i;
    ASSERT_TRUE(o.identical) << "scene " << i;
    culled += o.culled;
  }
  EXPECT_GT(culled, std::uint64_t(kRandomScenes / 4)) << "the random scenes should cull some shadow tests";
}

TEST(LvbRender, PaperModeCullsTheSameTestsAndCountsItsErrors) {
  std::mt19937_64 rng(23);
  std::uint64_t wrong = 0;
  for (int i = 0; i < kRandomScenes / 4; ++i) {
    const Scene scene = testing::random_scene(rng);
    const Outcome exact = render_both_ways(scene, LvbMode::kExact, LvbBounds::kTight, {}, 0);
    const Outcome paper = render_both_ways(scene, LvbMode::kPaper, LvbBounds::kTight, {}, 0);
    EXPECT_EQ(paper.culled, exact.culled);
    EXPECT_LE(paper.wrong, paper.culled);
    // Without errors the paper's answer is the exact one.
    if (paper.wrong == 0) {
      EXPECT_TRUE(paper.identical) << "scene " << i;
    }
    wrong += paper.wrong;
  }
  std::printf("paper mode: %llu wrong culls over %d random scenes\n", static_cast<unsigned long long>(wrong),
              kRandomScenes / 4);
}

// The light-test map tallies exactly what the counters count for that light at primary hits,
// and its wrong culls are those found by --lvb-verify; turning it on changes no pixel.
TEST(LvbRender, LightTestMapMatchesTheCounters) {
  std::mt19937_64 rng(31);
  std::uint64_t culled = 0;
  for (int i = 0; i < kRandomScenes / 4; ++i) {
    const Scene scene = testing::random_scene(rng);
    const KdTree tree = KdTree::build(scene.triangle_vertices());
    const LvbResult bits = compute_lvb(tree, scene.light_positions(), {LvbBounds::kTight, LvbMethod::kHierarchical});
    for (LvbMode mode : {LvbMode::kPaper, LvbMode::kExact}) {
      RenderOptions options;
      options.max_depth = 0;  // every test is at a primary hit
      const LvbShadowPolicy plain_policy(tree, bits.table, mode, true);
      const RenderResult plain = render(scene, tree, options, plain_policy);
      options.light_map = static_cast<int>(i % scene.lights.size());
      const LvbShadowPolicy policy(tree, bits.table, mode, true);
      const RenderResult mapped = render(scene, tree, options, policy);
      ASSERT_EQ(mapped.image.pixels, plain.image.pixels) << "scene " << i;
      ASSERT_EQ(mapped.light_map.size(), plain.image.pixels.size());
      LightTestTally sum;
      for (const LightTestTally& t : mapped.light_map) sum += t;
      const LightStats& ls = mapped.stats.lights[options.light_map];
      const LvbLightCounts c = policy.counts()[options.light_map];
      EXPECT_EQ(sum.facing_away, ls.facing_away);
      EXPECT_EQ(sum.traced(), ls.traced);
      EXPECT_EQ(sum.traced_blocked, ls.occluded);
      EXPECT_EQ(sum.culled(), c.culled);
      EXPECT_EQ(sum.culled_wrong, c.wrong);
      EXPECT_EQ(sum.culled_blocked + (mode == LvbMode::kPaper ? 0u : sum.culled_wrong), ls.decided_occluded);
      if (mode == LvbMode::kExact) {
        EXPECT_EQ(sum.culled_wrong, 0u);
      }
      const LightTestTotals totals = light_test_totals(mapped.light_map);
      EXPECT_EQ(totals.tests, ls.tests);
      culled += totals.culled;
    }
  }
  EXPECT_GT(culled, 0u) << "the random scenes should cull some primary-hit tests";
}

TEST(LvbRender, LightTestMapImageTints) {
  Image8 rendered{3, 1, {100, 100, 100, 100, 100, 100, 100, 100, 100}};
  LightTestTally traced, right, wrong;
  traced.traced_lit = 1;
  right.culled_lit = 1;
  wrong.culled_wrong = 1;
  const std::vector<LightTestTally> map{traced, right, wrong};
  const Image8 out = light_test_map_image(rendered, map);
  EXPECT_EQ(out.rgb[0], 60);  // grey, dimmed: 0.6 x 100
  EXPECT_EQ(out.rgb[1], 60);
  EXPECT_EQ(out.rgb[2], 60);
  EXPECT_GT(out.rgb[4], 150);  // green
  EXPECT_LT(out.rgb[3], 30);
  EXPECT_GT(out.rgb[6], 150);  // red
  EXPECT_LT(out.rgb[7], 30);
  EXPECT_THROW(light_test_map_image(rendered, std::span(map).first(2)), std::invalid_argument);
}

void shared_scene(const std::string& spec) {
  Diagnostics diag;
  Scene scene = snapshot(load_scene(spec, {}, diag), 0);
#ifdef NDEBUG
  scene.camera.width = 192, scene.camera.height = 108;
#else
  scene.camera.width = 48, scene.camera.height = 27;
#endif
  for (LvbBounds b : {LvbBounds::kCell, LvbBounds::kTight}) {
    const Outcome o = render_both_ways(scene, LvbMode::kExact, b, kdtree_preset("paper"), 1);
    EXPECT_EQ(o.wrong, 0u) << spec << " " << to_string(b);
    EXPECT_TRUE(o.identical) << spec << " " << to_string(b);
    std::printf("%s %s: %llu shadow tests culled, exact\n", spec.c_str(), to_string(b),
                static_cast<unsigned long long>(o.culled));
  }
}

TEST(LvbRender, SharedScenesKitchen) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  shared_scene(path.string());
}
TEST(LvbRender, SharedScenesRobotsPaper) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  shared_scene(path.string());
}
TEST(LvbRender, SharedScenesBunnyAff) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  shared_scene(path.string());
}
TEST(LvbRender, Builtins) {
  shared_scene("builtin:city");
  shared_scene("builtin:cornell");
}

}  // namespace
}  // namespace lvbrt
