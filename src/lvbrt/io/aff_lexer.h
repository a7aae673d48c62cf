#pragma once
// Tokenizer for AFF/NFF text (aff-format.md §1): whitespace-separated tokens, `#` and `%`
// comments to the end of the line wherever they appear, `{` and `}` split off, bytes not UTF-8.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lvbrt {

struct AffToken {
  std::string_view text;  ///< points into AffTokens::bytes
  std::uint32_t line = 0; ///< 1-based
};

struct AffTokens {
  std::string path;   ///< as shown in messages
  std::string bytes;  ///< the file's contents; tokens view into it
  std::vector<AffToken> tokens;
  std::uint32_t line_count = 0;      ///< line of the last byte (for end-of-file errors)
  std::uint32_t high_byte_line = 0;  ///< first comment line with a byte >= 0x80, or 0
};

/// Tokenizes `bytes`. The result is heap-allocated and must not be moved: the token views
/// point into its `bytes`, which a move of a short (SSO) string would relocate.
std::unique_ptr<const AffTokens> tokenize_aff(std::string path, std::string bytes);

}  // namespace lvbrt
