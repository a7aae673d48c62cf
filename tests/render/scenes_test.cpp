// Every builtin and shared scene renders without NaN or Inf pixels with both engines, and the
// two engines give the same image up to grazing differences.

#include <gtest/gtest.h>

#include "render_support.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kWidth = 320, kHeight = 180;
#else
constexpr int kWidth = 96, kHeight = 54;
#endif

struct Pair {
  RenderResult kd, embree;
  double psnr_db;
  std::size_t differing;  // pixels with a channel differing by more than one code
};

Pair render_both(const std::string& spec) {
  const testing::PreparedScene& p = testing::prepared_scene(spec, kWidth, kHeight);
  RenderOptions o;
  Pair r{render(p.scene, p.kdtree, o), render(p.scene, *p.embree, o), 0, 0};
  const Image8 a = to_srgb8(r.kd.image), b = to_srgb8(r.embree.image);
  r.psnr_db = psnr(a, b);
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    int m = 0;
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])));
    r.differing += m > 1;
  }
  std::printf("  %s: kdtree vs embree PSNR %.1f dB, %zu of %d pixels differ\n", spec.c_str(), r.psnr_db, r.differing,
              kWidth * kHeight);
  EXPECT_EQ(testing::non_finite_pixels(r.kd.image), 0u) << spec;
  EXPECT_EQ(testing::non_finite_pixels(r.embree.image), 0u) << spec;
  EXPECT_GT(r.kd.stats.primary_hits, 0u);
  EXPECT_EQ(r.kd.stats.primary_rays, r.embree.stats.primary_rays);
  return r;
}

void shared_scene(const std::string& spec) {
  const Pair r = render_both(spec);
  EXPECT_GE(r.psnr_db, 50.0) << spec;
}

TEST(Scenes, City) { EXPECT_GE(render_both("builtin:city").psnr_db, 50.0); }

// The Cornell box is axis-aligned on integer coordinates and seen head-on, so pixel rays run
// exactly along its concave edges, where the engines choose different (equally correct)
// triangles of different colour: bounded by the number of such pixels instead of PSNR.
TEST(Scenes, Cornell) {
  const Pair r = render_both("builtin:cornell");
  EXPECT_LE(r.differing, static_cast<std::size_t>(kWidth * kHeight / 200));
}

TEST(Scenes, Kitchen) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  shared_scene(path.string());
}

TEST(Scenes, RobotsPaper) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  shared_scene(path.string());
}

TEST(Scenes, Bunny) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  shared_scene(path.string());
}

}  // namespace
}  // namespace lvbrt
