#include "lvbrt/accel/kdtree.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lvbrt/accel/clip.h"
#include "lvbrt/base/error.h"

#include "support/random_geometry.h"
#include "support/ray_judge.h"

namespace lvbrt {
namespace {

// Unoptimized builds (Debug, sanitizers) run a fraction of the rays.
#ifdef NDEBUG
constexpr std::size_t kRayScale = 1;
#else
constexpr std::size_t kRayScale = 8;
#endif

using testing::random_rays;
using testing::random_soup;
using testing::Rng;

// The exact reference (support/ray_judge.h): the tree's closest hit must be an exactly
// closest triangle with t within the watertight test's own error bound (which the bound
// thereby checks), or differ from it only by an edge the exact ray passes within rounding of.
// Returns whether it was the latter.
bool expect_exact_closest(std::span<const TriangleVertices> tris, const Ray& ray, const RayHit& got) {
  const testing::Judgement j = testing::judge_closest(tris, ray, got);
  EXPECT_NE(j.verdict, testing::Verdict::kWrong) << j.detail;
  return j.verdict == testing::Verdict::kBesideEdge;
}

void expect_matches_brute_force(std::span<const TriangleVertices> tris, std::span<const Ray> rays,
                                const KdTreeConfig& config = {}) {
  const KdTree tree = KdTree::build(tris, config);
  std::size_t hits = 0, beside_edge = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    SCOPED_TRACE("ray " + std::to_string(i));
    const RayHit got = tree.intersect(rays[i]);
    beside_edge += expect_exact_closest(tris, rays[i], got);
    if (::testing::Test::HasFailure()) return;
    ASSERT_EQ(tree.occluded(rays[i]), got.hit());
    if (!got.hit()) continue;
    ++hits;
    // The hit lies in the cell of the leaf that reports it.
    ASSERT_NE(got.leaf, kNoHit);
    const Vec3f p = rays[i].org + rays[i].dir * got.t;
    const Aabbf& cell = tree.leaves()[got.leaf].cell;
    const float tol = tree.confirm_tolerance();
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(p[k], cell.lo[k] - tol);
      ASSERT_LE(p[k], cell.hi[k] + tol);
    }
  }
  if (tris.size() >= 100) {
    EXPECT_GT(hits, rays.size() / 20) << "the workload should hit something";
  }
  std::printf("  %zu rays, %zu hits, %zu given to the triangle beside an edge\n", rays.size(), hits, beside_edge);
  // Random rays never pass that close to an edge: every answer here is the exact one.
  EXPECT_EQ(beside_edge, 0u);
}

TEST(KdTreeBruteForce, RandomSoupsOfSeveralSizes) {
  for (std::size_t n : {1u, 2u, 10u, 100u, 1000u, 4000u}) {
    SCOPED_TRACE(n);
    expect_matches_brute_force(random_soup(n, n), random_rays(4000 / kRayScale, 100 + n));
  }
}

TEST(KdTreeBruteForce, PresetsAllAgree) {
  const auto tris = random_soup(1500, 7);
  const auto rays = random_rays(2000 / kRayScale, 8);
  for (const std::string& preset : kdtree_preset_names()) {
    SCOPED_TRACE(preset);
    expect_matches_brute_force(tris, rays, kdtree_preset(preset));
  }
}

// A regular grid of quads in the plane z = 0: every shared edge and vertex is a likely split
// plane, and many triangles are coplanar (planar events).
std::vector<TriangleVertices> plane_grid(int n, float z = 0) {
  std::vector<TriangleVertices> tris;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const float x0 = -1 + 2.0f * i / n, x1 = -1 + 2.0f * (i + 1) / n;
      const float y0 = -1 + 2.0f * j / n, y1 = -1 + 2.0f * (j + 1) / n;
      tris.push_back({{x0, y0, z}, {x1, y0, z}, {x1, y1, z}});
      tris.push_back({{x0, y0, z}, {x1, y1, z}, {x0, y1, z}});
    }
  return tris;
}

TEST(KdTreeDegenerate, CoplanarGridIsWatertightThroughEdgesAndVertices) {
  const auto tris = plane_grid(16);
  const KdTree tree = KdTree::build(tris);
  std::size_t rays = 0, beside_edge = 0;
  // Rays aimed exactly at grid vertices, edge midpoints and cell centres, from random origins.
  Rng rng(3);
  for (int i = 0; i <= 32; ++i)
    for (int j = 0; j <= 32; ++j) {
      const Vec3f target{-1 + i / 16.0f, -1 + j / 16.0f, 0};
      if (std::abs(target.x) > 0.999f || std::abs(target.y) > 0.999f) continue;  // keep to the interior
      Ray r;
      r.org = Vec3f{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0.5f, 2)};
      r.dir = target - r.org;
      const RayHit got = tree.intersect(r);
      ASSERT_TRUE(got.hit()) << "watertightness: ray through (" << target.x << ", " << target.y << ")";
      beside_edge += expect_exact_closest(tris, r, got);
      if (::testing::Test::HasFailure()) return;
      ASSERT_TRUE(tree.occluded(r));
      ++rays;
    }
  EXPECT_GT(rays, 900u);
  // The float direction misses the aimed-at edge or vertex by rounding: the watertight test
  // gives such a ray to either side, so this is common here (and only here).
  std::printf("  %zu rays, %zu given to the triangle beside an edge\n", rays, beside_edge);
}

TEST(KdTreeDegenerate, StackedPlanesAxisAlignedBoxesAndSplitPlaneTriangles) {
  std::vector<TriangleVertices> tris;
  for (float z : {-0.5f, 0.0f, 0.5f})
    for (const auto& t : plane_grid(8, z)) tris.push_back(t);
  // Axis-aligned boxes sharing faces with each other (x = 0 is a shared face plane).
  for (float x0 : {-0.75f, 0.0f}) {
    const Vec3f lo{x0, -0.25f, -0.25f}, hi{x0 + 0.75f, 0.25f, 0.25f};
    const Vec3f v[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z},
                        {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}};
    const int f[12][3] = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                          {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
    for (const auto& face : f) tris.push_back({v[face[0]], v[face[1]], v[face[2]]});
  }
  // Rays along the axes (zero direction components) and random ones.
  std::vector<Ray> rays = random_rays(3000 / kRayScale, 11);
  Rng rng(12);
  for (int i = 0; i < 600; ++i) {
    Ray r;
    r.org = rng.point(-1, 1);
    r.org[i % 3] = -2;
    r.dir = Vec3f{0, 0, 0};
    r.dir[i % 3] = 1;
    rays.push_back(r);
  }
  expect_matches_brute_force(tris, rays);
}

// Coincident triangles: each of a soup's triangles three times, far apart in the index order,
// with their corners in different orders (one copy wound the other way). A ray that hits one
// hits all three at the same exact t: a tie, which the closest-hit rule (ClosestHitState)
// gives to the lowest index, whichever copy's float t comes out smallest; single rays and
// batches alike.
TEST(KdTreeDegenerate, CoincidentTrianglesGoToTheLowestIndex) {
  const auto soup = random_soup(400, 21);
  const std::size_t n = soup.size();
  std::vector<TriangleVertices> tris(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const TriangleVertices& s = soup[i];
    const TriangleVertices turns[3] = {s, {s.b, s.c, s.a}, {s.c, s.a, s.b}};
    tris[i] = turns[i % 3];
    tris[2 * n - 1 - i] = turns[(i + 1) % 3];
    const TriangleVertices& w = turns[(i + 2) % 3];
    tris[2 * n + i] = {w.a, w.c, w.b};
  }
  const std::vector<Ray> rays = random_rays(4000 / kRayScale, 22);
  const KdTree tree = KdTree::build(tris);
  std::vector<RayHit> batch(rays.size());
  tree.intersect(rays, batch);
  std::size_t hits = 0, float_t_differ = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    SCOPED_TRACE("ray " + std::to_string(i));
    const RayHit got = tree.intersect(rays[i]);
    expect_exact_closest(tris, rays[i], got);
    ASSERT_EQ(batch[i].triangle, got.triangle);
    if (!got.hit()) continue;
    ++hits;
    ASSERT_LT(got.triangle, n) << "a tie given to a higher copy";
    // How often the copies' float t differ: the ties the double refinement has to settle.
    const WatertightRay w(rays[i]);
    TriangleHit h[3];
    const std::uint32_t copies[3] = {got.triangle, static_cast<std::uint32_t>(2 * n - 1 - got.triangle),
                                     static_cast<std::uint32_t>(2 * n + got.triangle)};
    bool all = true;
    for (int k = 0; k < 3; ++k) all = all && intersect_watertight(w, tris[copies[k]], rays[i].tmin, rays[i].tmax, h[k]);
    float_t_differ += all && (h[0].t != h[1].t || h[0].t != h[2].t);
  }
  std::printf("  %zu hits, %zu with the copies' float t differing\n", hits, float_t_differ);
  EXPECT_GT(hits, rays.size() / 10);
  EXPECT_GT(float_t_differ, hits / 10) << "the copies should round differently";
}

TEST(KdTreeInvariants, LeavesTileTheRootAndReferenceEveryOverlappingTriangle) {
  const auto tris = random_soup(800, 21, 0.3f);
  const KdTree tree = KdTree::build(tris);
  const Aabbf root = tree.bounds();
  const auto volume = [](const Aabbf& b) {
    const Vec3f e = b.extent();
    return double(e.x) * e.y * e.z;
  };
  double sum = 0;
  std::size_t empty = 0;
  for (const KdLeaf& leaf : tree.leaves()) {
    sum += volume(leaf.cell);
    const KdNode& node = tree.nodes()[leaf.node];
    ASSERT_TRUE(node.is_leaf());
    ASSERT_EQ(node.triangle_count(), leaf.count);
    ASSERT_EQ(tree.leaf_id(leaf.node), &leaf - tree.leaves().data());
    if (leaf.count == 0) {
      ++empty;
      EXPECT_TRUE(leaf.tight.empty());
      continue;
    }
    // Tight boxes lie inside their cells.
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(leaf.tight.lo[k], leaf.cell.lo[k]);
      ASSERT_LE(leaf.tight.hi[k], leaf.cell.hi[k]);
    }
  }
  EXPECT_NEAR(sum, volume(root), volume(root) * 1e-5);
  EXPECT_GT(empty, 0u);
  // Points fall in exactly one leaf interior (cells do not overlap).
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    Vec3f p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(root.lo[k], root.hi[k]);
    int inside = 0;
    for (const KdLeaf& leaf : tree.leaves()) {
      bool in = true;
      for (int k = 0; k < 3; ++k) in = in && p[k] > leaf.cell.lo[k] && p[k] < leaf.cell.hi[k];
      inside += in;
    }
    ASSERT_EQ(inside, 1);
  }
  // A triangle meeting a leaf cell in more than its boundary is referenced by that leaf:
  // clip it to the cell shrunk by a hair and see whether anything remains.
  for (std::uint32_t id = 0; id < tree.leaves().size(); ++id) {
    const KdLeaf& leaf = tree.leaves()[id];
    const std::span<const std::uint32_t> refs = tree.leaf_triangles(id);
    Aabbd inner{Vec3d(leaf.cell.lo), Vec3d(leaf.cell.hi)};
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6 * (inner.hi[k] - inner.lo[k]);
      inner.lo[k] += h;
      inner.hi[k] -= h;
    }
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
      std::array<Vec3d, 9> poly;
      if (clip_triangle(tris[t], inner, poly) == 0) continue;
      ASSERT_TRUE(std::binary_search(refs.begin(), refs.end(), t)) << "triangle " << t << " missing from leaf";
    }
  }
}

TEST(KdTreeInvariants, StatisticsAreConsistent) {
  const auto tris = random_soup(2000, 33);
  const KdTree tree = KdTree::build(tris);
  const KdTreeStats& s = tree.stats();
  EXPECT_EQ(s.nodes, tree.nodes().size());
  EXPECT_EQ(s.leaves, (s.nodes + 1) / 2);  // a full binary tree
  EXPECT_EQ(s.triangles, 2000u);
  EXPECT_GE(s.triangle_references, 2000u);  // every triangle is somewhere
  EXPECT_LE(s.max_leaf_depth, static_cast<std::uint32_t>(KdTreeConfig{}.depth_limit(2000)));
  EXPECT_GT(s.sah_cost, 0);
  EXPECT_DOUBLE_EQ(s.references_per_triangle, double(s.triangle_references) / 2000);
}

// Large enough that the top levels take the parallel paths (children in parallel, axis sweeps
// in parallel, output segments copied in parallel); every preset, since they take different
// paths through the termination rules.
TEST(KdTreeBuild, IdenticalForAnyThreadCount) {
  const auto tris = random_soup(20000, 44, 0.03f);
  for (const std::string& preset : kdtree_preset_names()) {
    SCOPED_TRACE(preset);
    std::vector<KdTree> trees;
    for (std::size_t threads : {1u, 2u, 4u}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      trees.push_back(KdTree::build(tris, kdtree_preset(preset)));
    }
    for (std::size_t i = 1; i < trees.size(); ++i) {
      ASSERT_EQ(trees[i].nodes().size(), trees[0].nodes().size());
      for (std::size_t n = 0; n < trees[0].nodes().size(); ++n) {
        ASSERT_EQ(trees[i].nodes()[n].word0, trees[0].nodes()[n].word0);
        ASSERT_EQ(trees[i].nodes()[n].word1, trees[0].nodes()[n].word1);
        ASSERT_EQ(trees[i].leaf_id(static_cast<std::uint32_t>(n)), trees[0].leaf_id(static_cast<std::uint32_t>(n)));
      }
      EXPECT_EQ(trees[i].triangle_indices(), trees[0].triangle_indices());
      ASSERT_EQ(trees[i].leaves().size(), trees[0].leaves().size());
      for (std::size_t l = 0; l < trees[0].leaves().size(); ++l) {
        const KdLeaf &a = trees[i].leaves()[l], &b = trees[0].leaves()[l];
        ASSERT_EQ(a.node, b.node);
        ASSERT_EQ(a.first, b.first);
        ASSERT_EQ(a.count, b.count);
        ASSERT_EQ(a.depth, b.depth);
        ASSERT_EQ(a.cell.lo, b.cell.lo);
        ASSERT_EQ(a.cell.hi, b.cell.hi);
        ASSERT_EQ(a.tight.lo, b.tight.lo);
        ASSERT_EQ(a.tight.hi, b.tight.hi);
      }
      EXPECT_EQ(trees[i].stats().sah_cost, trees[0].stats().sah_cost);
    }
  }
}

TEST(KdTreeBuild, EmptyAndNonFiniteInput) {
  const KdTree empty = KdTree::build({});
  Ray r;
  r.dir = {0, 0, 1};
  EXPECT_FALSE(empty.intersect(r).hit());
  EXPECT_FALSE(empty.occluded(r));
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<TriangleVertices> tris = {{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, {{inf, 0, 0}, {0, 0, 0}, {0, 1, 0}}};
  const KdTree tree = KdTree::build(tris);
  r.org = {0.2f, 0.2f, 0};
  const RayHit h = tree.intersect(r);
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.triangle, 0u);
  EXPECT_FLOAT_EQ(h.t, 1.0f);
}

TEST(KdTreeBuild, BatchQueriesMatchSingleQueries) {
  const auto tris = random_soup(3000, 55);
  const auto rays = random_rays(5000 / kRayScale, 56);
  const KdTree tree = KdTree::build(tris);
  std::vector<RayHit> hits(rays.size());
  std::vector<std::uint8_t> blocked(rays.size());
  tree.intersect(rays, hits);
  tree.occluded(rays, blocked);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit one = tree.intersect(rays[i]);
    ASSERT_EQ(hits[i].triangle, one.triangle);
    ASSERT_EQ(hits[i].t, one.t);
    ASSERT_EQ(hits[i].leaf, one.leaf);
    ASSERT_EQ(blocked[i] != 0, one.hit());
  }
}

TEST(KdNodeFormat, EncodesAndDecodes) {
  const KdNode inner = KdNode::inner(2, -1.5f, 12345);
  EXPECT_FALSE(inner.is_leaf());
  EXPECT_EQ(inner.axis(), 2);
  EXPECT_EQ(inner.split(), -1.5f);
  EXPECT_EQ(inner.above_child(), 12345u);
  const KdNode leaf = KdNode::leaf(777, KdNode::kMaxIndex);
  EXPECT_TRUE(leaf.is_leaf());
  EXPECT_EQ(leaf.first_triangle(), 777u);
  EXPECT_EQ(leaf.triangle_count(), KdNode::kMaxIndex);
  EXPECT_EQ(KdNode::leaf(0, 0).triangle_count(), 0u);
}

TEST(KdTreeConfig, PresetsAndDepthRule) {
  EXPECT_EQ(KdTreeConfig{}.depth_limit(1 << 20), 34);  // 8 + 1.3 * 20 = 34
  KdTreeConfig fixed;
  fixed.max_depth = 12;
  EXPECT_EQ(fixed.depth_limit(1 << 20), 12);
  // default: Wald-Havran's costs with the depth rule 0 + 1.3 log2 N (docs/DECISIONS.md).
  const KdTreeConfig def = kdtree_preset("default");
  EXPECT_EQ(def.traversal_cost, 15);
  EXPECT_EQ(def.intersection_cost, 20);
  EXPECT_EQ(def.depth_limit(1 << 20), 26);  // lround(1.3 * 20)
  EXPECT_EQ(def.depth_limit(110520), 22);   // kitchen
  EXPECT_EQ(kdtree_preset("wald-havran").depth_limit(1 << 20), 34);
  const KdTreeConfig pbrt = kdtree_preset("pbrt");
  EXPECT_EQ(pbrt.intersection_cost, 80);
  EXPECT_EQ(pbrt.traversal_cost, 1);
  EXPECT_EQ(pbrt.empty_bonus, 0.5f);
  // paper: pbrt's costs, no empty-space bonus, nodes of up to 12 triangles are leaves
  // (docs/DECISIONS.md, "paper preset").
  const KdTreeConfig paper = kdtree_preset("paper");
  EXPECT_EQ(paper.intersection_cost, 80);
  EXPECT_EQ(paper.traversal_cost, 1);
  EXPECT_EQ(paper.empty_bonus, 0.0f);
  EXPECT_EQ(paper.leaf_triangles, 12);
  try {
    kdtree_preset("fast");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown kd-tree preset 'fast' (known: default, wald-havran, pbrt, paper)");
  }
}

TEST(Clip, TriangleAgainstBox) {
  const TriangleVertices t{{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};
  const Aabbf box{{0, 0, -1}, {1, 1, 1}};
  const Aabbf b = clipped_bounds(t, box);
  EXPECT_EQ(b.lo, (Vec3f{0, 0, 0}));
  EXPECT_EQ(b.hi, (Vec3f{1, 1, 0}));
  // The hypotenuse x + y = 2 cuts off nothing of the unit square; a far box sees nothing.
  EXPECT_TRUE(clipped_bounds(t, Aabbf{{5, 5, -1}, {6, 6, 1}}).empty());
  // Only the corner (1,1) of the triangle x + y <= 2 reaches the box [1,2]^2.
  const Aabbf corner = clipped_bounds(t, Aabbf{{1, 1, -1}, {2, 2, 1}});
  EXPECT_EQ(corner.lo, (Vec3f{1, 1, 0}));
  EXPECT_EQ(corner.hi, (Vec3f{1, 1, 0}));
}

}  // namespace
}  // namespace lvbrt
