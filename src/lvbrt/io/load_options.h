#pragma once

#include <filesystem>
#include <vector>

#include "lvbrt/scene/light.h"
#include "lvbrt/scene/tessellate.h"

namespace lvbrt {

/// Options shared by all scene readers.
struct LoadOptions {
  /// AFF detail level: `i level file` is read only when level <= detail (the `d` command
  /// changes it while reading).
  int detail_level = 0;
  /// Segments around spheres and cones (`s`, `c`).
  int tessellation = kDefaultTessellation;
  /// Folders searched for textures after the scene file's own folder.
  std::vector<std::filesystem::path> texture_paths;
  /// Whether `i` commands may open files (off for fuzzing in-memory text).
  bool allow_includes = true;
  /// Lights added to the scene (CLI --light). Mesh-only files get the default rig only when
  /// this is empty.
  std::vector<PointLight> extra_lights;
};

}  // namespace lvbrt
