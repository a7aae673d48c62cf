// compute_triangle_classes: progress reports reach every triangle and leave the classes as
// they are; the table does not depend on the thread count; uniform blocks are merged.

#include "lvbrt/visibility/triangle_classes.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <mutex>
#include <random>

#include "lvbrt/scene/builtin_scenes.h"
#include "lvbrt/scene/scene.h"
#include "support/random_scene.h"

namespace lvbrt {
namespace {

TEST(TriangleClasses, ProgressCountsEveryTriangleAndChangesNothing) {
  const Scene scene = snapshot(make_builtin_scene("cornell"), 0);
  const KdTree tree = KdTree::build(scene.triangle_vertices());
  std::vector<Vec3f> lights;
  for (const PointLight& l : scene.lights) lights.push_back(Vec3f(l.position));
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
  std::vector<Vec3f> lights;
  for (const PointLight& l : scene.lights) lights.push_back(Vec3f(l.position));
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
