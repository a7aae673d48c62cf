#include "lvbrt/lvb/lvb_file.h"

#include <cstring>
#include <fstream>

#include "lvbrt/accel/kdtree_io.h"
#include "lvbrt/base/error.h"
#include "lvbrt/base/output_file.h"

namespace lvbrt {
namespace {

constexpr char kMagic[8] = {'L', 'V', 'B', 'R', 'T', 'L', 'V', 'B'};
// The kd-tree part is written as raw structs, so a layout change needs a new version
// (2: KdTreeConfig::depth_base).
constexpr std::uint32_t kVersion = 2;

}  // namespace

std::vector<std::uint8_t> encode_lvb(const LvbFile& f) {
  using namespace binio;
  std::vector<std::uint8_t> out;
  put_bytes(out, kMagic, sizeof kMagic);
  put(out, kVersion);
  put_string(out, f.scene);
  put(out, f.fingerprint);
  put_vector(out, f.lights);
  put(out, static_cast<std::uint32_t>(f.bounds));
  write_kdtree(f.tree, out);
  put<std::uint64_t>(out, f.table.leaf_count());
  put<std::uint64_t>(out, f.table.light_count());
  put_vector(out, f.table.words());
  return out;
}

void save_lvb(const std::filesystem::path& path, const LvbFile& f) { write_output_file(path, encode_lvb(f)); }

LvbFile load_lvb(const std::filesystem::path& path, std::span<const TriangleVertices> triangles,
                 std::span<const Vec3d> lights) {
  using namespace binio;
  const std::string name = path.string();
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) throw InputError(FileLoc{name, 0}, "cannot read file");
  const std::streamoff size = file.tellg();
  if (size < 0) throw InputError(FileLoc{name, 0}, "cannot read file");
  std::vector<std::uint8_t> in(static_cast<std::size_t>(size));
  file.seekg(0);
  file.read(reinterpret_cast<char*>(in.data()), size);
  if (!file) throw InputError(FileLoc{name, 0}, "read error");
  const auto fail = [&](const std::string& why) -> void { throw InputError(FileLoc{name, 0}, why); };
  std::size_t pos = 0;
  char magic[8];
  if (in.size() < sizeof magic) fail("not an lvbrt LVB file");
  get_bytes(in, pos, magic, sizeof magic, name);
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) fail("not an lvbrt LVB file");
  if (get<std::uint32_t>(in, pos, name) != kVersion) fail("unsupported LVB file version");
  LvbFile f;
  f.scene = get_string(in, pos, name);
  f.fingerprint = get<std::uint64_t>(in, pos, name);
  f.lights = get_vector<Vec3d>(in, pos, name);
  const auto bounds = get<std::uint32_t>(in, pos, name);
  if (bounds > 1) fail("corrupt header (bounds mode)");
  f.bounds = static_cast<LvbBounds>(bounds);
  // Check the identity before reading the bulk, so a wrong file fails fast and clearly.
  if (f.fingerprint != triangles_fingerprint(triangles))
    fail("made for other geometry (scene '" + f.scene + "'); recompute it with 'lvbrt lvb --save'");
  if (f.lights.size() != lights.size())
    fail("made for " + std::to_string(f.lights.size()) + " lights, the scene has " + std::to_string(lights.size()));
  for (std::size_t i = 0; i < lights.size(); ++i)
    if (!(f.lights[i] == lights[i])) fail("light " + std::to_string(i) + " has moved since the file was made");
  f.tree = read_kdtree(in, pos, name);
  const auto leaves = get<std::uint64_t>(in, pos, name);
  const auto light_count = get<std::uint64_t>(in, pos, name);
  if (leaves != f.tree.leaves().size() || light_count != lights.size()) fail("corrupt LVB table header");
  f.table = LvbTable(leaves, light_count);
  f.table.words() = get_vector<std::uint64_t>(in, pos, name);
  if (f.table.words().size() != leaves * f.table.words_per_leaf()) fail("corrupt LVB table");
  return f;
}

}  // namespace lvbrt
