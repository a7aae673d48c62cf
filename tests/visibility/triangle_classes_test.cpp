// compute_triangle_classes: progress reports reach every triangle and leave the classes as
// they are; the table does not depend on the thread count; uniform blocks are merged; the
// table equals a brute-force classification against every triangle (no kd-tree gathering,
// no blocker hint, no early exits).

#include "lvbrt/visibility/triangle_classes.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <random>

#include "lvbrt/scene/builtin_scenes.h"
#include "lvbrt/scene/scene.h"
#include "lvbrt/visibility/shadow_shaft.h"
#include "support/random_scene.h"

namespace lvbrt {
namespace {

TEST(TriangleClasses, ProgressCountsEveryTriangleAndChangesNothing) {
  const Scene scene = snapshot(make_builtin_scene("cornell"), 0);
  const KdTree tree = KdTree::build(scene.triangle_vertices());
  const std::vector<Vec3f> lights = scene.light_positions_float();
  ClassOptions options;
  options.max_depth = 1;
  std::mutex mutex;
  std::size_t calls = 0, most = 0, total = 0;
  const ClassResult with = compute_triangle_classes(tree, lights, options, [&](std::size_t done, std::size_t all) {
    const std::lock_guard lock(mutex);
    ++calls;
    most = std::max(most, done);
    total = all;
  });
  const std::size_t n = tree.triangles().size();
  EXPECT_EQ(calls, (n + 255) / 256) << "one report per chunk of 256 triangles";
  EXPECT_EQ(most, n);
  EXPECT_EQ(total, n);
  EXPECT_TRUE(with.table == compute_triangle_classes(tree, lights, options).table);
}

}  // namespace
}  // namespace lvbrt

namespace lvbrt {
namespace {

TEST(TriangleClasses, TheTableDoesNotDependOnTheThreadsAndStoresNoUniformBlocks) {
  std::mt19937_64 rng(3);
  const Scene scene = testing::random_scene(rng);
  const KdTree tree = KdTree::build(scene.triangle_vertices());
  const std::vector<Vec3f> lights = scene.light_positions_float();
  ClassOptions options;
  options.max_depth = 3;
  const ClassResult many = compute_triangle_classes(tree, lights, options);
  ClassResult one;
  tbb::task_arena(1).execute([&] { one = compute_triangle_classes(tree, lights, options); });
  EXPECT_TRUE(many.table == one.table);
  // Four children of one class are stored as that class (merged), never as a block.
  const std::vector<std::uint32_t>& nodes = many.table.nodes();
  ASSERT_EQ(nodes.size() % 4, 0u);
  std::uint64_t splits = 0, merged = 0;
  for (const LightClassStats& s : many.lights) splits += s.splits, merged += s.merged;
  EXPECT_EQ(nodes.size() / 4, splits);
  EXPECT_GT(splits, 0u);
  EXPECT_GT(merged, 0u);
  for (std::size_t b = 0; b < nodes.size(); b += 4) {
    const bool uniform = !ClassTable::is_split(nodes[b]) && nodes[b] == nodes[b + 1] && nodes[b] == nodes[b + 2] &&
                         nodes[b] == nodes[b + 3];
    EXPECT_FALSE(uniform) << "block " << b / 4;
  }
}

}  // namespace
}  // namespace lvbrt

namespace lvbrt {
namespace {

using Corners = std::array<Vec3d, 3>;

// The classes by definition: SHADOWED if any triangle blocks the part's shaft, LIT if every
// triangle misses it, otherwise split (to the depth limit) with four equal children merged.
struct BruteForce {
  const std::vector<TriangleVertices>& all;
  int max_depth;

  // A class (0-2) or -1 for a split, with the children's results in `children`.
  struct Node {
    int cls = -1;
    std::vector<Node> children;
  };

  Node classify(const TriangleVertices& t, const Corners& part, const Vec3f& light, int depth) const {
    const std::optional<ShadowShaft> w = make_shadow_shaft(t, part, light);
    if (!w) return {int(ShadowClass::kTest), {}};
    bool all_miss = true;
    for (const TriangleVertices& s : all) {
      if (shaft_blocked_by(*w, s)) return {int(ShadowClass::kShadowed), {}};
      all_miss = all_miss && shaft_misses(*w, s);
    }
    if (all_miss) return {int(ShadowClass::kLit), {}};
    if (depth == max_depth) return {int(ShadowClass::kTest), {}};
    const auto mid = [](const Vec3d& a, const Vec3d& b) { return (a + b) * 0.5; };
    const Vec3d m01 = mid(part[0], part[1]), m12 = mid(part[1], part[2]), m02 = mid(part[0], part[2]);
    const std::array<Corners, 4> parts{{{part[0], m01, m02}, {m01, part[1], m12}, {m02, m12, part[2]}, {m12, m02, m01}}};
    Node n;
    for (const Corners& p : parts) n.children.push_back(classify(t, p, light, depth + 1));
    const auto& c = n.children;
    if (c[0].cls >= 0 && c[0].cls == c[1].cls && c[0].cls == c[2].cls && c[0].cls == c[3].cls) return {c[0].cls, {}};
    return n;
  }
};

void expect_same(const ClassTable& table, std::uint32_t entry, const BruteForce::Node& want, const std::string& where) {
  if (want.cls >= 0) {
    ASSERT_FALSE(ClassTable::is_split(entry)) << where;
    EXPECT_EQ(int(ClassTable::class_of(entry)), want.cls) << where;
    return;
  }
  ASSERT_TRUE(ClassTable::is_split(entry)) << where;
  for (int k = 0; k < 4; ++k)
    expect_same(table, table.nodes()[4 * std::size_t(ClassTable::block_of(entry)) + k], want.children[k],
                where + "/" + std::to_string(k));
}

TEST(TriangleClasses, EqualABruteForceClassificationAgainstEveryTriangle) {
  std::uint64_t counts[3] = {}, splits = 0;
  for (std::uint64_t seed = 11; seed < 41; ++seed) {
    std::mt19937_64 rng(seed);
    const Scene scene = testing::random_scene(rng);
    const KdTree tree = KdTree::build(scene.triangle_vertices());
    const std::vector<Vec3f> lights = scene.light_positions_float();
    ClassOptions options;
    options.max_depth = 2;
    const ClassResult r = compute_triangle_classes(tree, lights, options);
    const BruteForce brute{tree.triangles(), options.max_depth};
    const std::size_t n = tree.triangles().size();
    for (std::size_t l = 0; l < lights.size(); ++l)
      for (std::size_t t = 0; t < n; ++t) {
        const TriangleVertices& tri = tree.triangles()[t];
        const BruteForce::Node want = brute.classify(tri, {Vec3d(tri.a), Vec3d(tri.b), Vec3d(tri.c)}, lights[l], 0);
        expect_same(r.table, r.table.roots()[l * n + t], want,
                    "seed " + std::to_string(seed) + " light " + std::to_string(l) + " triangle " + std::to_string(t));
        if (want.cls >= 0)
          ++counts[want.cls];
        else
          ++splits;
      }
  }
  EXPECT_GT(counts[int(ShadowClass::kLit)], 0u);
  EXPECT_GT(counts[int(ShadowClass::kShadowed)], 0u);
  EXPECT_GT(counts[int(ShadowClass::kTest)], 0u);
  EXPECT_GT(splits, 0u);
  std::printf("%llu lit, %llu shadowed, %llu test, %llu split triangles\n", (unsigned long long)counts[0],
              (unsigned long long)counts[1], (unsigned long long)counts[2], (unsigned long long)splits);
}

}  // namespace
}  // namespace lvbrt
