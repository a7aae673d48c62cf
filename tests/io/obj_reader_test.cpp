#include "lvbrt/io/obj_reader.h"

#include <gtest/gtest.h>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/scene/scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

TEST(ObjReader, MaterialsTexturesAndFanTriangulation) {
  Diagnostics diag;
  const SceneDescription d = load_scene(testing::test_data("good/obj/two_materials.obj").string(), {}, diag);
  // quad -> 2 triangles, pentagon -> 3, and one zero-area triangle dropped.
  EXPECT_EQ(d.stats.triangles_in_files, 6u);
  EXPECT_EQ(d.stats.zero_area_dropped, 1u);
  ASSERT_EQ(d.meshes.size(), 2u);
  const MeshSource& quad = d.meshes[0];
  const MeshSource& pentagon = d.meshes[1];
  EXPECT_EQ(quad.triangles.size(), 2u);
  EXPECT_EQ(pentagon.triangles.size(), 3u);
  const Material& red = d.materials[quad.material];
  EXPECT_EQ(red.diffuse, (Rgb{0.8f, 0.1f, 0.1f}));
  EXPECT_EQ(red.ambient, (Rgb{0.1f, 0, 0}));
  EXPECT_FLOAT_EQ(red.shininess, 32);
  const Material& glass = d.materials[pentagon.material];
  EXPECT_NEAR(glass.transmittance, 0.9f, 1e-6);
  EXPECT_FLOAT_EQ(glass.ior, 1.5f);
  // The red quad is textured with the P3 checker; normals given as (0,0,2) are normalized.
  ASSERT_NE(quad.texture, kNoIndex);
  const Texture& tex = *d.textures[quad.texture];
  EXPECT_EQ(tex.width, 2);
  EXPECT_EQ(tex.rgb, (std::vector<std::uint8_t>{255, 255, 255, 0, 0, 0, 0, 0, 0, 255, 255, 255}));
  EXPECT_EQ(quad.normals[quad.triangles[0].n[0]], (Vec3d{0, 0, 1}));
  EXPECT_EQ(pentagon.triangles[0].n[0], kNoIndex);
  EXPECT_EQ(pentagon.texture, kNoIndex);
  // Mesh-only files get a framing camera and the default three-light rig.
  EXPECT_TRUE(d.has_view);
  EXPECT_EQ(d.lights.size(), 3u);
}

TEST(ObjReader, MissingFileIsAnInputError) {
  Diagnostics diag;
  EXPECT_THROW(load_scene("/no/such/file.obj", {}, diag), InputError);
}

TEST(SceneLoader, CommandLineLightsReplaceTheDefaultRig) {
  Diagnostics diag;
  LoadOptions options;
  options.extra_lights.push_back(PointLight{{1, 2, 3}, Rgb{1, 1, 1}, ""});
  const SceneDescription d = load_scene(testing::test_data("good/obj/two_materials.obj").string(), options, diag);
  ASSERT_EQ(d.lights.size(), 1u);
  EXPECT_EQ(d.lights[0].light.position, (Vec3d{1, 2, 3}));
}

TEST(SceneLoader, FramedCameraSeesTheWholeMesh) {
  Diagnostics diag;
  const SceneDescription d = load_scene(testing::test_data("good/obj/two_materials.obj").string(), {}, diag);
  const Scene s = snapshot(d, 0);
  const Camera& c = s.camera;
  const Vec3d w = normalize(c.at - c.from);
  const Vec3d u = normalize(cross(w, c.up));
  const Vec3d v = cross(u, w);
  const double tan_y = std::tan(0.5 * c.fov_y_deg * 3.14159265358979323846 / 180);
  const double tan_x = tan_y * c.width / c.height;
  for (const Vec3f& pf : s.positions) {
    const Vec3d p = Vec3d(pf) - c.from;
    const double depth = dot(p, w);
    ASSERT_GT(depth, c.hither);
    EXPECT_LE(std::abs(dot(p, u)) / depth, tan_x);
    EXPECT_LE(std::abs(dot(p, v)) / depth, tan_y);
  }
}

TEST(SceneLoader, UnknownExtensionNamesTheFormats) {
  Diagnostics diag;
  try {
    load_scene("scene.xyz", {}, diag);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "scene.xyz: unknown scene format '.xyz' (supported: builtin:NAME (city, cornell), .aff/.nff "
              "(BART), .ply, .obj)");
  }
}

}  // namespace
}  // namespace lvbrt
