#pragma once
// Texture images: PPM (P6 binary and P3 ASCII) parsed here with exact error messages; other
// formats (PNG, JPEG, TGA, BMP, as used by OBJ/MTL files) through stb_image.

#include <filesystem>
#include <string>
#include <string_view>

#include "lvbrt/scene/texture.h"

namespace lvbrt {

/// Parses PPM bytes; `path` names the file in errors ("path:line: message").
Texture parse_ppm(std::string_view bytes, const std::string& path);

/// Loads a texture file; the format is chosen by content (PPM magic) or else by stb_image.
/// Throws InputError naming the file.
Texture read_texture(const std::filesystem::path& path, const std::string& name);

}  // namespace lvbrt
