#pragma once
// Wavefront OBJ with MTL materials, parsed by tinyobjloader and mapped onto lvbrt's model.

#include <filesystem>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/io/load_options.h"
#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Appends the OBJ's geometry to `scene`, one mesh per (object shape, material). MTL fields
/// map as Ka->ambient, Kd->diffuse, Ks->specular, Ns->shininess, 1-d (or Tr)->transmittance,
/// Ni->ior, map_Kd->texture.
void read_obj(const std::filesystem::path& path, const LoadOptions& options,
              SceneDescription& scene, Diagnostics& diagnostics);

}  // namespace lvbrt
