#include "lvbrt/io/obj_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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

// --- Malformed input: every error names the file and the statement's line. ----------------

struct BadObj {
  const char* file;
  int line;
  const char* message;
};

const BadObj kBadObjs[] = {
    {"obj_nan.obj", 3, "non-finite number 'nan'"},
    {"obj_inf.obj", 3, "non-finite number 'inf'"},
    {"obj_bad_number.obj", 2, "expected a number, found 'x'"},
    {"obj_too_few_coordinates.obj", 1, "'v': expected x y z [w] [r g b], found 2 values"},
    {"obj_index_out_of_range.obj", 5, "'f': vertex index 4 out of range (3 defined so far)"},
    {"obj_relative_out_of_range.obj", 4, "'f': vertex index -4 out of range (3 defined so far)"},
    {"obj_zero_index.obj", 4, "'f': vertex index 0 (OBJ indices start at 1)"},
    {"obj_normal_index_out_of_range.obj", 5, "'f': normal index 2 out of range (1 defined so far)"},
    {"obj_bad_corner.obj", 4, "'f': bad vertex '1/1/1/1' (expected v, v/vt, v//vn or v/vt/vn)"},
    {"obj_two_vertex_face.obj", 3, "'f': a face needs at least 3 vertices, found 2"},
    {"obj_unknown_statement.obj", 4, "unknown statement 'frobnicate'"},
};

TEST(ObjBadInput, EveryCorpusFileGivesItsExactMessageAndLine) {
  for (const BadObj& c : kBadObjs) {
    SCOPED_TRACE(c.file);
    const std::string path = testing::test_data(std::string("bad/") + c.file).string();
    Diagnostics diag;
    try {
      load_scene(path, {}, diag);
      FAIL() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.loc().file, path);
      EXPECT_EQ(e.loc().line, c.line);
      EXPECT_EQ(e.message(), c.message);
    }
  }
}

TEST(ObjBadInput, BinaryJunkIsAnErrorWithItsBytesEscaped) {
  Diagnostics diag;
  LoadOptions options;
  const std::string junk("\x7f" "ELF\x02\x01\x01\x00\x00\n\xff\xfe", 12);
  SceneDescription scene;
  try {
    parse_obj(junk, "junk.obj", ".", options, scene, diag);
    FAIL() << "junk loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "junk.obj:1: unknown statement '\\x7fELF\\x02\\x01\\x01\\x00\\x00'");
  }
}

TEST(ObjBadInput, OnlyRegularFilesAreRead) {
  // /dev/zero used to be read until memory ran out, a FIFO blocked, a directory read as empty.
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("lvbrt_obj_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "d.obj");
  std::filesystem::create_symlink("/dev/zero", dir / "zero.obj");
  ASSERT_EQ(::mkfifo((dir / "pipe.obj").c_str(), 0600), 0);
  for (const char* name : {"d.obj", "zero.obj", "pipe.obj"}) {
    SCOPED_TRACE(name);
    Diagnostics diag;
    const std::string path = (dir / name).string();
    try {
      load_scene(path, {}, diag);
      FAIL() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.loc().file, path);
      EXPECT_EQ(e.message(), name == std::string("d.obj") ? "is a directory" : "not a regular file");
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(ObjReader, AFileWithoutFacesWarns) {
  for (const std::string text : {"", "# nothing\n", "v 0 0 0\nv 1 0 0\n"}) {
    Diagnostics diag;
    SceneDescription scene;
    parse_obj(text, "empty.obj", ".", {}, scene, diag);
    EXPECT_TRUE(scene.meshes.empty());
    EXPECT_EQ(diag.count("obj-no-faces"), 1u) << text;
  }
}

TEST(ObjReader, RelativeIndicesContinuedLinesAndCrlf) {
  Diagnostics diag;
  const SceneDescription d = load_scene(testing::test_data("good/obj/relative_indices.obj").string(), {}, diag);
  ASSERT_EQ(d.meshes.size(), 1u);
  const MeshSource& m = d.meshes[0];
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.positions[m.triangles[1].v[2]], (Vec3d{0, 1, 0}));
  EXPECT_EQ(m.loc.line, 7);  // its first face
  EXPECT_TRUE(diag.empty());
}

TEST(ObjReader, EachMeshHoldsOnlyTheVerticesItUses) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nv 5 6 5\nvn 0 0 0\n"
      "g a\nf 1 2 3\ng b\nf 4//1 5//1 6//1\n";
  Diagnostics diag;
  SceneDescription scene;
  parse_obj(text, "two.obj", ".", {}, scene, diag);
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[0].positions, (std::vector<Vec3d>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(scene.meshes[1].positions, (std::vector<Vec3d>{{5, 5, 5}, {6, 5, 5}, {5, 6, 5}}));
  // A zero normal is warned about, and its triangles fall back to the geometric normal.
  EXPECT_EQ(diag.count("zero-normal"), 1u);
  EXPECT_EQ(scene.meshes[1].triangles[0].n[0], kNoIndex);
}

TEST(ObjReader, MissingLibrariesAndMaterialsWarn) {
  const std::string text = "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
  Diagnostics diag;
  SceneDescription scene;
  parse_obj(text, "m.obj", testing::test_data("good/obj"), {}, scene, diag);
  EXPECT_EQ(diag.count("missing-mtl:nowhere.mtl"), 1u);
  EXPECT_EQ(diag.count("obj-unknown-material"), 1u);
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.materials[scene.meshes[0].material], Material{});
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
