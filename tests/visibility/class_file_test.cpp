// The class file (visibility/class_file.h): a saved table loads back equal, with its identity;
// a file made for other geometry, another kd-tree, other lights is refused with a message
// naming it; every truncation and bit flip is refused; a table whose structure is damaged
// behind a valid checksum (what the fuzz target reaches) is refused too.

#include "lvbrt/visibility/class_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "lvbrt/accel/kdtree_config.h"
#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"
#include "lvbrt/scene/scene.h"
#include "support/random_scene.h"

namespace lvbrt {
namespace {

struct Fixture {
  std::vector<TriangleVertices> tris;
  std::vector<Vec3f> lights;
  KdTree tree;
  ClassOptions options;
  ClassTable table;
};

Fixture make(int depth = 2) {
  std::mt19937_64 rng(7);
  const Scene scene = testing::random_scene(rng);
  Fixture f;
  f.tris = scene.triangle_vertices();
  f.lights = scene.light_positions_float();
  f.tree = KdTree::build(f.tris);
  f.options.max_depth = depth;
  f.options.min_edge = 0.01;
  f.options.max_bytes = 1 << 24;
  f.table = compute_triangle_classes(f.tree, f.lights, f.options).table;
  return f;
}

std::vector<std::uint8_t> encode(const Fixture& f) {
  return encode_classes(make_class_file("test scene", f.tree, f.lights, f.options, f.table));
}

std::string temp_file(const char* name) { return ::testing::TempDir() + name; }

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// The message of the InputError that loading `path` against (tree, lights) throws; "" if none.
std::string load_error(const std::string& path, const KdTree& tree, std::span<const Vec3f> lights) {
  try {
    load_classes(path, tree, lights);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string decode_error(const std::vector<std::uint8_t>& bytes) {
  try {
    decode_classes(bytes, "f.classes");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ClassFile, RoundTripKeepsTheTableAndItsIdentity) {
  const Fixture f = make();
  ASSERT_GT(f.table.nodes().size(), 0u) << "the fixture should split some parts";
  const std::string path = temp_file("roundtrip.classes");
  save_classes(path, make_class_file("test scene", f.tree, f.lights, f.options, f.table));
  const ClassFile back = load_classes(path, f.tree, f.lights);
  EXPECT_EQ(back.scene, "test scene");
  EXPECT_TRUE(back.table == f.table);
  EXPECT_EQ(back.options, f.options);
  ASSERT_EQ(back.lights.size(), f.lights.size());
  for (std::size_t i = 0; i < f.lights.size(); ++i) EXPECT_EQ(back.lights[i], f.lights[i]);
  // Encoding is deterministic: the loaded file encodes to the same bytes.
  EXPECT_EQ(encode_classes(back), encode(f));
}

TEST(ClassFile, FilesMadeForSomethingElseAreRefusedNamingTheFile) {
  const Fixture f = make();
  const std::string path = temp_file("identity.classes");
  save_classes(path, make_class_file("test scene", f.tree, f.lights, f.options, f.table));
  const std::string redo = "; recompute it with 'lvbrt classes --save'";

  auto moved = f.tris;
  moved[5].a.x = std::nextafter(moved[5].a.x, 10.0f);
  EXPECT_EQ(load_error(path, KdTree::build(moved), f.lights),
            path + ": made for other geometry (scene 'test scene', " + std::to_string(f.tris.size()) + " triangles)" +
                redo);
  auto fewer_tris = f.tris;
  fewer_tris.pop_back();
  EXPECT_NE(load_error(path, KdTree::build(fewer_tris), f.lights).find("made for other geometry"), std::string::npos);

  const KdTree other_tree = KdTree::build(f.tris, kdtree_preset("pbrt"));
  ASSERT_NE(other_tree.nodes().size(), f.tree.nodes().size()) << "the pbrt preset should build another tree here";
  EXPECT_EQ(load_error(path, other_tree, f.lights),
            path + ": made for another kd-tree of this geometry (other --kd-preset or --kd-* options)" + redo);
  // The same parameters give the same tree, so a rebuilt tree is accepted.
  EXPECT_EQ(load_error(path, KdTree::build(f.tris, f.tree.config()), f.lights), "");

  ASSERT_GE(f.lights.size(), 1u);
  std::vector<Vec3f> more = f.lights;
  more.push_back({0, 5, 0});
  EXPECT_EQ(load_error(path, f.tree, more),
            path + ": made for " + std::to_string(f.lights.size()) + (f.lights.size() == 1 ? " light" : " lights") +
                ", the scene has " + std::to_string(more.size()) + redo);
  std::vector<Vec3f> nudged = f.lights;
  nudged.back().z = std::nextafter(nudged.back().z, 100.0f);  // one ulp: the shafts' margins assume the exact light
  EXPECT_EQ(load_error(path, f.tree, nudged),
            path + ": made for light " + std::to_string(f.lights.size() - 1) + " at another position" + redo);

  EXPECT_EQ(load_error(temp_file("missing.classes"), f.tree, f.lights).find(temp_file("missing.classes") + ": "), 0u);
}

TEST(ClassFile, EveryTruncationIsRefused) {
  const Fixture f = make(1);
  const std::vector<std::uint8_t> bytes = encode(f);
  ASSERT_LT(bytes.size(), 400'000u) << "keep the fixture small: every length is decoded";
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
    const std::string e = decode_error(cut);
    ASSERT_EQ(e.find("f.classes: "), 0u) << "length " << n << " of " << bytes.size() << ": '" << e << "'";
  }
  // The messages say what happened: at the magic, inside the data.
  EXPECT_EQ(decode_error({}), "f.classes: not an lvbrt class file");
  EXPECT_EQ(decode_error(std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 1)), "f.classes: truncated file");
  EXPECT_EQ(decode_error(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + std::ptrdiff_t(bytes.size() / 2))),
            "f.classes: truncated file");
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_NE(decode_error(longer), "");
  // On disk too, through load_classes.
  const std::string path = temp_file("cut.classes");
  write_bytes(path, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + std::ptrdiff_t(bytes.size() - 100)));
  EXPECT_EQ(load_error(path, f.tree, f.lights), path + ": truncated file");
}

TEST(ClassFile, BitFlipsAreRefused) {
  const Fixture f = make();
  const std::vector<std::uint8_t> bytes = encode(f);
  std::mt19937_64 rng(11);
  // Every byte of the header (the first 200) and a few thousand random bits of the rest.
  std::vector<std::size_t> bits;
  for (std::size_t i = 0; i < std::min<std::size_t>(200, bytes.size()) * 8; ++i) bits.push_back(i);
  for (int i = 0; i < 3000; ++i) bits.push_back(rng() % (bytes.size() * 8));
  bits.push_back(bytes.size() * 8 - 1);  // the checksum itself
  for (const std::size_t bit : bits) {
    std::vector<std::uint8_t> flipped = bytes;
    flipped[bit / 8] ^= std::uint8_t(1u << (bit % 8));
    const std::string e = decode_error(flipped);
    ASSERT_EQ(e.find("f.classes: "), 0u) << "bit " << bit << " of " << bytes.size() * 8 << ": '" << e << "'";
  }
  // Two flips in one entry of the table (a class turned into a split, and back): still refused.
  std::vector<std::uint8_t> two = bytes;
  two[bytes.size() - 20] ^= 0x03;
  two[bytes.size() - 24] ^= 0x03;
  EXPECT_EQ(decode_error(two), "f.classes: corrupt file (checksum mismatch)");
  // Another version is refused before anything else is read.
  std::vector<std::uint8_t> v2 = bytes;
  v2[8] = 2;
  EXPECT_EQ(decode_error(v2), "f.classes: unsupported class file version 2 (this lvbrt reads version 1)");
}

// A file whose checksum is right but whose table is not one the builder makes: the checks
// behind the checksum, which the fuzz target exercises.
std::string structure_error(std::size_t triangles, std::size_t lights, std::vector<std::uint32_t> roots,
                            std::vector<std::uint32_t> nodes, int depth = 3) {
  const Fixture f = make(0);
  ClassOptions options;
  options.max_depth = depth;
  ClassFile file = make_class_file("crafted", f.tree, std::vector<Vec3f>(lights, Vec3f{0, 1, 0}), options,
                                   ClassTable(triangles, lights, std::move(roots), std::move(nodes)));
  return decode_error(encode_classes(file));
}

constexpr std::uint32_t split(std::uint32_t block) { return block << 2 | ClassTable::kSplit; }

TEST(ClassFile, DamagedStructureBehindAValidChecksumIsRefused) {
  const std::uint32_t lit = 0, test = 2;
  // A valid crafted table first: two triangles, one light, one block with a child block.
  EXPECT_EQ(structure_error(2, 1, {lit, split(0)}, {lit, split(1), test, test, lit, lit, lit, test}), "");
  const std::string corrupt = "f.classes: corrupt class table: ";
  EXPECT_EQ(structure_error(2, 1, {lit, split(1)}, {lit, lit, lit, test}), corrupt + "a split entry's block is out of range");
  EXPECT_EQ(structure_error(2, 1, {lit, split(0)}, {lit, split(0), lit, test}), corrupt + "a block comes before its parent");
  EXPECT_EQ(structure_error(2, 1, {lit, split(0)}, {lit, split(1), lit, test, split(0), lit, lit, test}),
            corrupt + "a block comes before its parent");  // a cycle
  EXPECT_EQ(structure_error(2, 1, {split(1), split(0)}, {lit, split(1), lit, test, lit, lit, lit, test}),
            corrupt + "a block is referenced twice");
  EXPECT_EQ(structure_error(2, 1, {split(0), split(0)}, {lit, lit, lit, test}), corrupt + "a block is referenced twice");
  EXPECT_EQ(structure_error(2, 1, {lit, split(0)}, {lit, lit, lit, test, lit, lit, lit, test}),
            corrupt + "a block is not referenced");
  EXPECT_EQ(structure_error(2, 1, {lit, split(0)}, {lit, split(1), test, test, lit, lit, lit, test}, 1),
            corrupt + "a part is deeper than the file's depth limit");
  EXPECT_EQ(structure_error(2, 1, {lit, 4u}, {}), corrupt + "an entry holds no class");
  EXPECT_EQ(structure_error(2, 1, {lit, split(0)}, {lit, lit, lit}), corrupt + "the node array is not made of blocks of four");
  EXPECT_EQ(structure_error(3, 1, {lit, lit}, {}), corrupt + "2 root entries, not triangles x lights = 3 x 1");
  EXPECT_EQ(structure_error(2, 2, {lit, lit}, {}), corrupt + "2 root entries, not triangles x lights = 2 x 2");
  // The lights listed and the table's light count agree.
  const Fixture f = make(0);
  ClassFile odd = make_class_file("crafted", f.tree, std::vector<Vec3f>(2, Vec3f{0, 1, 0}), ClassOptions{},
                                  ClassTable(1, 1, {lit}, {}));
  EXPECT_EQ(decode_error(encode_classes(odd)),
            "f.classes: corrupt header (the table's light count differs from the lights')");
  ClassFile deep = make_class_file("crafted", f.tree, {}, ClassOptions{}, ClassTable(0, 0, {}, {}));
  deep.options.max_depth = 31;
  EXPECT_EQ(decode_error(encode_classes(deep)), "f.classes: corrupt header (depth limit)");
  deep.options.max_depth = 2;
  deep.options.min_edge = std::nan("");
  EXPECT_EQ(decode_error(encode_classes(deep)), "f.classes: corrupt header (minimum edge)");
}

// The fuzz target's seed (fuzz/CMakeLists.txt, scripts/fuzz-smoke.sh) must stay a valid file
// of the current version, or the fuzzer would only ever see the version check.
TEST(ClassFile, TheFuzzSeedDecodes) {
  const std::filesystem::path seed = std::filesystem::path(LVBRT_SOURCE_DIR) / "tests/data/classes/occluder.classes";
  const std::string text = read_file_bytes(seed);
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  const ClassFile f = decode_classes(bytes, seed.string());
  EXPECT_GT(f.table.nodes().size(), 0u) << "the seed should hold split parts";
  EXPECT_LE(bytes.size(), 65536u) << "scripts/fuzz-smoke.sh runs with -max_len=65536";
}

}  // namespace
}  // namespace lvbrt
