#include "lvbrt/io/file_bytes.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace lvbrt {

std::string read_file_bytes(const std::filesystem::path& path, const FileLoc& referenced_from) {
  const auto fail = [&](const std::string& why) -> std::string {
    if (referenced_from.file.empty()) throw InputError(FileLoc{path.string(), 0}, why);
    throw InputError(referenced_from, "cannot read '" + path.string() + "': " + why);
  };
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return fail("no such file");
  // Devices and FIFOs could block or never end; only regular files are scene input.
  if (!std::filesystem::is_regular_file(status)) return fail("not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::strerror(errno));
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return fail("cannot determine size");
  bytes.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  in.read(bytes.data(), size);
  if (!in) return fail("read error");
  return bytes;
}

}  // namespace lvbrt
