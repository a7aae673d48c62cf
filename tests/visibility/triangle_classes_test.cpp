// compute_triangle_classes' progress reports: they reach every triangle and leave the classes
// as they are without them.

#include "lvbrt/visibility/triangle_classes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>

#include "lvbrt/scene/builtin_scenes.h"
#include "lvbrt/scene/scene.h"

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
