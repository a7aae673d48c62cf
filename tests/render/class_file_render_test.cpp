// Rendering with classes loaded from a class file (visibility/class_file.h) gives the image and
// the decisions of rendering with the classes computed in place.

#include <gtest/gtest.h>

#include "lvbrt/render/renderer.h"
#include "lvbrt/scene/builtin_scenes.h"
#include "lvbrt/visibility/class_file.h"

namespace lvbrt {
namespace {

TEST(ClassFileRender, LoadedClassesRenderLikeComputedOnes) {
  Scene scene = snapshot(make_builtin_scene("cornell"), 0);
  scene.camera.width = 48;
  scene.camera.height = 36;
  const KdTree tree = KdTree::build(scene.triangle_vertices());
  const std::vector<Vec3f> lights = scene.light_positions_float();
  ClassOptions options;
  options.max_depth = 2;
  const ClassResult computed = compute_triangle_classes(tree, lights, options);
  const std::string path = ::testing::TempDir() + "cornell.classes";
  save_classes(path, make_class_file(scene.source, tree, lights, options, computed.table));
  const ClassFile loaded = load_classes(path, KdTree::build(scene.triangle_vertices()), lights);
  ASSERT_TRUE(loaded.table == computed.table);

  RenderOptions render_options;
  render_options.max_depth = 2;
  const ClassShadowPolicy with_computed(computed.table, &tree), with_loaded(loaded.table, &tree);
  const RenderResult a = render(scene, tree, render_options, with_computed);
  const RenderResult b = render(scene, tree, render_options, with_loaded);
  EXPECT_EQ(a.image.pixels, b.image.pixels);
  const auto ca = with_computed.counts(), cb = with_loaded.counts();
  ASSERT_EQ(ca.size(), cb.size());
  std::uint64_t decided = 0;
  for (std::size_t l = 0; l < ca.size(); ++l) {
    EXPECT_EQ(ca[l].decided_lit, cb[l].decided_lit);
    EXPECT_EQ(ca[l].decided_shadowed, cb[l].decided_shadowed);
    EXPECT_EQ(ca[l].traced, cb[l].traced);
    EXPECT_EQ(cb[l].wrong_lit + cb[l].wrong_shadowed, 0u);
    decided += cb[l].decided_lit + cb[l].decided_shadowed;
  }
  EXPECT_GT(decided, 0u);
}

}  // namespace
}  // namespace lvbrt
