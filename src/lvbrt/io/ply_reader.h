#pragma once
// Stanford PLY meshes: ASCII and binary (little/big endian), any vertex properties (x y z used,
// optional nx ny nz and u v or s t), face lists of any size (fan-triangulated).

#include <filesystem>
#include <string>
#include <string_view>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Parses PLY bytes into a mesh (node kNoIndex, material 0, texture kNoIndex). `file_name`
/// is used in errors ("file:line: message"; line is the header line, or 0 for binary data).
/// Zero-area triangles are dropped and counted in `stats`.
MeshSource parse_ply(std::string_view bytes, const std::string& file_name, LoadStats& stats,
                     Diagnostics& diagnostics);

/// Reads a .ply file and appends its mesh to `scene` with a default material.
void read_ply(const std::filesystem::path& path, SceneDescription& scene, Diagnostics& diagnostics);

}  // namespace lvbrt
