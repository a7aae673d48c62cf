#include "lvbrt/lvb/lvb_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "lvbrt/accel/kdtree_io.h"
#include "lvbrt/base/error.h"

namespace lvbrt {
namespace {

struct Fixture {
  std::vector<TriangleVertices> tris;
  std::vector<Vec3d> lights;
  KdTree tree;
  LvbResult lvb;
};

Fixture make() {
  Fixture f;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    const Vec3f c{u(rng), u(rng), u(rng)};
    f.tris.push_back({c, c + Vec3f{0.1f * u(rng), 0.1f, 0}, c + Vec3f{0, 0.1f * u(rng), 0.1f}});
  }
  f.lights = {{0, 3, 0}, {2, 2, 2}, {0.1, 0.2, 0.3}};
  f.tree = KdTree::build(f.tris);
  f.lvb = compute_lvb(f.tree, f.lights, {LvbBounds::kTight, LvbMethod::kHierarchical});
  return f;
}

std::string temp_file(const char* name) { return ::testing::TempDir() + name; }

void save(const Fixture& f, const std::string& path) {
  save_lvb(path, LvbFile{"test scene", triangles_fingerprint(f.tris), f.lights, LvbBounds::kTight, f.tree, f.lvb.table});
}

std::string load_error(const std::string& path, const Fixture& f, std::span<const TriangleVertices> tris,
                       std::span<const Vec3d> lights) {
  (void)f;
  try {
    load_lvb(path, tris, lights);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LvbFile, RoundTripKeepsTreeAndBits) {
  const Fixture f = make();
  const std::string path = temp_file("roundtrip.lvb");
  save(f, path);
  const LvbFile back = load_lvb(path, f.tris, f.lights);
  EXPECT_EQ(back.scene, "test scene");
  EXPECT_EQ(back.bounds, LvbBounds::kTight);
  EXPECT_EQ(back.table, f.lvb.table);
  ASSERT_EQ(back.tree.nodes().size(), f.tree.nodes().size());
  for (std::size_t i = 0; i < f.tree.nodes().size(); ++i) {
    EXPECT_EQ(back.tree.nodes()[i].word0, f.tree.nodes()[i].word0);
    EXPECT_EQ(back.tree.nodes()[i].word1, f.tree.nodes()[i].word1);
  }
  EXPECT_EQ(back.tree.triangle_indices(), f.tree.triangle_indices());
  EXPECT_EQ(back.tree.config(), f.tree.config());
  // The loaded tree answers queries like the original.
  Ray r;
  r.org = {0, 0, -3};
  r.dir = {0.01f, 0.02f, 1};
  EXPECT_EQ(back.tree.intersect(r).triangle, f.tree.intersect(r).triangle);
  EXPECT_EQ(back.tree.intersect(r).leaf, f.tree.intersect(r).leaf);
}

TEST(LvbFile, MismatchedFilesAreRefusedWithAClearMessage) {
  const Fixture f = make();
  const std::string path = temp_file("mismatch.lvb");
  save(f, path);
  auto other = f.tris;
  other[5].a.x += 0.5f;
  EXPECT_EQ(load_error(path, f, other, f.lights),
            path + ": made for other geometry (scene 'test scene'); recompute it with 'lvbrt lvb --save'");
  const std::vector<Vec3d> fewer(f.lights.begin(), f.lights.begin() + 2);
  EXPECT_EQ(load_error(path, f, f.tris, fewer), path + ": made for 3 lights, the scene has 2");
  auto moved = f.lights;
  moved[1].y += 1;
  EXPECT_EQ(load_error(path, f, f.tris, moved), path + ": light 1 has moved since the file was made");
}

TEST(LvbFile, DamagedFilesAreRefused) {
  const Fixture f = make();
  const std::string path = temp_file("damaged.lvb");
  save(f, path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::string cut = temp_file("cut.lvb");
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  EXPECT_EQ(load_error(cut, f, f.tris, f.lights), cut + ": truncated file");
  const std::string junk = temp_file("junk.lvb");
  std::ofstream(junk, std::ios::binary) << "definitely not an LVB file";
  EXPECT_EQ(load_error(junk, f, f.tris, f.lights), junk + ": not an lvbrt LVB file");
  EXPECT_EQ(load_error(temp_file("missing.lvb"), f, f.tris, f.lights), temp_file("missing.lvb") + ": cannot read file");
  // A file of an older layout (version 1: KdTreeConfig without depth_base) is refused, not misread.
  std::string old_version = bytes;
  const std::uint32_t one = 1;
  std::memcpy(old_version.data() + 8, &one, sizeof one);  // after the 8-byte magic
  const std::string v1 = temp_file("v1.lvb");
  std::ofstream(v1, std::ios::binary).write(old_version.data(), static_cast<std::streamsize>(old_version.size()));
  EXPECT_EQ(load_error(v1, f, f.tris, f.lights), v1 + ": unsupported LVB file version");
}

}  // namespace
}  // namespace lvbrt
