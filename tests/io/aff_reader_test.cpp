#include "lvbrt/io/aff_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lvbrt/io/scene_loader.h"
#include "lvbrt/scene/scene.h"
#include "support/test_scenes.h"

namespace lvbrt {
namespace {

constexpr const char* kView =
    "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0.01\nresolution 64 48\n";

SceneDescription parse(const std::string& body, Diagnostics* diag = nullptr) {
  Diagnostics local;
  LoadOptions options;
  options.allow_includes = false;
  return read_aff_text(std::string(kView) + body, "test.aff", options, diag ? *diag : local);
}

void expect_near(const Vec3f& a, const Vec3d& b, double tol = 1e-5) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// --- Malformed-input corpus: every file gives exactly this line and message. ---------------

struct BadCase {
  const char* file;
  int line;
  const char* message;
};

const BadCase kBadCases[] = {
    {"aff_truncated_mesh.aff", 10, "unexpected end of file in 'm' (vertex count 3 exceeds the data that follows)"},
    {"aff_truncated_polygon.aff", 9, "unexpected end of file in 'p' (vertex count 3 exceeds the data that follows)"},
    {"aff_not_a_number.aff", 8, "'l': expected a number (light position), found 'abc'"},
    {"aff_nonfinite.aff", 8, "'s': number out of range '1e999'"},
    {"aff_nan.aff", 8, "'b': non-finite number 'nan'"},
    {"aff_too_few_vertices.aff", 13, "'m': expected a number (vertex coordinate), found 'triangles'"},
    {"aff_too_many_vertices.aff", 12, "'m': expected 'triangles', found '0'"},
    {"aff_index_out_of_range.aff", 15, "'m': vertex index 3 out of range (0..2) in triangle 1"},
    {"aff_negative_index.aff", 14, "'m': vertex index -1 out of range (0..2) in triangle 0"},
    {"aff_normal_index_out_of_range.aff", 16, "'m': normal index 1 out of range (0..0) in triangle 0"},
    {"aff_texcoord_index_out_of_range.aff", 17,
     "'m': texture coordinate index 2 out of range (0..1) in triangle 0"},
    {"aff_polygon_two_vertices.aff", 8, "'p': a polygon needs at least 3 vertices, got 2"},
    {"aff_k_too_few_keys.aff", 11, "'k spin': 'rot' needs at least 4 keys, got 3"},
    {"aff_tpa_no_keys.aff", 8, "'tpa': needs at least 1 key, got 0"},
    {"aff_tpa_decreasing.aff", 10, "'tpa': key times must increase"},
    {"aff_missing_include.aff", 8, "cannot read include 'does_not_exist.aff': no such file"},
    {"aff_unmatched_brace.aff", 10, "unmatched '}'"},
    {"aff_open_block.aff", 9, "end of file with 1 open block (innermost opened at line 8)"},
    {"aff_stray_open_brace.aff", 8, "'{' must follow 'x', 'xs' or 'k'"},
    {"aff_xs_without_brace.aff", 9, "'xs': expected '{', found 's'"},
    {"aff_unknown_command.aff", 8, "unknown command 'sphere'"},
    {"aff_unknown_key_type.aff", 9,
     "'k thing': unknown key type 'wobble' (expected transl, rot, scale or visibility)"},
    {"aff_repeated_key_type.aff", 11, "'k thing': 'visibility' given twice"},
    {"aff_view_out_of_order.aff", 3, "'v': expected 'at', found 'up'"},
    {"aff_view_missing_keyword.aff", 6, "'v': expected 'hither', found 'resolution'"},
    {"aff_missing_view.aff", 0, "no 'v' (view) command"},
    {"aff_light_two_colour_values.aff", 9, "'l': a light colour needs 3 numbers, found 2"},
    {"aff_zero_axis.aff", 8, "'xs': zero rotation axis with a non-zero angle"},
    {"aff_integer_expected.aff", 9, "'m': expected an integer (vertex count), found '3.5'"},
    {"aff_negative_count.aff", 8, "'p': negative vertex count -3"},
    {"aff_huge_count.aff", 10,
     "unexpected end of file in 'm' (vertex count 4000000000 exceeds the data that follows)"},
    {"aff_visibility_flag.aff", 10, "'k thing': visibility flag must be 0 or 1, found 2"},
};

TEST(AffBadInput, EveryCorpusFileGivesItsExactMessageAndLine) {
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.file);
    const auto path = testing::test_data(std::string("bad/") + c.file);
    ASSERT_TRUE(std::filesystem::exists(path));
    Diagnostics diag;
    try {
      read_aff(path, LoadOptions{}, diag);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.message(), c.message);
      EXPECT_EQ(e.loc().line, c.line);
      EXPECT_EQ(std::filesystem::path(e.loc().file).filename(), c.file);
    }
  }
}

TEST(AffBadInput, ErrorsInsideIncludesNameTheIncludedFile) {
  struct IncludeCase {
    const char* top;
    const char* file;
    int line;
    const char* message;
  } cases[] = {
      {"aff_cycle_a.aff", "aff_cycle_b.inc", 1, "include cycle: aff_cycle_a.aff -> aff_cycle_b.inc -> aff_cycle_a.aff"},
      {"aff_brace_in_include.aff", "aff_brace_close.inc", 2,
       "'}' closes a block opened in another file (braces must balance per file)"},
      {"aff_bad_texture_magic.aff", "aff_bad_texture_magic.aff", 8, ""},
      {"aff_bad_texture_maxval.aff", "aff_bad_texture_maxval.aff", 8, ""},
      {"aff_short_texture.aff", "aff_short_texture.aff", 8, ""},
  };
  for (const IncludeCase& c : cases) {
    SCOPED_TRACE(c.top);
    Diagnostics diag;
    try {
      read_aff(testing::test_data(std::string("bad/") + c.top), LoadOptions{}, diag);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::filesystem::path(e.loc().file).filename(), c.file);
      EXPECT_EQ(e.loc().line, c.line);
      if (*c.message) {
        EXPECT_EQ(e.message(), c.message);
      }
    }
  }
}

TEST(AffBadInput, TextureErrorsNameBothFiles) {
  const std::pair<const char*, const char*> cases[] = {
      {"aff_bad_texture_magic.aff", "bad_texture_magic.ppm:1: not a PPM image (expected magic 'P6' or 'P3')"},
      {"aff_bad_texture_maxval.aff", "bad_texture_maxval.ppm:3: unsupported maximum colour value 65535 (P6 needs 255)"},
      {"aff_short_texture.aff", "short_texture.ppm:4: too little pixel data: expected 48 bytes, found 6"},
  };
  for (const auto& [file, tail] : cases) {
    SCOPED_TRACE(file);
    Diagnostics diag;
    try {
      read_aff(testing::test_data(std::string("bad/") + file), LoadOptions{}, diag);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string msg = e.message();
      EXPECT_TRUE(msg.ends_with(tail)) << msg;
      EXPECT_TRUE(msg.starts_with("texture '")) << msg;
    }
  }
}

TEST(AffBadInput, InMemoryErrorsCarryTheLine) {
  try {
    parse("\n\nm\nvertices 1\n0 0 x\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().line, 12);
    EXPECT_EQ(e.message(), "'m': expected a number (vertex coordinate), found 'x'");
  }
}

// --- Lexical rules ----------------------------------------------------------------------------

TEST(AffBadInput, BinaryJunkIsQuotedWithItsBytesEscaped) {
  Diagnostics diag;
  LoadOptions options;
  options.allow_includes = false;
  try {
    read_aff_text(std::string("\x7f" "ELF\x02\x01\x01\x00 \xff", 10), "junk.aff", options, diag);
    FAIL() << "junk loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "junk.aff:1: unknown command '\\x7fELF\\x02\\x01\\x01\\x00'");
  }
}

TEST(AffLexing, CommentsAnywhereCrlfAndBracesSplitOff) {
  Diagnostics diag;
  const SceneDescription d = parse(
      "# comment\r\nl 1 2 3 % trailing\r\nxs 1 1 1 0 1 0 0 0 0 0{p 3 0 0 0 1 0 0 # mid\r\n0 1 0}\r\n"
      "fm 1 1 1 1 1 1 0 0 0 1 0 1 % \xe9 latin-1 byte\n",
      &diag);
  ASSERT_EQ(d.lights.size(), 1u);
  EXPECT_EQ(d.lights[0].light.position, (Vec3d{1, 2, 3}));
  EXPECT_EQ(d.lights[0].light.color, (Rgb{1, 1, 1}));
  ASSERT_EQ(d.meshes.size(), 1u);
  EXPECT_EQ(d.meshes[0].triangles.size(), 1u);
  EXPECT_EQ(d.nodes.size(), 1u);
  EXPECT_EQ(diag.count("high-byte-comment"), 1u);
}

TEST(AffLexing, ExponentsAndSignsParse) {
  const SceneDescription d = parse("l 1.0E-5 -4.9E-5 +2 0.5 .25 1.\n");
  EXPECT_EQ(d.lights[0].light.position, (Vec3d{1.0e-5, -4.9e-5, 2}));
  EXPECT_EQ(d.lights[0].light.color, (Rgb{0.5f, 0.25f, 1.0f}));
}

// --- Commands -------------------------------------------------------------------------------

TEST(AffCommands, ViewBackgroundAmbientFrames) {
  const SceneDescription d = parse("b 0.1 0.2 0.3\nam 2.5 2.5 2.5\na 0 20 801\n");
  EXPECT_TRUE(d.has_view);
  EXPECT_EQ(d.camera.from, (Vec3d{0, 0, 5}));
  EXPECT_EQ(d.camera.width, 64);
  EXPECT_EQ(d.camera.height, 48);
  EXPECT_DOUBLE_EQ(d.camera.fov_y_deg, 45);
  EXPECT_DOUBLE_EQ(d.camera.hither, 0.01);
  EXPECT_EQ(d.background, (Rgb{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(d.ambient, (Rgb{2.5f, 2.5f, 2.5f}));
  ASSERT_TRUE(d.frame_range);
  EXPECT_DOUBLE_EQ(d.frame_range->frame_time(400), 10.0);
}

TEST(AffCommands, DefaultsAndTinyHitherFollowTheReference) {
  Diagnostics diag;
  const SceneDescription d = read_aff_text(
      "v from 0 0 5 at 0 0 0 up 0 1 0 angle 30 hither 0.00001 resolution 8 8\n", "t.aff", {}, diag);
  EXPECT_DOUBLE_EQ(d.camera.hither, 1.0);
  EXPECT_EQ(d.ambient, (Rgb{1, 1, 1}));
  EXPECT_EQ(d.background, (Rgb{0, 0, 0}));
}

TEST(AffCommands, MaterialsAreCurrentStateAndNotScopedByBlocks) {
  // An `fm` inside a block stays in force for siblings after the block (aff-format.md §4.3).
  const SceneDescription d = parse(
      "fm 1 0 0 1 0 0 0 0 0 1 0 1\n"
      "xs 1 1 1 0 1 0 0 0 0 0 { fm 0 1 0 0 1 0 0 0 0 1 0 1 p 3 0 0 0 1 0 0 0 1 0 }\n"
      "p 3 0 0 1 1 0 1 0 1 1\n");
  ASSERT_EQ(d.meshes.size(), 2u);
  EXPECT_EQ(d.meshes[0].material, d.meshes[1].material);
  EXPECT_EQ(d.materials[d.meshes[1].material].diffuse, (Rgb{0, 1, 0}));
}

TEST(AffCommands, NffMaterialMapping) {
  const SceneDescription d = parse("f 1 0.5 0.25 0.8 0.3 20 0.5 1.5\np 3 0 0 0 1 0 0 0 1 0\n");
  const Material& m = d.materials[d.meshes[0].material];
  EXPECT_EQ(m.diffuse, (Rgb{0.8f, 0.4f, 0.2f}));
  EXPECT_EQ(m.ambient, m.diffuse);
  EXPECT_EQ(m.specular, (Rgb{0.3f, 0.3f, 0.3f}));
  EXPECT_FLOAT_EQ(m.shininess, 20);
  EXPECT_FLOAT_EQ(m.transmittance, 0.5f);
  EXPECT_FLOAT_EQ(m.ior, 1.5f);
}

// aff-format.md §3.4: `fm ar ag ab dr dg db sr sg sb shine T ior`, every field distinct.
TEST(AffCommands, FmFieldsInTheFormatsOrder) {
  const SceneDescription d = parse("fm 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 20 0.85 1.55\np 3 0 0 0 1 0 0 0 1 0\n");
  const Material& m = d.materials[d.meshes[0].material];
  EXPECT_EQ(m.ambient, (Rgb{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(m.diffuse, (Rgb{0.4f, 0.5f, 0.6f}));
  EXPECT_EQ(m.specular, (Rgb{0.7f, 0.8f, 0.9f}));
  EXPECT_FLOAT_EQ(m.shininess, 20);
  EXPECT_FLOAT_EQ(m.transmittance, 0.85f);
  EXPECT_FLOAT_EQ(m.ior, 1.55f);
}

TEST(AffCommands, TransmittanceWithoutIorWarnsAndUsesOne) {
  Diagnostics diag;
  const SceneDescription d = parse("fm 0 0 0 1 1 1 0 0 0 1 0.5 0\np 3 0 0 0 1 0 0 0 1 0\n", &diag);
  EXPECT_FLOAT_EQ(d.materials[d.meshes[0].material].ior, 1.0f);
  EXPECT_EQ(diag.count("ior-not-positive"), 1u);
}

TEST(AffCommands, PolygonsFanTriangulateAndZeroAreaTrianglesAreDropped) {
  Diagnostics diag;
  const SceneDescription d = parse(
      "p 5\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n"
      "m\nvertices 4\n0 0 0\n1 0 0\n2 0 0\n0 1 0\ntriangles 2\n0 1 2\n0 1 3\n",
      &diag);
  ASSERT_EQ(d.meshes.size(), 2u);
  EXPECT_EQ(d.meshes[0].triangles.size(), 3u);
  EXPECT_EQ(d.meshes[0].triangles[2].v, (std::array<std::uint32_t, 3>{0, 3, 4}));
  EXPECT_EQ(d.meshes[1].triangles.size(), 1u);  // 0 1 2 is collinear
  EXPECT_EQ(d.stats.triangles_in_files, 5u);
  EXPECT_EQ(d.stats.zero_area_dropped, 1u);
  EXPECT_EQ(diag.count("zero-area-triangle"), 1u);
}

// The zero-area rule looks at the corners rounded to float (docs/DECISIONS.md, AFF reading):
// 0.2000000001 rounds to the float of 0.2, exactly twice that of 0.1, so triangle 0 1 2 is
// collinear after rounding though not in decimal (nor in double); 0.2001 stays apart in float.
TEST(AffCommands, ZeroAreaIsDecidedOnTheCornersRoundedToFloat) {
  Diagnostics diag;
  const SceneDescription d = parse(
      "m\nvertices 4\n0 0 0\n0.1 0.1 0.1\n0.2000000001 0.2 0.2\n0.2001 0.2 0.2\ntriangles 2\n0 1 2\n0 1 3\n", &diag);
  ASSERT_EQ(d.meshes.size(), 1u);
  EXPECT_EQ(d.stats.zero_area_dropped, 1u);
  ASSERT_EQ(d.meshes[0].triangles.size(), 1u);
  EXPECT_EQ(d.meshes[0].triangles[0].v, (std::array<std::uint32_t, 3>{0, 1, 3}));
}

TEST(AffCommands, MeshWithNormalsAndTexcoordsInVNTOrder) {
  Diagnostics diag;
  const SceneDescription d = parse(
      "m\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nnormals 2\n0 0 2\n0 0 0\n"
      "texturecoords 3 missing.ppm\n0 0\n1 0\n0 1\ntriangles 2\n0 1 2  0 0 0  2 1 0\n0 2 1  1 1 1  0 0 0\n",
      &diag);
  const MeshSource& m = d.meshes[0];
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0].t, (std::array<std::uint32_t, 3>{2, 1, 0}));
  EXPECT_EQ(m.normals[0], (Vec3d{0, 0, 1}));  // normalized
  EXPECT_EQ(m.triangles[1].n[0], kNoIndex);   // uses the zero normal: flat shaded
  EXPECT_EQ(m.texture, kNoIndex);             // missing texture: untextured
  EXPECT_EQ(diag.count("unnormalized-normal"), 1u);
  EXPECT_EQ(diag.count("zero-normal"), 1u);
  EXPECT_EQ(diag.count("missing-texture:missing.ppm"), 1u);
}

TEST(AffCommands, SphereAndConeAreTessellatedAtTheConfiguredResolution) {
  Diagnostics diag;
  LoadOptions options;
  options.allow_includes = false;
  options.tessellation = 8;
  const SceneDescription d = read_aff_text(std::string(kView) + "s 1 2 3 0.5\nc 0 0 0 1 0 2 0 0.5\n", "t.aff", options, diag);
  ASSERT_EQ(d.meshes.size(), 2u);
  // 8 slices x 4 stacks minus the degenerate pole triangles; 8 quads for the cone.
  EXPECT_EQ(d.meshes[0].triangles.size(), 8u * 2 * 4 - 2 * 8);
  EXPECT_EQ(d.meshes[1].triangles.size(), 16u);
  for (const Vec3d& p : d.meshes[0].positions) EXPECT_NEAR(length(p - Vec3d{1, 2, 3}), 0.5, 1e-12);
}

TEST(AffCommands, LightsWithAndWithoutColourAndNamedLights) {
  Diagnostics diag;
  const SceneDescription d = parse("l 1 2 3\nla lamp 4 5 6 0.1 0.2 0.3\nxs 1 1 1 0 1 0 0 5 5 5 { l 0 0 0 }\n", &diag);
  ASSERT_EQ(d.lights.size(), 3u);
  EXPECT_EQ(d.lights[1].light.name, "lamp");
  EXPECT_EQ(d.lights[1].light.color, (Rgb{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(d.lights[2].light.position, (Vec3d{0, 0, 0}));  // world coordinates, not transformed
  EXPECT_EQ(diag.count("light-in-block"), 1u);
}

TEST(AffCommands, AnimatedLightFollowsItsTranslationKeys) {
  const SceneDescription d = parse(
      "la lamp 9 9 9\nk lamp { transl 4\n0 0 0 0 0 0 0\n1 1 0 0 0 0 0\n2 2 0 0 0 0 0\n3 3 0 0 0 0 0\n}\n");
  EXPECT_EQ(d.lights_at(1.0)[0].position, (Vec3d{1, 0, 0}));
  EXPECT_EQ(d.lights_at(2.0)[0].position, (Vec3d{2, 0, 0}));
}

// --- Transforms and animation ---------------------------------------------------------------

TEST(AffTransforms, StaticTransformIsTranslateRotateScale) {
  const Scene s = snapshot(parse("xs 2 1 1  0 0 1 90  10 0 0 { p 3 1 0 0 1 1 0 1 0 1 }\n"), 0);
  // (1,0,0): scale -> (2,0,0), rotate 90 about z -> (0,2,0), translate -> (10,2,0).
  expect_near(s.positions[s.triangles[0].v[0]], {10, 2, 0});
}

TEST(AffTransforms, NestedBlocksComposeOuterTimesInner) {
  const Scene s = snapshot(
      parse("xs 1 1 1 0 1 0 0 5 0 0 { xs 3 3 3 0 1 0 0 0 0 0 { p 3 1 0 0 0 1 0 0 0 1 } }\n"), 0);
  expect_near(s.positions[s.triangles[0].v[0]], {8, 0, 0});  // scale first (inner), then move
}

TEST(AffTransforms, NormalsUseTheInverseTransposeUnderNonUniformScale) {
  const double r = 1 / std::sqrt(2.0);
  const Scene s = snapshot(parse("xs 2 1 1 0 1 0 0 0 0 0 {\npp 3\n1 0 0 " + std::to_string(r) + " " +
                                 std::to_string(r) + " 0\n0 1 0 " + std::to_string(r) + " " +
                                 std::to_string(r) + " 0\n0 0 1 " + std::to_string(r) + " " +
                                 std::to_string(r) + " 0\n}\n"),
                           0);
  // The plane x + y = 1 becomes x/2 + y = 1, whose normal is (1/2, 1, 0) normalized.
  const Vec3d expected = normalize(Vec3d{0.5, 1, 0});
  expect_near(s.normals[s.triangles[0].n[0]], expected, 1e-5);
  // The shading normal agrees with the winding of the transformed triangle.
  const Triangle& t = s.triangles[0];
  const Vec3f g = cross(s.positions[t.v[1]] - s.positions[t.v[0]], s.positions[t.v[2]] - s.positions[t.v[0]]);
  EXPECT_GT(dot(g, s.normals[t.n[0]]), 0);
}

TEST(AffTransforms, MirroringTransformKeepsWindingConsistentWithNormals) {
  const Scene s = snapshot(parse("xs -1 1 1 0 1 0 0 0 0 0 {\npp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n}\n"), 0);
  const Triangle& t = s.triangles[0];
  const Vec3f g = cross(s.positions[t.v[1]] - s.positions[t.v[0]], s.positions[t.v[2]] - s.positions[t.v[0]]);
  EXPECT_GT(dot(g, s.normals[t.n[0]]), 0);
  EXPECT_NEAR(s.normals[t.n[0]].z, 1.0f, 1e-6);
}

TEST(AffTransforms, AnimatedBlockUsesItsKeysDefinedLaterAndVisibilityHidesTheSubtree) {
  Diagnostics diag;
  const SceneDescription d = parse(
      "x mover { p 3 0 0 0 1 0 0 0 1 0 }\n"
      "k mover {\n transl 4\n 0 0 0 0 0 0 0\n 1 1 0 0 0 0 0\n 2 2 0 0 0 0 0\n 3 3 0 0 0 0 0\n"
      " visibility 2\n 0 1\n 1.5 0\n}\n",
      &diag);
  const Scene at1 = snapshot(d, 1.0);
  ASSERT_EQ(at1.triangles.size(), 1u);
  expect_near(at1.positions[at1.triangles[0].v[0]], {1, 0, 0});
  const Scene at2 = snapshot(d, 2.0);
  EXPECT_EQ(at2.triangles.size(), 0u);
  EXPECT_EQ(at2.stats.hidden_triangles, 1u);
  EXPECT_TRUE(diag.empty());
}

TEST(AffTransforms, NameWarningsAndLastDefinitionWins) {
  Diagnostics diag;
  const std::string keys = " transl 4\n 0 0 0 0 0 0 0\n 1 X 0 0 0 0 0\n 2 X 0 0 0 0 0\n 3 X 0 0 0 0 0\n";
  std::string first = keys, second = keys;
  for (auto* s : {&first, &second})
    for (std::size_t p; (p = s->find('X')) != std::string::npos;) s->replace(p, 1, s == &first ? "1" : "7");
  const SceneDescription d = parse("x ghost { p 3 0 0 0 1 0 0 0 1 0 }\nx a { }\nk a {\n" + first + "}\nk a {\n" +
                                       second + "}\nk orphan { visibility 1\n0 1\n}\n",
                                   &diag);
  EXPECT_EQ(diag.count("x-without-k"), 1u);
  EXPECT_EQ(diag.count("k-without-x"), 1u);
  EXPECT_EQ(diag.count("k-redefined"), 1u);
  EXPECT_EQ(d.animations[d.find_animation("a")].translation->evaluate(1.0), (Vec3d{7, 0, 0}));
  // The block without keys is the identity.
  const Scene s = snapshot(d, 1.0);
  expect_near(s.positions[s.triangles[0].v[1]], {1, 0, 0});
}

TEST(AffTransforms, RepeatedKeyTimesAndNonUnitAxesAreWarnedNotFatal) {
  Diagnostics diag;
  parse("x r { }\nk r { rot 4\n0 0 2 0 0 0 0 0\n0 0 2 0 10 0 0 0\n1 0 1 0 20 0 0 0\n2 0 1 0 30 0 0 0\n}\n", &diag);
  EXPECT_EQ(diag.count("key-times-not-increasing"), 1u);
  EXPECT_EQ(diag.count("non-unit-axis"), 2u);  // occurrences are counted, printed once
}

TEST(AffTransforms, AnimatedTrianglesInterpolateLinearlyAndClamp) {
  const SceneDescription d = parse(
      "tpa 2\n"
      "0  0 0 0 0 0 1e-5  1 0 0 0 0 1  0 1 0 0 0 1\n"
      "2  2 0 0 0 0 1  3 0 0 0 0 1  2 1 0 0 0 1\n");
  expect_near(snapshot(d, -1).positions[0], {0, 0, 0});
  expect_near(snapshot(d, 1).positions[0], {1, 0, 0});
  expect_near(snapshot(d, 5).positions[0], {2, 0, 0});
  const Scene s = snapshot(d, 1);
  expect_near(s.normals[s.triangles[0].n[0]], {0, 0, 1});  // short normals are normalized
}

TEST(AffCamera, CameraKeysGivePositionAndLookDirection) {
  const SceneDescription d = parse(
      "k camera {\n transl 4\n 0 0 0 0 0 0 0\n 1 1 2 3 0 0 0\n 2 4 5 6 0 0 0\n 3 0 0 0 0 0 0\n"
      " rot 4\n 0 0 1 0 0 0 0 0\n 1 0 1 0 0 0 0 0\n 2 0 1 0 90 0 0 0\n 3 0 1 0 90 0 0 0\n}\n");
  const Camera c1 = d.camera_at(1);
  EXPECT_EQ(c1.from, (Vec3d{1, 2, 3}));
  EXPECT_NEAR(length(c1.at - c1.from - Vec3d{0, 0, -1}), 0, 1e-12);
  const Camera c2 = d.camera_at(2);
  EXPECT_EQ(c2.from, (Vec3d{4, 5, 6}));
  // 90 degrees about +y turns the view direction -z into -x.
  EXPECT_NEAR(length(c2.at - c2.from - Vec3d{-1, 0, 0}), 0, 1e-12);
  EXPECT_NEAR(length(c2.up - Vec3d{0, 1, 0}), 0, 1e-12);
  EXPECT_EQ(c2.width, 64);  // resolution and fov still come from `v`
}

// --- Includes ------------------------------------------------------------------------------

TEST(AffIncludes, TextualIncludesWithDetailLevelsAndCallerMaterial) {
  Diagnostics diag;
  const SceneDescription d = read_aff(testing::test_data("good/include_main.aff"), LoadOptions{}, diag);
  // Three quads at level 0; a level-1 include is skipped until `d 1` raises the detail.
  EXPECT_EQ(d.stats.triangles_in_files, 6u);
  EXPECT_EQ(d.stats.files_read, 3u);
  EXPECT_EQ(d.stats.includes_expanded, 4u);
  // The first quad takes the caller's red; an include that only holds an `fm` turns the
  // following quads green (state changes in includes persist).
  ASSERT_EQ(d.meshes.size(), 2u);  // consecutive polygons with equal state share a mesh
  EXPECT_EQ(d.meshes[0].triangles.size(), 2u);
  EXPECT_EQ(d.materials[d.meshes[0].material].diffuse, (Rgb{1, 0, 0}));
  EXPECT_EQ(d.meshes[1].triangles.size(), 4u);
  EXPECT_EQ(d.materials[d.meshes[1].material].diffuse, (Rgb{0, 1, 0}));
  EXPECT_TRUE(diag.empty());
}

TEST(AffIncludes, DetailOptionEnablesHigherLevels) {
  Diagnostics diag;
  LoadOptions options;
  options.detail_level = 1;
  const SceneDescription d = read_aff(testing::test_data("good/include_main.aff"), options, diag);
  EXPECT_EQ(d.stats.triangles_in_files, 8u);
  EXPECT_EQ(d.stats.includes_expanded, 5u);
}

TEST(AffIncludes, DisabledIncludesAreRefused) {
  try {
    parse("i 0 other.aff\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "includes are disabled ('other.aff')");
  }
}

// --- Shared scenes: exact counts ------------------------------------------------------------

TEST(AffSharedScenes, KitchenCounts) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  Diagnostics diag;
  const SceneDescription d = load_scene(path.string(), LoadOptions{}, diag);
  EXPECT_EQ(d.stats.triangles_in_files, 110561u);
  EXPECT_EQ(d.stats.zero_area_dropped, 41u);
  EXPECT_EQ(d.lights.size(), 6u);
  EXPECT_EQ(d.stats.files_read, 52u);
  EXPECT_EQ(d.stats.includes_expanded, 186u);
  EXPECT_NE(d.camera_animation, kNoIndex);
  // floortiles.ppm, which this copy lacks, is named only inside a comment of windows.aff,
  // so no texture is missing (docs/scenes.md).
  EXPECT_EQ(diag.count("missing-texture:floortiles.ppm"), 0u);
  EXPECT_EQ(d.textures.size(), 8u);
  const Scene s = snapshot(d, 0);
  EXPECT_EQ(s.triangles.size(), 110561u - 41u);
  EXPECT_EQ(s.stats.degenerate_dropped, 0u);
}

TEST(AffSharedScenes, KitchenCameraPoseAtKeyTimes) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen.aff");
  Diagnostics diag;
  const SceneDescription d = load_scene(path.string(), LoadOptions{}, diag);
  struct Pose {
    double t;
    Vec3d from;
    double angle_deg;  // rotation about -y at that key: 0 = looking down -z
  };
  // transl keys at 5.0 and 6.7 (kitchen.aff), rot keys "0 -1 0 -180" and "0 -1 0 -170".
  for (const Pose& p : {Pose{5.0, {3.50, 0.2, 0.1}, -180}, Pose{6.7, {3.50, 0.2, 0.70}, -170}}) {
    SCOPED_TRACE(p.t);
    const Camera c = d.camera_at(p.t);
    EXPECT_NEAR(length(c.from - p.from), 0, 1e-12);
    // A rotation by a about -y is a rotation by -a about +y: (0,0,-1) -> (sin a, 0, -cos a).
    const double a = p.angle_deg * std::numbers::pi / 180;
    const Vec3d dir = c.at - c.from;
    EXPECT_NEAR(length(dir - Vec3d{std::sin(a), 0, -std::cos(a)}), 0, 1e-9);
    EXPECT_NEAR(length(c.up - Vec3d{0, 1, 0}), 0, 1e-9);
  }
  // Before the second key the spline clamps to it (key 0 only shapes the tangent).
  EXPECT_NEAR(length(d.camera_at(-5).from - Vec3d{3.75, 2.3, 3.6}), 0, 1e-12);
  // The path is continuous: a step of 1e-5 s never moves the camera more than 1e-3
  // (its fastest stretch covers about 4 units per second).
  for (double t = 0; t <= 20; t += 0.01) {
    EXPECT_LT(length(d.camera_at(t + 1e-5).from - d.camera_at(t).from), 1e-3) << "t=" << t;
  }
}

// Version 2 of robots_paper.aff (the shared scenes' README): BART's first frame as a fixed view,
// the sun under the sky ceiling and five street lamps; the expected values are the file's text.
TEST(AffSharedScenes, RobotsPaperCounts) {
  LVBRT_REQUIRE_SCENE(path, "bart/robots/robots_paper.aff");
  Diagnostics diag;
  const SceneDescription d = load_scene(path.string(), LoadOptions{}, diag);
  EXPECT_EQ(d.stats.triangles_in_files, 71708u);
  EXPECT_EQ(d.stats.zero_area_dropped, 128u);
  EXPECT_EQ(d.camera_animation, kNoIndex);
  // No camera keys: the camera is the `v` block at any time.
  const Camera c = d.camera_at(17.0);
  EXPECT_EQ(c.from, (Vec3d{-3.5, 2, -203}));
  EXPECT_EQ(c.at, (Vec3d{-3.441188026344123, 2.0987074834135018, -203.99337706057312}));
  EXPECT_EQ(c.up, (Vec3d{-0.005842850726365461, 0.9951164919919823, 0.09853440242352207}));
  EXPECT_DOUBLE_EQ(c.fov_y_deg, 36.869890479389504);
  EXPECT_EQ(c.width, 1920);
  EXPECT_EQ(c.height, 1080);
  const std::vector<PointLight> lights = d.lights_at(0);
  ASSERT_EQ(lights.size(), 6u);
  const Vec3d positions[6] = {{1, 225, 1}, {10.5, 6, -214}, {-10.5, 6, -246}, {10.5, 6, -275}, {-20, 6, -312.8},
                              {0, 8, -365}};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(lights[i].position, positions[i]);
    EXPECT_EQ(lights[i].color, i == 0 ? (Rgb{1, 1, 1}) : (Rgb{0.8f, 0.7f, 0.5f}));
  }
  const Scene s = snapshot(d, 0);
  EXPECT_EQ(s.triangles.size(), 71708u - 128u);
}

// kitchen_paper.aff: kitchen.aff's geometry at 1920x1080 with its first five lights.
TEST(AffSharedScenes, KitchenPaperCounts) {
  LVBRT_REQUIRE_SCENE(path, "bart/kitchen/kitchen_paper.aff");
  LVBRT_REQUIRE_SCENE(full_path, "bart/kitchen/kitchen.aff");
  Diagnostics diag, full_diag;
  const SceneDescription d = load_scene(path.string(), LoadOptions{}, diag);
  const SceneDescription full = load_scene(full_path.string(), LoadOptions{}, full_diag);
  EXPECT_EQ(d.stats.triangles_in_files, 110561u);
  EXPECT_EQ(d.stats.zero_area_dropped, 41u);
  // The same `k camera` path as kitchen.aff (the view at t = 0 is its start), at 1920x1080.
  ASSERT_NE(d.camera_animation, kNoIndex);
  for (double t : {0.0, 5.0, 12.5}) {
    const Camera c = d.camera_at(t), f = full.camera_at(t);
    EXPECT_EQ(c.from, f.from) << t;
    EXPECT_EQ(c.at, f.at) << t;
    EXPECT_EQ(c.up, f.up) << t;
    EXPECT_EQ(c.width, 1920);
    EXPECT_EQ(c.height, 1080);
    EXPECT_EQ(f.width, 800);
  }
  const std::vector<PointLight> lights = d.lights_at(0), all = full.lights_at(0);
  ASSERT_EQ(lights.size(), 5u);
  ASSERT_EQ(all.size(), 6u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(lights[i], all[i]) << i;  // the first five, in file order
  EXPECT_EQ(snapshot(d, 0).positions, snapshot(full, 0).positions);
}

TEST(AffSharedScenes, BunnyAffCounts) {
  LVBRT_REQUIRE_SCENE(path, "stanford-bunny/bunny.aff");
  Diagnostics diag;
  const SceneDescription d = load_scene(path.string(), LoadOptions{}, diag);
  EXPECT_EQ(d.triangle_count(), 69453u);
  EXPECT_EQ(d.stats.zero_area_dropped, 0u);
  EXPECT_EQ(d.lights.size(), 2u);
  EXPECT_TRUE(diag.empty());
}

}  // namespace
}  // namespace lvbrt
