#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cstdio>
#include <random>

#include "culled_pair_check.h"
#include "lvbrt/io/scene_loader.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/lvb/shaft.h"
#include "lvbrt/scene/scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

#ifdef NDEBUG
constexpr int kScale = 1;
#else
constexpr int kScale = 4;
#endif

const Aabbd kUnit{{0, 0, 0}, {1, 1, 1}};

Aabbd box(Vec3d lo, Vec3d hi) { return {lo, hi}; }

// --- The shaft: frustum cases of Table 1 and the inclusion test ------------------------------

TEST(Shaft, FrustumCountFollowsTheSlabTests) {
  EXPECT_EQ(Shaft({0.5, 0.5, 0.5}, kUnit, 0).frustum_count(), 0);  // inside
  EXPECT_TRUE(Shaft({0.5, 0.5, 0.5}, kUnit, 0).light_inside());
  EXPECT_EQ(Shaft({0.5, 0.5, 3}, kUnit, 0).frustum_count(), 1);    // facing a face
  EXPECT_EQ(Shaft({3, 0.5, 3}, kUnit, 0).frustum_count(), 2);      // beside an edge
  EXPECT_EQ(Shaft({3, -2, 3}, kUnit, 0).frustum_count(), 3);       // beside a corner
}

TEST(Shaft, LightsOnFaceEdgeAndCornerPlanesCountAsInsideThoseSlabs) {
  // Slabs are closed: a light in the plane z = 1 of the top face is inside the z slab.
  EXPECT_EQ(Shaft({0.5, 0.5, 1}, kUnit, 0).frustum_count(), 0);    // on the top face itself
  EXPECT_EQ(Shaft({3, 0.5, 1}, kUnit, 0).frustum_count(), 1);      // in the top face's plane, beside
  EXPECT_EQ(Shaft({1, 1, 3}, kUnit, 0).frustum_count(), 1);        // above a vertical edge line
  EXPECT_EQ(Shaft({1, 1, 1}, kUnit, 0).frustum_count(), 0);        // on a corner
  EXPECT_EQ(Shaft({3, 1, 1}, kUnit, 0).frustum_count(), 1);        // on the corner's planes, beside
  // A margin widens the box: a light just outside counts as inside.
  EXPECT_EQ(Shaft({0.5, 0.5, 1 + 1e-9}, kUnit, 1e-6).frustum_count(), 0);
}

TEST(Shaft, BoxesBetweenLightAndLeafAreFoundOthersAreNot) {
  const Shaft face({0.5, 0.5, 5}, kUnit, 0);
  EXPECT_TRUE(face.may_intersect(box({0.4, 0.4, 2}, {0.6, 0.6, 2.1})));    // straight between
  EXPECT_TRUE(face.may_intersect(box({0.9, 0.9, 1.5}, {2, 2, 1.6})));      // partly inside
  EXPECT_FALSE(face.may_intersect(box({2, 2, 1.5}, {3, 3, 1.6})));         // beside the shaft
  EXPECT_FALSE(face.may_intersect(box({0, 0, -2}, {1, 1, -1})));           // behind the leaf
  EXPECT_FALSE(face.may_intersect(box({0.4, 0.4, 6}, {0.6, 0.6, 7})));     // beyond the light
  EXPECT_TRUE(face.candidate(box({0.4, 0.4, 2}, {0.6, 0.6, 2.1})));
  EXPECT_FALSE(face.candidate(box({0.4, 0.4, 6}, {0.6, 0.6, 7})));
  // Edge case (two frustums): light at (3, 0.5, 3) sees the +x and +z faces.
  const Shaft edge({3, 0.5, 3}, kUnit, 0);
  EXPECT_TRUE(edge.may_intersect(box({1.9, 0.45, 1.9}, {2.1, 0.55, 2.1})));  // on the diagonal
  EXPECT_TRUE(edge.may_intersect(box({1.2, 0.4, 0.2}, {1.3, 0.6, 0.3})));    // near the +x face, low
  EXPECT_FALSE(edge.may_intersect(box({-1, 0.4, 2}, {-0.5, 0.6, 2.5})));     // over the far edge
  // Corner case (three frustums).
  const Shaft corner({3, 3, 3}, kUnit, 0);
  EXPECT_EQ(corner.frustum_count(), 3);
  EXPECT_TRUE(corner.may_intersect(box({1.5, 1.5, 1.5}, {1.6, 1.6, 1.6})));
  EXPECT_FALSE(corner.may_intersect(box({-2, -2, -2}, {-1, -1, -1})));
  // A face-sharing neighbour on the light's side always blocks (cell bounds, lvb-method.md §5.2).
  EXPECT_TRUE(face.may_intersect(box({0, 0, 1}, {1, 1, 2})));
}

// The paper's "included in the frustum", read literally (--lvb-test naive and the other study
// readings, docs/lvb.md "How the paper's test must be read"): only a corner of the box inside a
// frustum or a vertex of the frustum inside the box makes a blocker.
TEST(Shaft, NaiveTestNeedsACornerInsideOrAFrustumVertexInside) {
  const Shaft face({0.5, 0.5, 5}, kUnit, 0);
  using enum BlockerTest;
  const auto blocks = [&](const Aabbd& b, BlockerTest t) { return face.candidate(b) && face.blocks(b, t); };
  // A corner (0.4, 0.4, 2) inside the shaft: a blocker for both.
  const Aabbd corner_in = box({0.4, 0.4, 2}, {2, 2, 2.1});
  EXPECT_TRUE(blocks(corner_in, kNaive));
  EXPECT_TRUE(blocks(corner_in, kConservative));
  // A bar straddling the shaft: no corner inside, no frustum vertex inside, yet it cuts every
  // ray from the leaf's middle to the light. Naive misses it; conservative does not.
  const Aabbd bar = box({-4, 0.45, 2}, {5, 0.55, 2.1});
  EXPECT_FALSE(blocks(bar, kNaive));
  EXPECT_TRUE(blocks(bar, kConservative));
  // A frustum vertex inside the box: the light, or a corner of the leaf's face.
  EXPECT_TRUE(blocks(box({0, 0, 4}, {1, 1, 6}), kNaive));            // holds the light, no corner inside
  EXPECT_TRUE(blocks(box({1, 1, 0.5}, {2, 2, 1.5}), kNaive));  // holds the face corner (1, 1, 1), no corner inside
  // Beside the shaft, behind the leaf, beyond the light: no test blocks.
  for (BlockerTest t : {kConservative, kNaive, kAllCorners, kCentre}) {
    EXPECT_FALSE(blocks(box({2, 2, 1.5}, {3, 3, 1.6}), t)) << to_string(t);
    EXPECT_FALSE(blocks(box({0, 0, -2}, {1, 1, -1}), t)) << to_string(t);
    EXPECT_FALSE(blocks(box({0.4, 0.4, 6}, {0.6, 0.6, 7}), t)) << to_string(t);
  }
  // The other readings: wholly inside, or the centre inside.
  const Aabbd small_in = box({0.45, 0.45, 2}, {0.55, 0.55, 2.1});
  EXPECT_TRUE(blocks(small_in, kAllCorners));
  EXPECT_TRUE(blocks(small_in, kCentre));
  EXPECT_FALSE(blocks(corner_in, kAllCorners));
  EXPECT_FALSE(blocks(corner_in, kCentre));                              // centre (1.2, 1.2, 2.05) outside
  EXPECT_TRUE(blocks(bar, kCentre));                                     // centre (0.5, 0.5, 2.05) inside
  EXPECT_FALSE(blocks(bar, kAllCorners));
  // Two frustums (an edge case): a corner in the second one counts.
  const Shaft edge({3, 0.5, 3}, kUnit, 0);
  EXPECT_TRUE(edge.blocks(box({1.2, 0.4, 0.4}, {1.3, 0.6, 0.5}), kNaive));  // near the +x face, low
}

TEST(Lvb, BlockerTestNames) {
  for (BlockerTest t : {BlockerTest::kConservative, BlockerTest::kNaive, BlockerTest::kAllCorners, BlockerTest::kCentre})
    EXPECT_EQ(parse_blocker_test(to_string(t)), t);
  EXPECT_TRUE(safe_for_rendering(BlockerTest::kConservative));
  EXPECT_FALSE(safe_for_rendering(BlockerTest::kNaive));
  EXPECT_FALSE(safe_for_rendering(BlockerTest::kAllCorners));
  EXPECT_FALSE(safe_for_rendering(BlockerTest::kCentre));
  EXPECT_THROW(parse_blocker_test("included"), InputError);
}

// --- End to end on small scenes -------------------------------------------------------------

std::vector<TriangleVertices> two_triangles() {
  return {{{-0.2f, -0.2f, 0}, {0.2f, -0.2f, 0.1f}, {0, 0.2f, 0}},      // 0: lower
          {{-1.0f, -1.0f, 5}, {1.0f, -1.0f, 5.1f}, {0, 1.0f, 5}},       // 1: above it, covering it
          {{20, 20, -3}, {20.1f, 20, -3}, {20, 20.1f, -3}}};       // 2: far away, widens the root
}

std::uint32_t leaf_of_triangle(const KdTree& tree, std::uint32_t tri) {
  for (std::uint32_t i = 0; i < tree.leaves().size(); ++i) {
    const KdLeaf& l = tree.leaves()[i];
    for (std::uint32_t k = l.first; k < l.first + l.count; ++k)
      if (tree.triangle_indices()[k] == tri && l.count == 1) return i;  // alone in its leaf
  }
  return kNoHit;
}

TEST(Lvb, KnownBitsForAnOccluderAboveASurface) {
  const auto tris = two_triangles();
  KdTreeConfig config;
  config.max_leaf_triangles = 1;  // force the two triangles apart
  const KdTree tree = KdTree::build(tris, config);
  // The fourth light lies inside the upper triangle's box: no frustum (Table 1), bit 1 by the
  // paper's rule even though no other leaf could block it there.
  const std::vector<Vec3d> lights = {{0, 0, 10}, {0, 0, -10}, {0, 0, 2}, {0, 0, 5.05}};
  const std::uint32_t low = leaf_of_triangle(tree, 0), high = leaf_of_triangle(tree, 1);
  ASSERT_NE(low, kNoHit);
  ASSERT_NE(high, kNoHit);
  const LvbResult r = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical});
  EXPECT_TRUE(r.table.bit(low, 0));    // the upper triangle's leaf lies between
  EXPECT_FALSE(r.table.bit(high, 0));  // nothing above the upper triangle
  EXPECT_FALSE(r.table.bit(low, 1));   // a light below: nothing in between
  EXPECT_TRUE(r.table.bit(high, 1));
  EXPECT_FALSE(r.table.bit(low, 2));   // a light between the two sees both
  EXPECT_FALSE(r.table.bit(high, 2));
  EXPECT_TRUE(r.table.bit(high, 3));   // inside its box
  EXPECT_TRUE(r.table.bit(low, 3));    // the upper box lies between
  EXPECT_EQ(r.per_light[3].frustum_cases[0], 1u);
  EXPECT_EQ(r.per_light[3].culled_leaves, 0u);
}

// A floor under a plate of its size, the light above (tests/data/good/plate_over_floor.aff):
// the plate's box spans the floor's shaft with no corner inside it and holds none of its
// vertices. The naive test culls the floor's leaf, whose shadow rays the plate blocks.
TEST(Lvb, TheNaiveTestCullsALeafThatTheConservativeTestKeeps) {
  const std::vector<TriangleVertices> tris = {
      {{-4, 0, 4}, {4, 0, 4}, {4, 0, -4}}, {{-4, 0, 4}, {4, 0, -4}, {-4, 0, -4}},  // floor
      {{-4, 5, 4}, {4, 5, 4}, {4, 5, -4}}, {{-4, 5, 4}, {4, 5, -4}, {-4, 5, -4}},  // plate
      {{20, -1, 20}, {20.1f, 6, 20}, {20, -1, 20.1f}}};                             // widens the root cell
  const KdTree tree = KdTree::build(tris);
  const std::vector<Vec3d> lights = {{0, 10, 0}};
  std::uint32_t floor = kNoHit;
  for (std::uint32_t i = 0; i < tree.leaves().size(); ++i)
    if (tree.leaves()[i].count > 0 && tree.leaves()[i].tight.hi.y == 0) floor = i;
  ASSERT_NE(floor, kNoHit) << "the floor has a leaf of its own";
  const LvbResult safe = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical});
  const LvbResult naive =
      compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical, BlockerTest::kNaive});
  EXPECT_TRUE(safe.table.bit(floor, 0));
  EXPECT_FALSE(naive.table.bit(floor, 0));
  std::mt19937_64 rng(21);
  EXPECT_EQ(testing::check_culled_pairs(tree, lights, safe.table, rng).failures, 0u);
  EXPECT_GT(testing::check_culled_pairs(tree, lights, naive.table, rng).failures, 0u) << "the culls are wrong";
}

std::vector<TriangleVertices> random_scene(std::mt19937_64& rng, std::size_t n, double offset, float size) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<TriangleVertices> tris;
  const Vec3f o{float(offset), float(-offset), float(offset * 0.5)};
  for (std::size_t i = 0; i < n; ++i) {
    // Far from the origin the scene grows with the offset (a 2 km city 1000 km away): the
    // margins scale with the largest coordinate, and must still leave something to cull.
    const float spread = float(1 + offset * 1e-3);
    const Vec3f c = Vec3f{u(rng), u(rng), u(rng)} * spread + o;
    const auto corner = [&] { return c + Vec3f{u(rng), u(rng), u(rng)} * (size * spread); };
    tris.push_back({corner(), corner(), corner()});
  }
  return tris;
}

std::vector<Vec3d> random_lights(std::mt19937_64& rng, const Aabbf& b, std::size_t n) {
  std::uniform_real_distribution<double> u(-0.5, 1.5);  // inside and around the scene
  std::vector<Vec3d> lights;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3d p;
    for (int k = 0; k < 3; ++k) p[k] = b.lo[k] + u(rng) * (double(b.hi[k]) - b.lo[k]);
    lights.push_back(p);
  }
  return lights;
}

TEST(Lvb, ReferenceAndHierarchicalAgreeOnRandomScenes) {
  std::mt19937_64 rng(2024);
  std::size_t culled = 0, total = 0;
  for (int scene = 0; scene < 200 / kScale; ++scene) {
    const std::size_t n = 20 + rng() % 300;
    const auto tris = random_scene(rng, n, 0, 0.05f + 0.3f * float(rng() % 4) / 4);
    KdTreeConfig config = kdtree_preset(scene % 2 ? "paper" : "default");
    const KdTree tree = KdTree::build(tris, config);
    const auto lights = random_lights(rng, tree.bounds(), 1 + rng() % 5);
    for (LvbBounds bounds : {LvbBounds::kCell, LvbBounds::kTight}) {
      // The study tests prune with the conservative test too (Shaft::blocks): the same bits.
      for (BlockerTest test : {BlockerTest::kNaive, BlockerTest::kAllCorners, BlockerTest::kCentre})
        ASSERT_EQ(compute_lvb(tree, lights, {bounds, LvbMethod::kReference, test}).table,
                  compute_lvb(tree, lights, {bounds, LvbMethod::kHierarchical, test}).table)
            << "scene " << scene << " bounds " << to_string(bounds) << " test " << to_string(test);
      const LvbResult ref = compute_lvb(tree, lights, {bounds, LvbMethod::kReference});
      const LvbResult hier = compute_lvb(tree, lights, {bounds, LvbMethod::kHierarchical});
      ASSERT_EQ(ref.table, hier.table) << "scene " << scene << " bounds " << to_string(bounds);
      for (std::size_t l = 0; l < lights.size(); ++l) {
        ASSERT_EQ(ref.per_light[l].culled_leaves, hier.per_light[l].culled_leaves);
        culled += ref.per_light[l].culled_leaves;
        total += ref.nonempty_leaves;
      }
    }
  }
  EXPECT_GT(culled, total / 100) << "the random scenes should cull something";
  EXPECT_LT(culled, total);
}

// Bit 0 means: no triangle of another leaf blocks a shadow ray the renderer traces from the
// leaf's triangles; checked with those rays in exact arithmetic (culled_pair_check.h).
std::size_t expect_conservative(const KdTree& tree, std::span<const Vec3d> lights, LvbBounds bounds,
                                std::mt19937_64& rng) {
  const LvbResult r = compute_lvb(tree, lights, {bounds, LvbMethod::kHierarchical});
  const testing::CulledPairCheck c = testing::check_culled_pairs(tree, lights, r.table, rng);
  EXPECT_EQ(c.failures, 0u) << to_string(bounds) << "\n" << c.report();
  EXPECT_GE(c.rays, c.culled_pairs) << "every culled pair is checked from some point";
  return c.culled_pairs;
}

TEST(Lvb, CulledLeavesAreNeverShadowedByOtherLeaves) {
  std::mt19937_64 rng(7);
  std::size_t culled[2] = {0, 0};
  for (int scene = 0; scene < 20 / kScale; ++scene) {
    const auto tris = random_scene(rng, 60 + rng() % 60, 0, 0.15f);
    const KdTree tree = KdTree::build(tris);
    const auto lights = random_lights(rng, tree.bounds(), 3);
    culled[0] += expect_conservative(tree, lights, LvbBounds::kCell, rng);
    culled[1] += expect_conservative(tree, lights, LvbBounds::kTight, rng);
  }
  std::printf("culled leaf-light pairs: cell %zu, tight %zu\n", culled[0], culled[1]);
  EXPECT_GT(culled[0], 0u) << "cell bounds should cull something here, or their check checks nothing";
  EXPECT_GT(culled[1], 20u);
}

TEST(Lvb, ConservativeAtLargeOffsetsAndForThinBoxes) {
  std::mt19937_64 rng(99);
  for (double offset : {1e4, 1e5, 1e6}) {
    SCOPED_TRACE(offset);
    auto tris = random_scene(rng, 80, offset, 0.2f);
    // Very thin boxes: triangles flattened onto axis planes.
    for (std::size_t i = 0; i < tris.size(); i += 3) tris[i].b.z = tris[i].c.z = tris[i].a.z;
    const KdTree tree = KdTree::build(tris);
    const auto lights = random_lights(rng, tree.bounds(), 3);
    std::size_t culled[2] = {0, 0};
    for (LvbBounds b : {LvbBounds::kCell, LvbBounds::kTight}) {
      const LvbResult ref = compute_lvb(tree, lights, {b, LvbMethod::kReference});
      const LvbResult hier = compute_lvb(tree, lights, {b, LvbMethod::kHierarchical});
      ASSERT_EQ(ref.table, hier.table);
      culled[b == LvbBounds::kTight] += expect_conservative(tree, lights, b, rng);
    }
    std::printf("offset %.0e: culled leaf-light pairs: cell %zu, tight %zu\n", offset, culled[0], culled[1]);
    EXPECT_GT(culled[1], 0u);
  }
}

TEST(Lvb, SixtyFourAndMoreLightsPackAcrossWords) {
  std::mt19937_64 rng(5);
  const auto tris = random_scene(rng, 200, 0, 0.1f);
  const KdTree tree = KdTree::build(tris);
  const auto lights = random_lights(rng, tree.bounds(), 70);
  const LvbResult all = compute_lvb(tree, lights, {});
  EXPECT_EQ(all.table.words_per_leaf(), 2u);
  EXPECT_EQ(all.table.memory_bytes(), tree.leaves().size() * 16);
  for (std::size_t l : {0u, 63u, 64u, 69u}) {
    const LvbResult one = compute_lvb(tree, std::span(&lights[l], 1), {});
    for (std::uint32_t id = 0; id < tree.leaves().size(); ++id) ASSERT_EQ(all.table.bit(id, l), one.table.bit(id, 0));
  }
}

TEST(Lvb, IdenticalForAnyThreadCount) {
  std::mt19937_64 rng(6);
  const auto tris = random_scene(rng, 2000, 0, 0.05f);
  const KdTree tree = KdTree::build(tris);
  const auto lights = random_lights(rng, tree.bounds(), 4);
  const LvbResult a = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical});
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const LvbResult b = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical});
  EXPECT_EQ(a.table, b.table);
  for (std::size_t l = 0; l < lights.size(); ++l) EXPECT_EQ(a.per_light[l].box_tests, b.per_light[l].box_tests);
}

TEST(Lvb, BoundsNames) {
  EXPECT_EQ(parse_lvb_bounds("cell"), LvbBounds::kCell);
  EXPECT_EQ(parse_lvb_bounds("tight"), LvbBounds::kTight);
  EXPECT_THROW(parse_lvb_bounds("loose"), InputError);
}

// Reference and hierarchical on the shared and builtin scenes, with a coarse tree so the
// O(n^2) reference stays quick. Tight bounds only: with cell bounds these scenes cull nothing
// (docs/lvb.md, Findings), so both methods would agree on all ones and check nothing; the
// random scenes above cover cell bounds. Returns the culled leaf-light pairs.
std::uint64_t shared_scene_agreement(const std::string& spec) {
  Diagnostics diag;
  const Scene scene = snapshot(load_scene(spec, {}, diag), 0);
  KdTreeConfig config = kdtree_preset("paper");
#ifdef NDEBUG
  config.max_depth = 19;
#else
  config.max_depth = 14;
#endif
  const KdTree tree = KdTree::build(scene.triangle_vertices(), config);
  const std::vector<Vec3d> lights = scene.light_positions();
  const LvbResult ref = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kReference});
  const LvbResult hier = compute_lvb(tree, lights, {LvbBounds::kTight, LvbMethod::kHierarchical});
  EXPECT_EQ(ref.table, hier.table) << spec;
  std::uint64_t culled = 0;
  for (std::size_t l = 0; l < lights.size(); ++l) {
    EXPECT_EQ(ref.per_light[l].culled_leaves, hier.per_light[l].culled_leaves) << spec << " light " << l;
    culled += hier.per_light[l].culled_leaves;
  }
  std::printf("%s tight: %zu leaves (%zu non-empty), culled leaf-lights %llu, reference %.2f s, hierarchical %.3f s\n",
              spec.c_str(), tree.leaves().size(), hier.nonempty_leaves, static_cast<unsigned long long>(culled),
              ref.seconds, hier.seconds);
  return culled;
}

// Each scene culls some leaf-light pairs with this tree (kitchen 59, robots_paper 23,
// bunny.aff 20, city 343 in Release), so the agreement compares bits that can differ.
TEST(LvbSharedScenes, Kitchen) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  EXPECT_GT(shared_scene_agreement(path.string()), 0u);
}
TEST(LvbSharedScenes, RobotsPaper) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  EXPECT_GT(shared_scene_agreement(path.string()), 0u);
}
TEST(LvbSharedScenes, BunnyAff) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  EXPECT_GT(shared_scene_agreement(path.string()), 0u);
}
TEST(LvbSharedScenes, BuiltinCity) { EXPECT_GT(shared_scene_agreement("builtin:city"), 0u); }

}  // namespace
}  // namespace lvbrt
