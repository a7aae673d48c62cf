// Render-time LVB culling, judged on the renderer's own shadow rays: every culled test is
// recorded and decided again in exact arithmetic (support/exact_ray.h). No culled ray may be
// blocked by another leaf's triangle (the bits), exact mode must answer as exact arithmetic
// does and give the image of --lvb off, and paper mode's wrong culls must be exactly its
// culled rays that are blocked. Each mode and each kind of bounds culls something here, and a
// blocker inside the hit's own leaf makes paper mode err on purpose.

#include <gtest/gtest.h>

#include <array>

#include <algorithm>
#include <mutex>
#include <random>
#include <tuple>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/render/light_test_map.h"
#include "lvbrt/render/renderer.h"
#include "support/exact_ray.h"
#include "support/random_scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kRandomScenes = 200;
#else
constexpr int kRandomScenes = 25;
#endif

/// One culled shadow test as the renderer proposed it.
struct CulledTest {
  Ray ray;
  std::uint32_t leaf, light;
  ShadowDecision answer;
};

/// Passes every decision to the LVB policy and keeps the culled ones (decide() runs on all
/// threads at once; a mutex guards the list, which is fine for tests).
class RecordingPolicy {
 public:
  explicit RecordingPolicy(const LvbShadowPolicy& inner) : inner_(inner) {}
  ShadowDecision decide(const ShadowQuery& q, Ray& ray) const {
    const ShadowDecision d = inner_.decide(q, ray);
    if (d != ShadowDecision::kTrace) {
      const std::lock_guard lock(mutex_);
      culled_.push_back({ray, q.leaf, q.light, d});
    }
    return d;
  }
  const std::vector<CulledTest>& culled() const { return culled_; }

 private:
  const LvbShadowPolicy& inner_;
  mutable std::mutex mutex_;
  mutable std::vector<CulledTest> culled_;
};

struct Outcome {
  std::uint64_t culled = 0, wrong = 0;  ///< the policy's own counts (--lvb-verify)
  std::uint64_t blocked = 0;            ///< culled rays blocked in exact arithmetic
  std::uint64_t other_leaf = 0;         ///< of those, by another leaf's triangle: wrong bits
  std::uint64_t answered_wrongly = 0;   ///< answers that differ from exact arithmetic's
  bool identical = false;               ///< the image equals the --lvb off render's
};

/// Renders with and without culling; judges every culled ray exactly, or with `judged` > 0
/// that many of them spread evenly over the culled tests in a fixed order (the shared scenes'
/// tens of thousands would take seconds each against 10^5 triangles).
Outcome render_both_ways(const Scene& scene, LvbMode mode, LvbBounds bounds, const KdTreeConfig& config, int max_depth,
                         std::size_t judged = 0) {
  const KdTree tree = KdTree::build(scene.triangle_vertices(), config);
  const std::vector<Vec3d> lights = scene.light_positions();
  const LvbResult bits = compute_lvb(tree, lights, {bounds, LvbMethod::kHierarchical});
  RenderOptions options;
  options.max_depth = max_depth;
  const RenderResult off = render(scene, tree, options);
  const LvbShadowPolicy policy(tree, bits.table, mode, /*verify=*/true);
  const RecordingPolicy recording(policy);
  const RenderResult on = render_whitted(scene, KdTreeEngine(tree), options, recording);
  Outcome o;
  for (const LvbLightCounts& c : policy.counts()) {
    o.culled += c.culled;
    o.wrong += c.wrong;
  }
  EXPECT_EQ(recording.culled().size(), o.culled);
  std::vector<CulledTest> tests = recording.culled();
  if (judged > 0 && tests.size() > judged) {
    // The threads' order varies from run to run: sort first, then take every n-th.
    const auto key = [](const CulledTest& c) {
      return std::tuple(c.light, c.leaf, c.ray.org.x, c.ray.org.y, c.ray.org.z, c.ray.dir.x, c.ray.dir.y, c.ray.dir.z);
    };
    std::sort(tests.begin(), tests.end(), [&](const CulledTest& a, const CulledTest& b) { return key(a) < key(b); });
    std::vector<CulledTest> sample;
    for (std::size_t i = 0; i < judged; ++i) sample.push_back(tests[i * tests.size() / judged]);
    tests = std::move(sample);
  }
  for (const CulledTest& c : tests) {
    const std::vector<testing::ExactHit> hits = testing::exact_all_hits(c.ray, tree.triangles());
    const auto own = tree.leaf_triangles(c.leaf);
    bool other = false;
    for (const testing::ExactHit& h : hits) other = other || std::find(own.begin(), own.end(), h.triangle) == own.end();
    o.blocked += !hits.empty();
    o.other_leaf += other;
    o.answered_wrongly += (c.answer == ShadowDecision::kOccluded) != !hits.empty();
  }
  o.identical = off.image.pixels == on.image.pixels;
  return o;
}

// The culling modes and what each promises: an exact mode answers every culled test as
// exact arithmetic does (and so renders the unculled image); paper mode answers "lit", so its
// wrong culls are its blocked culled rays. The per-triangle visibility classes (a later issue)
// join this list as exact modes, and every test below then covers them.
struct ModeUnderTest {
  LvbMode mode;
  bool exact;
};
constexpr ModeUnderTest kModes[] = {{LvbMode::kPaper, false}, {LvbMode::kExact, true}};

void expect_promise_kept(const ModeUnderTest& m, const Outcome& o, const std::string& where) {
  EXPECT_EQ(o.other_leaf, 0u) << where << ": a culled ray is blocked by another leaf's triangle";
  if (m.exact) {
    EXPECT_EQ(o.answered_wrongly, 0u) << where;
    EXPECT_EQ(o.wrong, 0u) << where;
    EXPECT_TRUE(o.identical) << where;
  } else {
    EXPECT_EQ(o.answered_wrongly, o.blocked) << where;
    EXPECT_EQ(o.wrong, o.blocked) << where;
    EXPECT_EQ(o.identical, o.wrong == 0) << where;
  }
}

// Random soups with both presets, both bounds and two bounces: every mode keeps its promise,
// and culls something with each kind of bounds (or its checks would check nothing).
TEST(LvbRender, EveryModeKeepsItsPromiseOnRandomScenes) {
  for (const ModeUnderTest& m : kModes) {
    SCOPED_TRACE(to_string(m.mode));
    std::mt19937_64 rng(17);
    std::uint64_t culled[2] = {0, 0}, blocked = 0, wrong = 0;
    const int scenes = kRandomScenes;
    for (int i = 0; i < scenes; ++i) {
      const Scene scene = testing::random_scene(rng);
      for (LvbBounds bounds : {LvbBounds::kCell, LvbBounds::kTight}) {
        const Outcome o = render_both_ways(scene, m.mode, bounds, kdtree_preset(i % 3 ? "default" : "paper"), 2);
        expect_promise_kept(m, o, "scene " + std::to_string(i) + ", " + to_string(bounds));
        if (::testing::Test::HasFailure()) return;
        culled[bounds == LvbBounds::kTight] += o.culled;
        blocked += o.blocked;
        wrong += o.wrong;
      }
    }
    std::printf("%s mode: culled %llu (cell) and %llu (tight) over %d scenes, %llu blocked in their own leaf, %llu wrong\n",
                to_string(m.mode), static_cast<unsigned long long>(culled[0]),
                static_cast<unsigned long long>(culled[1]), scenes, static_cast<unsigned long long>(blocked),
                static_cast<unsigned long long>(wrong));
    EXPECT_GT(culled[0], 0u) << "cell bounds should cull some shadow tests";
    EXPECT_GT(culled[1], std::uint64_t(scenes / 4)) << "tight bounds should cull some shadow tests";
  }
}

// One leaf holds everything: a floor and a small occluder above it. No other leaf exists, so
// every bit is 0 and every test is culled; paper mode calls the occluder's shadow lit (its
// wrong culls are those pixels), exact mode tests the leaf's own triangles and is exact.
Scene floor_under_occluder() {
  Scene s;
  s.source = "occluder";
  const auto quad = [&](Vec3f a, Vec3f b, Vec3f c, Vec3f d) {
    const auto base = static_cast<std::uint32_t>(s.positions.size());
    s.positions.insert(s.positions.end(), {a, b, c, d});
    Triangle t0, t1;
    t0.v = {base, base + 1, base + 2};
    t1.v = {base, base + 2, base + 3};
    s.triangles.push_back(t0);
    s.triangles.push_back(t1);
  };
  quad({-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4});
  quad({-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1});
  s.materials = {Material{}};
  s.meshes = {MeshInfo{0, kNoIndex, 0, 4, FileLoc{"occluder", 0}}};
  // Low to one side, so most of the shadow falls beside the occluder, in view.
  s.lights.push_back({Vec3d{4, 3, 0}, Rgb{1, 1, 1}, ""});
  s.camera = {{0, 10, 0}, {0, 0, 0}, {0, 0, -1}, 38, 1e-3, 48, 48};  // sees 7 x 7 of the floor
  s.ambient = Rgb{0.1f, 0.1f, 0.1f};
  return s;
}

TEST(LvbRender, ABlockerInsideTheSameLeafMakesOnlyPaperModeErr) {
  const Scene scene = floor_under_occluder();
  KdTreeConfig one_leaf;
  one_leaf.leaf_triangles = 100;  // never split
  ASSERT_EQ(KdTree::build(scene.triangle_vertices(), one_leaf).leaves().size(), 1u);
  for (LvbBounds bounds : {LvbBounds::kCell, LvbBounds::kTight}) {
    for (const ModeUnderTest& m : kModes) {
      const std::string where = std::string(to_string(m.mode)) + ", " + to_string(bounds);
      const Outcome o = render_both_ways(scene, m.mode, bounds, one_leaf, 0);
      expect_promise_kept(m, o, where);
      // Every test at a hit facing the light is culled: the floor's and the occluder's top.
      EXPECT_EQ(o.culled, 48u * 48u) << where;
      // The occluder's shadow on the floor: about 300 pixels, each a wrong cull in paper mode.
      EXPECT_GT(o.blocked, 200u) << where;
      if (!m.exact) {
        EXPECT_FALSE(o.identical) << where;
      }
    }
  }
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
  Image8 rendered{5, 1, std::vector<std::uint8_t>(15, 100)};
  LightTestTally away, traced, lit, shadowed, wrong;
  away.facing_away = 1;
  traced.traced_lit = 1;
  lit.culled_lit = 1;
  shadowed.culled_blocked = 1;
  wrong.culled_wrong = 1;
  const std::vector<LightTestTally> map{away, traced, lit, shadowed, wrong};
  const Image8 out = light_test_map_image(rendered, map);
  // Grey, dimmed (0.6 x 100), then 0.3 of it under a 0.7 tint: amber, green, blue, red.
  const auto pixel = [&](int i) { return std::array<int, 3>{out.rgb[3 * i], out.rgb[3 * i + 1], out.rgb[3 * i + 2]}; };
  EXPECT_EQ(pixel(0), (std::array<int, 3>{60, 60, 60}));
  EXPECT_EQ(pixel(1), (std::array<int, 3>{197, 130, 18}));
  EXPECT_EQ(pixel(2), (std::array<int, 3>{18, 197, 18}));
  EXPECT_EQ(pixel(3), (std::array<int, 3>{46, 81, 197}));
  EXPECT_EQ(pixel(4), (std::array<int, 3>{197, 18, 18}));
  EXPECT_THROW(light_test_map_image(rendered, std::span(map).first(2)), std::invalid_argument);
}

// Exact mode on the shared scenes with tight bounds, at reduced resolution: 1000 culled rays
// per scene (100 unoptimized) judged exactly, all of them against the full trace
// (--lvb-verify). Cell bounds cull no test on these scenes (docs/lvb.md, Findings), so a run
// with them would check nothing; the random scenes above cover them.
void shared_scene(const std::string& spec) {
  Diagnostics diag;
  Scene scene = snapshot(load_scene(spec, {}, diag), 0);
#ifdef NDEBUG
  scene.camera.width = 192, scene.camera.height = 108;
#else
  scene.camera.width = 48, scene.camera.height = 27;
#endif
#ifdef NDEBUG
  const std::size_t judged = 1000;
#else
  const std::size_t judged = 100;
#endif
  const Outcome o = render_both_ways(scene, LvbMode::kExact, LvbBounds::kTight, kdtree_preset("default"), 1, judged);
  EXPECT_EQ(o.other_leaf, 0u) << spec;
  EXPECT_EQ(o.answered_wrongly, 0u) << spec;
  EXPECT_EQ(o.wrong, 0u) << spec;
  EXPECT_TRUE(o.identical) << spec;
  EXPECT_GT(o.culled, 0u) << spec << ": nothing culled, so nothing checked";
  std::printf("%s tight: %llu shadow tests culled, exact\n", spec.c_str(), static_cast<unsigned long long>(o.culled));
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
TEST(LvbRender, BuiltinCity) { shared_scene("builtin:city"); }

}  // namespace
}  // namespace lvbrt
