#pragma once

#include <filesystem>
#include <string>

#include "lvbrt/base/error.h"

namespace lvbrt {

/// Throws InputError naming `path` (at `referenced_from` when given) unless it is an
/// existing regular file: devices and FIFOs could block or never end, and a directory opens
/// as an empty stream, which would read as an empty input instead of an error. For readers
/// that stream a large file instead of reading it whole.
void require_regular_file(const std::filesystem::path& path, const FileLoc& referenced_from = {});

/// Reads a whole regular file as bytes. Throws InputError naming `path` (at `referenced_from`
/// when given, e.g. the include line) if it is missing, not a regular file, larger than the
/// memory available (base/host_memory.h) or unreadable.
std::string read_file_bytes(const std::filesystem::path& path, const FileLoc& referenced_from = {});

}  // namespace lvbrt
