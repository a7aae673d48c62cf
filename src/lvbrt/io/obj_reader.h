#pragma once
// Wavefront OBJ with MTL materials. The OBJ statements are read by our own line parser, so
// that every error names its file:line and numbers are checked as in AFF and PLY (finite, in
// range); material libraries are parsed by tinyobjloader's LoadMtl.

#include <filesystem>
#include <string>
#include <string_view>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/io/load_options.h"
#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Appends the OBJ text's geometry to `scene`, one mesh per (object or group, material), each
/// holding only the vertices its faces use. Polygons are fan-triangulated; indices may be
/// negative (relative) but must name a vertex, normal or texture coordinate defined before the
/// face. `folder` is where `mtllib` files and their textures are looked up; with
/// options.allow_includes off (fuzzing) `mtllib` is ignored with a warning. MTL fields map as
/// Ka->ambient, Kd->diffuse, Ks->specular, Ns->shininess, 1-d (or Tr)->transmittance,
/// Ni->ior, map_Kd->texture. A file without faces gets the warning `obj-no-faces`. Throws
/// InputError ("file:line: message") for malformed input.
void parse_obj(std::string_view bytes, const std::string& file_name, const std::filesystem::path& folder,
               const LoadOptions& options, SceneDescription& scene, Diagnostics& diagnostics);

/// Reads an .obj file (a regular file, read whole: base/file_bytes.h) with parse_obj.
void read_obj(const std::filesystem::path& path, const LoadOptions& options,
              SceneDescription& scene, Diagnostics& diagnostics);

}  // namespace lvbrt
