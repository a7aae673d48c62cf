#pragma once
// Saving the kd-tree with its light visibility bits, and loading them back for rendering.
// The header identifies the geometry (a fingerprint of the triangles), the lights and the
// build parameters; a file made for anything else is refused.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/lvb/lvb_builder.h"
#include "lvbrt/lvb/lvb_table.h"

namespace lvbrt {

struct LvbFile {
  std::string scene;  ///< the scene's source, for messages
  std::uint64_t fingerprint = 0;
  std::vector<Vec3d> lights;
  LvbBounds bounds = LvbBounds::kCell;
  KdTree tree;
  LvbTable table;
};

/// The file's bytes (magic, version, identity header, tree, bits).
std::vector<std::uint8_t> encode_lvb(const LvbFile& file);

/// Writes encode_lvb(file) through an OutputFile (base/output_file.h); OutputError on failure.
void save_lvb(const std::filesystem::path& path, const LvbFile& file);

/// Loads and checks the file against the scene it is used with; throws InputError naming the
/// file and the mismatch (geometry, light count or positions, corrupt or truncated data).
LvbFile load_lvb(const std::filesystem::path& path, std::span<const TriangleVertices> triangles,
                 std::span<const Vec3d> lights);

}  // namespace lvbrt
