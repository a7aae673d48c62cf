// The shadow cache (render/shadow_cache.h): a cached occluder only answers a ray it blocks, so
// on random scenes, alone and after the classes, on both engines, every cache hit agrees with
// the full ray and the image is bit-identical to culling off; hits happen where occluders
// repeat; a cached triangle just beyond either end of a ray is not reported; and images and
// counters do not depend on the thread count.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <random>

#include "lvbrt/render/renderer.h"
#include "lvbrt/render/shadow_cache.h"
#include "lvbrt/visibility/triangle_classes.h"
#include "support/random_scene.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kRandomScenes = 500;
#else
constexpr int kRandomScenes = 20;
#endif

struct CacheOutcome {
  std::uint64_t probed = 0, hits = 0, wrong = 0, class_wrong = 0;
  bool identical = false;
  RenderResult on;
};

// Renders with the cache (after the classes when `with_classes`), verified by the kd-tree,
// and without culling on the same engine.
CacheOutcome render_with_cache(const Scene& scene, int grid, bool with_classes, bool embree, int max_depth = 1) {
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  const KdTree tree = KdTree::build(triangles);
  ClassOptions class_options;
  class_options.max_depth = 1;
  const ClassResult classes = with_classes ? compute_triangle_classes(tree, scene.light_positions_float(), class_options) : ClassResult{};
  const ClassShadowPolicy class_policy(classes.table, &tree);
  ShadowCacheOptions options;
  options.grid = grid;
  const ShadowCachePolicy policy(triangles, scene.lights.size(), options, with_classes ? &class_policy : nullptr, &tree);
  RenderOptions render_options;
  render_options.max_depth = max_depth;
  RenderResult off;
  CacheOutcome o;
  if (embree) {
    const EmbreeScene e(triangles);
    off = render(scene, e, render_options);
    o.on = render(scene, e, render_options, policy);
  } else {
    off = render(scene, tree, render_options);
    o.on = render(scene, tree, render_options, policy);
  }
  for (const CacheLightCounts& c : policy.counts()) o.probed += c.probed, o.hits += c.hits, o.wrong += c.wrong;
  if (with_classes)
    for (const ClassLightCounts& c : class_policy.counts()) o.class_wrong += c.wrong_lit + c.wrong_shadowed;
  o.identical = off.image.pixels == o.on.image.pixels;
  // The renderer's counters: cache hits are neither traced nor decided by the classes.
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const LightStats& a = off.stats.lights[l];
    const LightStats& b = o.on.stats.lights[l];
    EXPECT_EQ(b.tests, b.facing_away + b.decided_lit + b.decided_occluded + b.cache_hits + b.traced);
    if (!embree) {
      EXPECT_EQ(a.occluded, b.occluded + b.decided_occluded + b.cache_hits);
    }
  }
  return o;
}

TEST(ShadowCache, CellsCoverTheDirectionsOncePerFace) {
  for (const int grid : {0, 1, 4, 8}) {
    const ShadowCache cache(1, grid);
    EXPECT_EQ(cache.cells_per_light(), grid == 0 ? 1u : 6u * grid * grid);
    std::mt19937_64 rng(grid);
    std::normal_distribution<float> n;
    for (int i = 0; i < 10000; ++i) {
      const Vec3f d{n(rng), n(rng), n(rng)};
      const std::uint32_t c = cache.cell(d);
      ASSERT_LT(c, cache.cells_per_light());
      EXPECT_EQ(c, cache.cell(d * 7.5f)) << "a direction's length does not matter";
      if (grid > 0) {
        EXPECT_NE(c, cache.cell(-d)) << "opposite directions lie on opposite faces";
      }
    }
    // Face edges and corners and degenerate directions stay inside the grid.
    for (const Vec3f d : {Vec3f{1, 1, 1}, Vec3f{-1, 1, -1}, Vec3f{0, 0, 0}, Vec3f{0, -1, 0}, Vec3f{1, -1, 0},
                          Vec3f{std::nanf(""), 1, 0}, Vec3f{1e-30f, 1e-30f, 1e-30f}})
      EXPECT_LT(cache.cell(d), cache.cells_per_light());
  }
  EXPECT_THROW(ShadowCache(1, -1), std::invalid_argument);
  EXPECT_THROW(ShadowCache(1, kMaxShadowCacheGrid + 1), std::invalid_argument);
}

// Random scenes, kd-tree and Embree, the cache alone (grid 8, and the last occluder only) and
// after the classes: no cache hit the full ray contradicts, the image unchanged.
TEST(ShadowCache, RandomScenesAnswerAsTheFullRays) {
  std::mt19937_64 rng(2020);
  std::uint64_t probed = 0, hits = 0;
  for (int i = 0; i < kRandomScenes; ++i) {
    const Scene scene = testing::random_scene(rng);
    const int grid = i % 3 == 0 ? 0 : 8;
    const bool embree = i % 4 >= 2, with_classes = i % 2 == 1;
    SCOPED_TRACE("scene " + std::to_string(i) + (embree ? " embree" : " kdtree") + (with_classes ? " classes+cache" : " cache") +
                 " grid " + std::to_string(grid));
    const CacheOutcome o = render_with_cache(scene, grid, with_classes, embree, i % 3);
    ASSERT_EQ(o.wrong, 0u);
    ASSERT_EQ(o.class_wrong, 0u);
    ASSERT_TRUE(o.identical);
    probed += o.probed;
    hits += o.hits;
  }
  // Random soups at 40x30 have few repeated occluders (2% when written); the roof scene below
  // is where hits must be the rule.
  EXPECT_GT(hits, 0u) << hits << " of " << probed;
  std::printf("random scenes: %llu of %llu probed tests answered by the cache\n", (unsigned long long)hits,
              (unsigned long long)probed);
}

// A floor of many small triangles under one big roof, the light above the roof: every floor
// ray is blocked by the same triangle, so most tests after the first few of a tile hit.
Scene roof_scene() {
  std::mt19937_64 rng(1);
  Scene s = testing::random_scene(rng);  // for its material, ambient and lens; new geometry, light and view
  s.positions.clear();
  s.triangles.clear();
  const auto add = [&](Vec3f a, Vec3f b, Vec3f c) {
    Triangle t;
    for (int k = 0; k < 3; ++k) t.v[k] = static_cast<std::uint32_t>(s.positions.size() + k);
    s.positions.insert(s.positions.end(), {a, b, c});
    s.triangles.push_back(t);
  };
  for (int x = -8; x < 8; ++x)
    for (int z = -8; z < 8; ++z) {
      const Vec3f p{x * 0.25f, 0, z * 0.25f};
      add(p, p + Vec3f{0.25f, 0, 0}, p + Vec3f{0, 0, 0.25f});
      add(p + Vec3f{0.25f, 0, 0}, p + Vec3f{0.25f, 0, 0.25f}, p + Vec3f{0, 0, 0.25f});
    }
  add({-6, 1, -6}, {6, 1, -6}, {0, 1, 8});  // the roof, above the whole floor
  s.meshes = {MeshInfo{0, kNoIndex, 0, static_cast<std::uint32_t>(s.triangles.size()), FileLoc{"roof", 0}}};
  s.lights = {{Vec3d{0.3, 3, 0.2}, Rgb{1, 1, 1}, ""}};
  s.camera.from = {0, 0.5, 2};  // under the roof, looking down at the floor
  s.camera.at = {0, 0, 0};
  s.camera.width = 64;
  s.camera.height = 48;
  return s;
}

TEST(ShadowCache, RepeatedOccludersHit) {
  const Scene scene = roof_scene();
  for (const bool embree : {false, true})
    for (const int grid : {0, 4}) {
      SCOPED_TRACE(std::string(embree ? "embree" : "kdtree") + " grid " + std::to_string(grid));
      const CacheOutcome o = render_with_cache(scene, grid, /*with_classes=*/false, embree, 0);
      EXPECT_EQ(o.wrong, 0u);
      EXPECT_TRUE(o.identical);
      ASSERT_GT(o.probed, 1000u);
      EXPECT_GT(o.hits, o.probed * 8 / 10) << o.hits << " of " << o.probed;  // 88% and more when written
      EXPECT_EQ(o.on.stats.lights[0].cache_hits, o.hits);
    }
}

// One triangle across the z axis at z = 1; rays along +z from the origin. After a ray blocked
// by it fills the cache, rays of the same direction whose segment stops just short of the
// triangle, or starts just past it, are not answered by the cache; one ending exactly on it is.
TEST(ShadowCache, CachedTriangleBeyondTheSegmentIsNotReported) {
  for (const float scale : {1.0f, 1e-3f, 1e3f}) {
    const std::vector<TriangleVertices> triangles = {
        {Vec3f{-1, -1, 1} * scale, Vec3f{2, -1, 1} * scale, Vec3f{-1, 2, 1} * scale},
        {Vec3f{5, 5, 3} * scale, Vec3f{6, 5, 3} * scale, Vec3f{5, 6, 3} * scale}};  // elsewhere
    const KdTree tree = KdTree::build(triangles);
    const EmbreeScene embree(triangles);
    const auto ray = [&](float tmin, float tmax) {
      Ray r;
      r.org = Vec3f{0.1f, 0.2f, 0} * scale;
      r.dir = Vec3f{0, 0, 1} * scale;
      r.tmin = tmin;
      r.tmax = tmax;
      return r;
    };
    const std::vector<Ray> rays = {ray(0.5f, 2.0f),                          // blocked: fills the cache
                                   ray(0.5f, std::nextafter(1.0f, 0.0f)),    // ends just before the triangle
                                   ray(std::nextafter(1.0f, 2.0f), 2.0f),    // starts just past it
                                   ray(0.25f, 1.0f),                         // ends on it: blocked
                                   ray(1.0f, 1.5f)};                         // starts on it: blocked
    const std::vector<std::uint32_t> lights(rays.size(), 0);
    const std::vector<std::uint8_t> expect = {kShadowBlocked, kShadowClear, kShadowClear, kShadowCached, kShadowCached};
    for (const int grid : {0, 8}) {
      ShadowCacheOptions options;
      options.grid = grid;
      options.batch = 1;  // each ray sees the occluders of the ones before it
      const ShadowCachePolicy policy(triangles, 1, options, nullptr, &tree);
      std::vector<std::uint8_t> answers(rays.size());
      policy.begin_tile();
      policy.trace(KdTreeEngine(tree), rays, lights, answers);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(answers[i], expect[i]) << "kdtree, ray " << i << ", scale " << scale << ", grid " << grid;
        EXPECT_EQ(answers[i] != kShadowClear, tree.occluded(rays[i])) << "ray " << i;
      }
      policy.begin_tile();
      policy.trace(EmbreeEngine(embree), rays, lights, answers);
      for (std::size_t i = 0; i < rays.size(); ++i)
        EXPECT_EQ(answers[i], expect[i]) << "embree, ray " << i << ", scale " << scale << ", grid " << grid;
      std::uint64_t wrong = 0;
      for (const CacheLightCounts& c : policy.counts()) wrong += c.wrong;
      EXPECT_EQ(wrong, 0u);
      // A new tile starts empty: the first ray is traced again.
      policy.begin_tile();
      policy.trace(KdTreeEngine(tree), std::span<const Ray>(rays).subspan(3, 1), std::span<const std::uint32_t>(lights).subspan(0, 1),
                   std::span<std::uint8_t>(answers).subspan(0, 1));
      EXPECT_EQ(answers[0], kShadowBlocked);
    }
  }
}

TEST(ShadowCache, EnginesNameTheTriangleThatBlocks) {
  std::mt19937_64 rng(7);
  const Scene scene = testing::random_scene(rng);
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  const KdTree tree = KdTree::build(triangles);
  const EmbreeScene embree(triangles);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  std::vector<Ray> rays(4000);
  for (Ray& r : rays) {
    r.org = {u(rng), u(rng), u(rng)};
    r.dir = Vec3f{u(rng), u(rng), u(rng)};
    r.tmin = 1e-3f;
    r.tmax = 3.0f;
  }
  std::vector<std::uint32_t> kd(rays.size()), em(rays.size());
  std::vector<std::uint8_t> blocked(rays.size());
  KdTreeEngine(tree).occluders(rays, kd);
  EmbreeEngine(embree).occluders(rays, em);
  tree.occluded_serial(rays, blocked);
  std::size_t found = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(kd[i] != kNoHit, blocked[i] != 0) << i;
    EXPECT_EQ(kd[i], tree.occluder(rays[i])) << "the packet lane names the single ray's triangle, ray " << i;
    if (kd[i] != kNoHit) {
      EXPECT_TRUE(blocks_segment(WatertightRay(rays[i]), rays[i], triangles[kd[i]])) << i;
    }
    EXPECT_EQ(em[i] != kNoHit, embree.occluded(rays[i])) << i;
    if (em[i] != kNoHit) {
      EXPECT_LT(em[i], triangles.size());
    }
    found += kd[i] != kNoHit;
  }
  EXPECT_GT(found, rays.size() / 40);
}

TEST(ShadowCache, ImagesAndCountersIndependentOfTheThreadCount) {
  std::mt19937_64 rng(99);
  Scene scene = testing::random_scene(rng);
  scene.camera.width = 96;
  scene.camera.height = 72;
  const std::vector<TriangleVertices> triangles = scene.triangle_vertices();
  const KdTree tree = KdTree::build(triangles);
  const EmbreeScene embree(triangles);
  RenderOptions options;
  options.tile_size = 8;
  const auto run = [&](int threads, bool on_embree) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const ShadowCachePolicy policy(triangles, scene.lights.size(), ShadowCacheOptions{});
    RenderResult r = on_embree ? render(scene, embree, options, policy) : render(scene, tree, options, policy);
    std::uint64_t hits = 0;
    for (const CacheLightCounts& c : policy.counts()) hits += c.hits;
    return std::pair(std::move(r), hits);
  };
  for (const bool on_embree : {false, true}) {
    const auto [one, one_hits] = run(1, on_embree);
    EXPECT_GT(one_hits, 0u);
    for (const int threads : {2, 3}) {
      const auto [many, many_hits] = run(threads, on_embree);
      EXPECT_EQ(one.image.pixels, many.image.pixels) << threads << " threads, embree " << on_embree;
      EXPECT_EQ(one_hits, many_hits) << threads << " threads, embree " << on_embree;
      for (std::size_t l = 0; l < scene.lights.size(); ++l) {
        EXPECT_EQ(one.stats.lights[l].cache_hits, many.stats.lights[l].cache_hits);
        EXPECT_EQ(one.stats.lights[l].traced, many.stats.lights[l].traced);
      }
    }
  }
}

}  // namespace
}  // namespace lvbrt
