// Every builtin and shared scene renders without NaN or Inf pixels with both engines; every ray
// of our render on which the engines disagree is judged in exact arithmetic and ours is never
// wrong; and the two engines give the same image up to rounding-level differences.

#include <gtest/gtest.h>

#include "checked_engine.h"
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

std::size_t differing_pixels(const Image8& a, const Image8& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    int m = 0;
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])));
    n += m > 1;
  }
  return n;
}

Pair render_both(const std::string& spec) {
  const testing::PreparedScene& p = testing::prepared_scene(spec, kWidth, kHeight);
  RenderOptions o;
  Pair r{render(p.scene, p.kdtree, o), render(p.scene, *p.embree, o), 0, 0};
  const Image8 a = to_srgb8(r.kd.image), b = to_srgb8(r.embree.image);
  r.psnr_db = psnr(a, b);
  r.differing = differing_pixels(a, b);
  std::printf("  %s: kdtree vs embree PSNR %.1f dB, %zu of %d pixels differ\n", spec.c_str(), r.psnr_db, r.differing,
              kWidth * kHeight);
  EXPECT_EQ(testing::non_finite_pixels(r.kd.image), 0u) << spec;
  EXPECT_EQ(testing::non_finite_pixels(r.embree.image), 0u) << spec;
  EXPECT_GT(r.kd.stats.primary_hits, 0u);
  EXPECT_EQ(r.kd.stats.primary_rays, r.embree.stats.primary_rays);
  return r;
}

// Renders with the checked engine (checked_engine.h): our render, every disagreement with
// Embree judged exactly. Returns the tally; ours must never be wrong, and its image must be the
// plain kd-tree render's (the checked engine traces one ray at a time, the renderer in packets).
void expect_exact_render(const std::string& spec, int max_depth) {
  const testing::PreparedScene& p = testing::prepared_scene(spec, kWidth, kHeight);
  RenderOptions o;
  o.max_depth = max_depth;
  testing::CheckedTally tally;
  const testing::CheckedEngine ours(p.kdtree, *p.embree, testing::CheckedAnswer::kOurs, tally);
  const RenderResult checked = render_whitted(p.scene, ours, o);
  const RenderResult plain = render(p.scene, p.kdtree, o);
  EXPECT_EQ(checked.image.pixels, plain.image.pixels) << spec;
  std::printf("  %s, depth %d: %llu rays, %llu disagreements; kd-tree %llu exact, %llu beside an edge, %llu wrong; "
              "Embree %llu exact, %llu beside an edge, %llu wrong\n",
              spec.c_str(), max_depth, static_cast<unsigned long long>(tally.rays.load()),
              static_cast<unsigned long long>(tally.disagreements.load()),
              static_cast<unsigned long long>(tally.kd_exact.load()),
              static_cast<unsigned long long>(tally.kd_beside_edge.load()),
              static_cast<unsigned long long>(tally.kd_wrong.load()),
              static_cast<unsigned long long>(tally.embree_exact.load()),
              static_cast<unsigned long long>(tally.embree_beside_edge.load()),
              static_cast<unsigned long long>(tally.embree_wrong.load()));
  EXPECT_EQ(tally.kd_wrong.load(), 0u) << spec;
  for (const std::string& e : tally.kd_wrong_examples) ADD_FAILURE() << spec << ": " << e;
}

void shared_scene(const std::string& spec) {
  const Pair r = render_both(spec);
  EXPECT_GE(r.psnr_db, 50.0) << spec;
  expect_exact_render(spec, RenderOptions{}.max_depth);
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

// Robots' streets hold overlapping coplanar triangles of different colours and surfaces a few
// micrometres apart at 30 m (below float resolution there), and its mirrors show
// high-frequency textures, so the engines' images differ beyond 50 dB (46.9 dB at 320x180,
// depth 5, before our near ties were ordered exactly; 48.0 dB now). Where the engines disagree
// on such a ray, exact arithmetic finds ours right every time, and Embree either wrong or
// choosing another of exactly tied triangles (ours takes the lowest index). After a mirror,
// float-level differences in hit points (~1e-6) reach other texels. So the bar here is
// exactness per ray at every depth, and, without mirrors, that the Embree image with its wrong
// and tie-breaking answers replaced equals ours to the same 50 dB as elsewhere.
TEST(Scenes, RobotsPaper) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  const std::string spec = path.string();
  const Pair r = render_both(spec);
  expect_exact_render(spec, RenderOptions{}.max_depth);
  const testing::PreparedScene& p = testing::prepared_scene(spec, kWidth, kHeight);
  RenderOptions o;
  o.max_depth = 0;
  testing::CheckedTally tally;
  const testing::CheckedEngine corrected(p.kdtree, *p.embree, testing::CheckedAnswer::kEmbreeCorrected, tally);
  const Image8 a = to_srgb8(render(p.scene, p.kdtree, o).image);
  const Image8 b = to_srgb8(render(p.scene, *p.embree, o).image);
  const Image8 c = to_srgb8(render_whitted(p.scene, corrected, o).image);
  std::printf("  depth 0: kd-tree vs Embree %.1f dB (%zu pixels differ); Embree wrong on %llu rays, another of tied "
              "triangles on %llu; kd-tree vs Embree with those replaced %.1f dB (%zu pixels differ); depth 5: %.1f dB\n",
              psnr(a, b), differing_pixels(a, b), static_cast<unsigned long long>(tally.embree_wrong.load()),
              static_cast<unsigned long long>(tally.ties.load()), psnr(a, c), differing_pixels(a, c), r.psnr_db);
  EXPECT_EQ(tally.kd_wrong.load(), 0u);
  EXPECT_GE(psnr(a, c), 50.0);
}

TEST(Scenes, Bunny) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  shared_scene(path.string());
}

}  // namespace
}  // namespace lvbrt
