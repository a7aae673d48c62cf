#include "lvbrt/visibility/class_file.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "lvbrt/accel/kdtree_io.h"
#include "lvbrt/base/error.h"
#include "lvbrt/base/file_bytes.h"
#include "lvbrt/base/output_file.h"

namespace lvbrt {
namespace {

static_assert(std::endian::native == std::endian::little, "the class file is written in the host's byte order");

constexpr char kMagic[8] = {'L', 'V', 'B', 'R', 'T', 'C', 'L', 'S'};
constexpr std::uint32_t kVersion = 1;
// Deeper parts than this are never built (the CLI allows 12); a larger depth in a file is damage.
constexpr int kMaxDepth = 30;

bool same_bits(const Vec3f& a, const Vec3f& b) {
  return std::bit_cast<std::uint32_t>(a.x) == std::bit_cast<std::uint32_t>(b.x) &&
         std::bit_cast<std::uint32_t>(a.y) == std::bit_cast<std::uint32_t>(b.y) &&
         std::bit_cast<std::uint32_t>(a.z) == std::bit_cast<std::uint32_t>(b.z);
}

[[noreturn]] void refuse(const std::string& name, const std::string& why) { throw InputError(FileLoc{name, 0}, why); }

// The table's structure as the builder leaves it: blocks of four entries, each block
// referenced by exactly one entry that comes before it (a root, or an entry of an earlier
// block), no part deeper than the depth limit, leaf entries holding a class only. Then
// ClassTable::lookup follows only in-range indices and always ends.
void validate_table(const std::vector<std::uint32_t>& roots, const std::vector<std::uint32_t>& nodes, int max_depth,
                    const std::string& name) {
  const auto bad = [&](const std::string& what) { refuse(name, "corrupt class table: " + what); };
  if (nodes.size() % 4 != 0) bad("the node array is not made of blocks of four");
  const std::size_t blocks = nodes.size() / 4;
  if (blocks > (std::size_t{1} << 30)) bad("more blocks than an entry can address");
  std::vector<std::uint8_t> depth(blocks, 0);  // 0: not referenced yet
  const auto check_entry = [&](std::uint32_t e, std::size_t parent_block, std::uint8_t child_depth) {
    if (!ClassTable::is_split(e)) {
      if (e > static_cast<std::uint32_t>(ShadowClass::kTest)) bad("an entry holds no class");
      return;
    }
    const std::size_t b = ClassTable::block_of(e);
    if (b >= blocks) bad("a split entry's block is out of range");
    if (b <= parent_block && parent_block != blocks) bad("a block comes before its parent");
    if (depth[b] != 0) bad("a block is referenced twice");
    if (child_depth > max_depth) bad("a part is deeper than the file's depth limit");
    depth[b] = child_depth;
  };
  for (const std::uint32_t e : roots) check_entry(e, blocks, 1);
  for (std::size_t b = 0; b < blocks; ++b) {
    if (depth[b] == 0) bad("a block is not referenced");
    for (int k = 0; k < 4; ++k) check_entry(nodes[4 * b + k], b, static_cast<std::uint8_t>(depth[b] + 1));
  }
}

}  // namespace

ClassFile make_class_file(std::string scene, const KdTree& tree, std::span<const Vec3f> lights,
                          const ClassOptions& options, ClassTable table) {
  ClassFile f;
  f.scene = std::move(scene);
  f.geometry = triangles_fingerprint(tree.triangles());
  f.tree = kdtree_fingerprint(tree);
  f.lights.assign(lights.begin(), lights.end());
  f.options = options;
  f.table = std::move(table);
  return f;
}

std::uint64_t class_file_checksum(std::span<const std::uint8_t> bytes) {
  return fnv1a(bytes.data(), bytes.size() < 8 ? 0 : bytes.size() - 8);
}

std::vector<std::uint8_t> encode_classes(const ClassFile& f) {
  using namespace binio;
  std::vector<std::uint8_t> out;
  put_bytes(out, kMagic, sizeof kMagic);
  put(out, kVersion);
  put_string(out, f.scene);
  put(out, f.geometry);
  put(out, f.tree);
  put<std::uint64_t>(out, f.lights.size());
  for (const Vec3f& l : f.lights) {
    put(out, l.x);
    put(out, l.y);
    put(out, l.z);
  }
  put<std::int32_t>(out, f.options.max_depth);
  put(out, f.options.min_edge);
  put<std::uint64_t>(out, f.options.max_bytes);
  put<std::uint64_t>(out, f.table.triangle_count());
  put<std::uint64_t>(out, f.table.light_count());
  put_vector(out, f.table.roots());
  put_vector(out, f.table.nodes());
  put<std::uint64_t>(out, 0);  // room for the checksum
  const std::uint64_t sum = class_file_checksum(out);
  std::memcpy(out.data() + out.size() - sizeof sum, &sum, sizeof sum);
  return out;
}

void save_classes(const std::filesystem::path& path, const ClassFile& f) { write_output_file(path, encode_classes(f)); }

ClassFile decode_classes(const std::vector<std::uint8_t>& in, const std::string& name) {
  using namespace binio;
  std::size_t pos = 0;
  if (in.size() < sizeof kMagic || std::memcmp(in.data(), kMagic, sizeof kMagic) != 0)
    refuse(name, "not an lvbrt class file");
  pos = sizeof kMagic;
  const auto version = get<std::uint32_t>(in, pos, name);
  if (version != kVersion)
    refuse(name, "unsupported class file version " + std::to_string(version) + " (this lvbrt reads version " +
                     std::to_string(kVersion) + ")");
  // Every read below is size-checked ("truncated file"); the checksum then catches changed bytes.
  ClassFile f;
  f.scene = get_string(in, pos, name);
  f.geometry = get<std::uint64_t>(in, pos, name);
  f.tree = get<std::uint64_t>(in, pos, name);
  const auto light_count = get<std::uint64_t>(in, pos, name);
  if (light_count > (in.size() - pos) / (3 * sizeof(float))) refuse(name, "truncated file");
  f.lights.resize(light_count);
  for (Vec3f& l : f.lights) {
    l.x = get<float>(in, pos, name);
    l.y = get<float>(in, pos, name);
    l.z = get<float>(in, pos, name);
  }
  f.options.max_depth = get<std::int32_t>(in, pos, name);
  f.options.min_edge = get<double>(in, pos, name);
  const auto max_bytes = get<std::uint64_t>(in, pos, name);
  const auto triangles = get<std::uint64_t>(in, pos, name);
  const auto table_lights = get<std::uint64_t>(in, pos, name);
  std::vector<std::uint32_t> roots = get_vector<std::uint32_t>(in, pos, name);
  std::vector<std::uint32_t> nodes = get_vector<std::uint32_t>(in, pos, name);
  const auto sum = get<std::uint64_t>(in, pos, name);
  if (pos != in.size()) refuse(name, "corrupt file (" + std::to_string(in.size() - pos) + " bytes after the end)");
  if (sum != class_file_checksum(in)) refuse(name, "corrupt file (checksum mismatch)");

  if (f.options.max_depth < 0 || f.options.max_depth > kMaxDepth) refuse(name, "corrupt header (depth limit)");
  if (!std::isfinite(f.options.min_edge) || f.options.min_edge < 0) refuse(name, "corrupt header (minimum edge)");
  if (max_bytes == 0 || max_bytes > std::numeric_limits<std::size_t>::max()) refuse(name, "corrupt header (memory limit)");
  f.options.max_bytes = static_cast<std::size_t>(max_bytes);
  if (table_lights != light_count) refuse(name, "corrupt header (the table's light count differs from the lights')");
  if (triangles > std::numeric_limits<std::uint32_t>::max() ||
      (triangles != 0 && roots.size() / triangles != light_count) || roots.size() != triangles * light_count)
    refuse(name, "corrupt class table: " + std::to_string(roots.size()) + " root entries, not triangles x lights = " +
                     std::to_string(triangles) + " x " + std::to_string(light_count));
  validate_table(roots, nodes, f.options.max_depth, name);
  f.table = ClassTable(triangles, light_count, std::move(roots), std::move(nodes));
  return f;
}

ClassFile load_classes(const std::filesystem::path& path, const KdTree& tree, std::span<const Vec3f> lights) {
  const std::string name = path.string();
  const std::string bytes = read_file_bytes(path);
  ClassFile f = decode_classes(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), name);
  const std::string redo = "; recompute it with 'lvbrt classes --save'";
  if (f.geometry != triangles_fingerprint(tree.triangles()) || f.table.triangle_count() != tree.triangles().size())
    refuse(name, "made for other geometry (scene '" + f.scene + "', " + std::to_string(f.table.triangle_count()) +
                     " triangles)" + redo);
  if (f.tree != kdtree_fingerprint(tree))
    refuse(name, "made for another kd-tree of this geometry (other --kd-preset or --kd-* options)" + redo);
  if (f.lights.size() != lights.size())
    refuse(name, "made for " + std::to_string(f.lights.size()) + (f.lights.size() == 1 ? " light" : " lights") +
                     ", the scene has " + std::to_string(lights.size()) + redo);
  for (std::size_t i = 0; i < lights.size(); ++i)
    if (!same_bits(f.lights[i], lights[i]))
      refuse(name, "made for light " + std::to_string(i) + " at another position" + redo);
  return f;
}

}  // namespace lvbrt
