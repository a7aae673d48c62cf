#pragma once
// One entry point for every scene source: "builtin:NAME", .aff/.nff, .ply, .obj.

#include <string>
#include <vector>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/io/load_options.h"
#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Loads a scene by name or path. Mesh-only formats get a framing camera and, unless
/// options.extra_lights is non-empty, the default light rig (scene/framing.h).
/// Throws InputError with file:line for bad input.
SceneDescription load_scene(const std::string& spec, const LoadOptions& options, Diagnostics& diagnostics);

/// The formats load_scene accepts, for help texts.
std::string supported_scene_formats();

}  // namespace lvbrt
