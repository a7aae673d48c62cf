// The classes' ceiling (render/class_ceiling.h): no test the classes decide lies in a part the
// sampling finds mixed, so the decided counts never exceed the ceiling's; on a floor under a
// small occluder the ceiling is exact where it can be counted by hand.

#include "lvbrt/render/class_ceiling.h"

#include <gtest/gtest.h>

#include <random>

#include "lvbrt/render/shadow_workload.h"
#include "lvbrt/visibility/triangle_classes.h"
#include "support/random_scene.h"

namespace lvbrt {
namespace {

RenderOptions primary_only() {
  RenderOptions o;
  o.max_depth = 0;
  return o;
}

TEST(ClassCeiling, TheClassesNeverDecideMoreThanTheCeiling) {
  std::uint64_t decided = 0, ceiling = 0, tests = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    const Scene scene = testing::random_scene(rng);
    const KdTree tree = KdTree::build(scene.triangle_vertices());
    ClassOptions options;
    options.max_depth = int(seed % 4);
    const ClassResult classes = compute_triangle_classes(tree, scene.light_positions_float(), options);
    const std::vector<ShadowTest> recorded = record_shadow_tests(scene, tree, primary_only());
    const std::vector<CeilingCounts> c = measure_class_ceiling(scene, tree, recorded, {options.max_depth, 6});
    std::vector<std::uint64_t> lit(scene.lights.size()), shadowed(scene.lights.size()), count(scene.lights.size());
    for (const ShadowTest& t : recorded) {
      const ShadowClass k = classes.table.lookup(t.query.triangle, t.query.light, t.query.u, t.query.v);
      lit[t.query.light] += k == ShadowClass::kLit;
      shadowed[t.query.light] += k == ShadowClass::kShadowed;
      ++count[t.query.light];
    }
    for (std::size_t l = 0; l < scene.lights.size(); ++l) {
      EXPECT_EQ(c[l].tests, count[l]);
      EXPECT_LE(lit[l], c[l].uniform_lit) << "seed " << seed << " light " << l;
      EXPECT_LE(shadowed[l], c[l].uniform_shadowed) << "seed " << seed << " light " << l;
      EXPECT_LE(c[l].uniform_lit + c[l].uniform_shadowed, c[l].tests);
      EXPECT_LE(c[l].parts, c[l].tests);
      decided += lit[l] + shadowed[l];
      ceiling += c[l].uniform_lit + c[l].uniform_shadowed;
      tests += c[l].tests;
    }
  }
  EXPECT_GT(decided, 0u);
  EXPECT_GT(ceiling, decided) << "the soups have uniform parts the classes cannot prove";
  EXPECT_LT(ceiling, tests) << "and mixed ones";
}

// A 2x2 floor (two triangles) at y = 0 under a light at y = 1.25, and a 0.2-wide square
// occluder at y = 1 over the centre: its shadow, 1.0 wide, straddles the floor's diagonal.
Scene floor_and_occluder(bool occluder) {
  Scene s;
  s.source = "floor";
  const auto quad = [&](float x0, float x1, float y, float z0, float z1) {
    const auto base = static_cast<std::uint32_t>(s.positions.size());
    s.positions.insert(s.positions.end(), {{x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1}});
    s.triangles.push_back(Triangle{{base, base + 2, base + 1}});
    s.triangles.push_back(Triangle{{base, base + 3, base + 2}});
  };
  quad(-1, 1, 0, -1, 1);
  if (occluder) quad(-0.1f, 0.1f, 1, -0.1f, 0.1f);
  s.materials = {Material{}};
  s.meshes = {MeshInfo{0, kNoIndex, 0, static_cast<std::uint32_t>(s.triangles.size()), FileLoc{"floor", 0}}};
  s.lights.push_back({Vec3d{0, 1.25, 0}, Rgb{1, 1, 1}, ""});
  s.camera.from = {0, 4, 0.01};
  s.camera.at = {0, 0, 0};
  s.camera.width = 64;
  s.camera.height = 64;
  s.camera.fov_y_deg = 40;
  return s;
}

TEST(ClassCeiling, AFloorUnderAnOccluder) {
  {
    const Scene scene = floor_and_occluder(false);
    const KdTree tree = KdTree::build(scene.triangle_vertices());
    const std::vector<ShadowTest> recorded = record_shadow_tests(scene, tree, primary_only());
    ASSERT_GT(recorded.size(), 1000u);
    const CeilingCounts c = measure_class_ceiling(scene, tree, recorded, {0, 8})[0];
    EXPECT_EQ(c.uniform_lit, recorded.size()) << "nothing can shadow the bare floor";
    EXPECT_EQ(c.parts, 2u);
    EXPECT_EQ(c.rays, 2u * 45) << "(8 + 1)(8 + 2) / 2 samples on each triangle";
  }
  const Scene scene = floor_and_occluder(true);
  const KdTree tree = KdTree::build(scene.triangle_vertices());
  const std::vector<ShadowTest> recorded = record_shadow_tests(scene, tree, primary_only());
  std::uint64_t on_occluder = 0;
  for (const ShadowTest& t : recorded) on_occluder += t.query.triangle >= 2;
  ASSERT_GT(on_occluder, 0u);
  // Whole triangles: both floor halves hold part of the shadow; the occluder's top is lit.
  const CeilingCounts whole = measure_class_ceiling(scene, tree, recorded, {0, 8})[0];
  EXPECT_EQ(whole.uniform_lit, on_occluder);
  EXPECT_EQ(whole.uniform_shadowed, 0u);
  // Parts 1/16 of the floor triangles' size: the shadow covers whole parts near the centre
  // and misses most others.
  const CeilingCounts fine = measure_class_ceiling(scene, tree, recorded, {4, 8})[0];
  EXPECT_GT(fine.uniform_lit, recorded.size() / 2);
  EXPECT_GT(fine.uniform_shadowed, 0u);
  EXPECT_LT(fine.uniform_lit + fine.uniform_shadowed, recorded.size());
}

}  // namespace
}  // namespace lvbrt
