#pragma once
// Procedural scenes that need no files, addressed as "builtin:NAME".

#include <string>
#include <string_view>
#include <vector>

#include "lvbrt/scene/scene_description.h"
#include "lvbrt/scene/tessellate.h"

namespace lvbrt {

/// Names accepted by make_builtin_scene (without the "builtin:" prefix).
std::vector<std::string> builtin_scene_names();

/// Builds the named scene deterministically (same triangles on every machine and run), its
/// spheres with `tessellation` segments around (the city's glass sphere; the Cornell box's two
/// spheres get half as many). Throws InputError listing the known names for an unknown name.
SceneDescription make_builtin_scene(std::string_view name, int tessellation = kDefaultTessellation);

}  // namespace lvbrt
