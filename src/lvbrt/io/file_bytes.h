#pragma once

#include <filesystem>
#include <string>

#include "lvbrt/base/error.h"

namespace lvbrt {

/// Reads a whole regular file as bytes. Throws InputError naming `path` (at `referenced_from`
/// when given, e.g. the include line) if it is missing, not a regular file or unreadable.
std::string read_file_bytes(const std::filesystem::path& path, const FileLoc& referenced_from = {});

}  // namespace lvbrt
