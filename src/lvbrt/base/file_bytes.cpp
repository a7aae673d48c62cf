#include "lvbrt/base/file_bytes.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "lvbrt/base/host_memory.h"

namespace lvbrt {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const FileLoc& referenced_from, const std::string& why) {
  if (referenced_from.file.empty()) throw InputError(FileLoc{path.string(), 0}, why);
  throw InputError(referenced_from, "cannot read '" + path.string() + "': " + why);
}

}  // namespace

void require_regular_file(const std::filesystem::path& path, const FileLoc& referenced_from) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail(path, referenced_from, "no such file");
  if (!std::filesystem::is_regular_file(status))
    fail(path, referenced_from, std::filesystem::is_directory(status) ? "is a directory" : "not a regular file");
}

std::string read_file_bytes(const std::filesystem::path& path, const FileLoc& referenced_from) {
  require_regular_file(path, referenced_from);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, referenced_from, std::strerror(errno));
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, referenced_from, "cannot determine size");
  // Read whole, so a file larger than the memory left would end in the OOM killer.
  if (const auto available = available_memory_bytes(); available && static_cast<std::uint64_t>(size) > *available)
    fail(path, referenced_from, "the file is " + memory_text(static_cast<std::uint64_t>(size)) + ", more than the " +
                                    memory_text(*available) + " of memory available");
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), size);
  if (!in) fail(path, referenced_from, "read error");
  return bytes;
}

}  // namespace lvbrt
