#include "lvbrt/io/aff_lexer.h"

namespace lvbrt {
namespace {

bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

}  // namespace

std::unique_ptr<const AffTokens> tokenize_aff(std::string path, std::string bytes) {
  auto result = std::make_unique<AffTokens>();
  AffTokens& out = *result;
  out.path = std::move(path);
  out.bytes = std::move(bytes);
  const std::string_view text = out.bytes;
  out.tokens.reserve(text.size() / 6);
  std::uint32_t line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      ++i;
    } else if (is_space(c)) {
      ++i;
    } else if (c == '#' || c == '%') {
      while (i < n && text[i] != '\n') {
        if (static_cast<unsigned char>(text[i]) >= 0x80 && out.high_byte_line == 0)
          out.high_byte_line = line;
        ++i;
      }
    } else if (c == '{' || c == '}') {
      out.tokens.push_back({text.substr(i, 1), line});
      ++i;
    } else {
      const std::size_t start = i;
      while (i < n) {
        const unsigned char d = static_cast<unsigned char>(text[i]);
        if (is_space(d) || d == '#' || d == '%' || d == '{' || d == '}') break;
        ++i;
      }
      out.tokens.push_back({text.substr(start, i - start), line});
    }
  }
  out.line_count = line;
  return result;
}

}  // namespace lvbrt
