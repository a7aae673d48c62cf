// The image and every counter are bit-identical for any thread count (and tile order).

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

#include "render_support.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kWidth = 192, kHeight = 108;
#else
constexpr int kWidth = 64, kHeight = 36;
#endif

RenderResult render_on(int threads, const testing::PreparedScene& p, bool embree, const RenderOptions& o) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  return embree ? render(p.scene, *p.embree, o) : render(p.scene, p.kdtree, o);
}

void expect_same(const RenderResult& a, const RenderResult& b) {
  ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
  EXPECT_EQ(std::memcmp(a.image.pixels.data(), b.image.pixels.data(), a.image.pixels.size() * sizeof(Rgb)), 0);
  EXPECT_EQ(a.stats.primary_rays, b.stats.primary_rays);
  EXPECT_EQ(a.stats.reflection_rays, b.stats.reflection_rays);
  EXPECT_EQ(a.stats.refraction_rays, b.stats.refraction_rays);
  EXPECT_EQ(a.stats.hits(), b.stats.hits());
  ASSERT_EQ(a.stats.lights.size(), b.stats.lights.size());
  for (std::size_t i = 0; i < a.stats.lights.size(); ++i) {
    EXPECT_EQ(a.stats.lights[i].traced, b.stats.lights[i].traced);
    EXPECT_EQ(a.stats.lights[i].occluded, b.stats.lights[i].occluded);
    EXPECT_EQ(a.stats.lights[i].facing_away, b.stats.lights[i].facing_away);
  }
}

void check(const std::string& spec, int spp) {
  const testing::PreparedScene& p = testing::prepared_scene(spec, kWidth, kHeight);
  RenderOptions o;
  o.spp = spp;
  o.tile_size = 8;  // many tiles: more interleavings between the threads
  for (const bool embree : {false, true}) {
    const RenderResult one = render_on(1, p, embree, o);
    EXPECT_EQ(one.stats.threads, 1);
    for (const int threads : {2, 3}) {
      SCOPED_TRACE(spec + (embree ? " embree " : " kdtree ") + std::to_string(threads) + " threads");
      expect_same(one, render_on(threads, p, embree, o));
    }
  }
}

// city's kd-tree build dominates in unoptimized builds; cornell and kitchen cover it there.
#ifdef NDEBUG
TEST(Determinism, CityAcrossThreadCounts) { check("builtin:city", 1); }
#endif
TEST(Determinism, CornellSupersampledAcrossThreadCounts) { check("builtin:cornell", 4); }

TEST(Determinism, KitchenAcrossThreadCounts) {
  LVBRT_REQUIRE_SCENE(kitchen, "bart/kitchen/kitchen.aff");
  check(kitchen.string(), 1);
}

}  // namespace
}  // namespace lvbrt
