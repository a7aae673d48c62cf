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

std::string quote_text(std::string_view text, std::size_t max_chars) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  for (const char c : text.substr(0, max_chars)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 15];
    }
  }
  if (text.size() > max_chars) out += "...";
  return out + "'";
}

}  // namespace lvbrt
