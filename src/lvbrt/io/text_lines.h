#pragma once
// Lines and blank-separated tokens, for the line-based readers (the PLY header, OBJ).
// Module-internal.

#include <string_view>
#include <vector>

namespace lvbrt {

/// Blanks separate tokens within a line; '\r' is one, so CRLF files read like LF files.
constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// The tokens of `line` (any bytes but blanks), replacing the contents of `tokens`.
inline void split_blanks(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// The line of `bytes` starting at `pos`, without its '\n'; moves `pos` past it.
inline std::string_view next_line(std::string_view bytes, std::size_t& pos) {
  const std::size_t nl = bytes.find('\n', pos);
  const std::size_t stop = nl == std::string_view::npos ? bytes.size() : nl;
  const std::string_view line = bytes.substr(pos, stop - pos);
  pos = stop == bytes.size() ? stop : stop + 1;
  return line;
}

}  // namespace lvbrt
