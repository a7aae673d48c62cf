#pragma once
// BART AFF / NFF scene reader (aff-format.md is the specification it follows).

#include <filesystem>
#include <string>
#include <string_view>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/io/load_options.h"
#include "lvbrt/scene/scene_description.h"

namespace lvbrt {

/// Reads an .aff/.nff file with its includes. Throws InputError "file:line: message" on any
/// error of aff-format.md §9; records the §9 warnings in `diagnostics`.
SceneDescription read_aff(const std::filesystem::path& path, const LoadOptions& options,
                          Diagnostics& diagnostics);

/// Same for in-memory text shown as `name` in messages; includes and textures resolve against
/// the current directory (and only when options.allow_includes).
SceneDescription read_aff_text(std::string_view text, const std::string& name,
                               const LoadOptions& options, Diagnostics& diagnostics);

}  // namespace lvbrt
