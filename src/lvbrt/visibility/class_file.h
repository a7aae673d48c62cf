#pragma once
// Saving the per-triangle visibility classes (triangle_classes.h) and loading them back for
// rendering. The header identifies what the table was made for: the geometry and the kd-tree
// (accel/kdtree_io.h's fingerprints, as the LVB file uses), the light positions (exact float
// bits) and the ClassOptions; a checksum covers every byte. A file made for anything else, or
// damaged, is refused with an InputError naming it (docs/lvb.md, "The class file").

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/geometry/vec.h"
#include "lvbrt/visibility/triangle_classes.h"

namespace lvbrt {

struct ClassFile {
  std::string scene;              ///< the scene's source, for messages
  std::uint64_t geometry = 0;     ///< triangles_fingerprint of the tree's triangles
  std::uint64_t tree = 0;         ///< kdtree_fingerprint
  std::vector<Vec3f> lights;      ///< as the renderer rounds them
  ClassOptions options;
  ClassTable table;
};

/// The identity of `tree` and `lights` with `table` computed on them with `options`.
ClassFile make_class_file(std::string scene, const KdTree& tree, std::span<const Vec3f> lights,
                          const ClassOptions& options, ClassTable table);

/// The file's bytes: magic, version, identity header, table, checksum (little-endian).
std::vector<std::uint8_t> encode_classes(const ClassFile& file);

/// Writes encode_classes(file) through an OutputFile (base/output_file.h); OutputError on failure.
void save_classes(const std::filesystem::path& path, const ClassFile& file);

/// Parses bytes written by encode_classes and checks them: sizes, the checksum, the options'
/// ranges and the table's structure (every split entry's block in range and after its
/// parent, every block referenced once, no part deeper than max_depth, the counts). Throws
/// InputError naming `name`; makes no comparison with a scene.
ClassFile decode_classes(const std::vector<std::uint8_t>& bytes, const std::string& name);

/// The checksum decode_classes expects in the last 8 bytes of `bytes` (FNV-1a of the rest).
std::uint64_t class_file_checksum(std::span<const std::uint8_t> bytes);

/// Reads and decodes `path`, then refuses it unless it was made for `tree` (its geometry and
/// its structure) and exactly `lights`. The options are the file's; the caller compares those
/// it was asked for.
ClassFile load_classes(const std::filesystem::path& path, const KdTree& tree, std::span<const Vec3f> lights);

}  // namespace lvbrt
