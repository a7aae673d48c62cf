#include "lvbrt/base/error.h"

namespace lvbrt {

std::string FileLoc::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line);
}

InputError::InputError(FileLoc loc, const std::string& message)
    : std::runtime_error(loc.file.empty() ? message : loc.str() + ": " + message),
      loc_(std::move(loc)),
      message_(message) {}

InputError::InputError(const std::string& message)
    : std::runtime_error(message), message_(message) {}

}  // namespace lvbrt
