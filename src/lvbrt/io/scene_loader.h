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

enum class SceneFormat { kBuiltin, kAff, kPly, kObj };
/// The format `spec` names ("builtin:" prefix or the extension, any case). Throws InputError
/// naming the supported formats for anything else.
SceneFormat scene_format_of(const std::string& spec);
/// "builtin", "AFF", "PLY", "OBJ", for messages.
const char* to_string(SceneFormat format);

}  // namespace lvbrt
