#pragma once
// Errors caused by bad user input (scene files, options, paths). The CLI prints what()
// as one line and exits with status 2; everything else is a bug.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lvbrt {

/// A position in an input file, for error messages and provenance of scene elements.
struct FileLoc {
  std::string file;  ///< path as the user gave it (or a builtin scene name)
  int line = 0;      ///< 1-based; 0 when the whole file is meant

  /// "file:line" or just "file" when line is 0.
  std::string str() const;
};

/// Bad input: what() is "file:line: message" (or the bare message without a location).
class InputError : public std::runtime_error {
 public:
  InputError(FileLoc loc, const std::string& message);
  explicit InputError(const std::string& message);

  const FileLoc& loc() const { return loc_; }
  const std::string& message() const { return message_; }

 private:
  FileLoc loc_;
  std::string message_;
};

/// `text` in single quotes for a one-line message: bytes outside printable ASCII (control
/// characters, binary junk, UTF-8) are written as \xNN, and text longer than `max_chars` is
/// cut with "...", so a message never carries raw bytes from an input file.
std::string quote_text(std::string_view text, std::size_t max_chars = 80);

}  // namespace lvbrt
