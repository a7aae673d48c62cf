#pragma once
// Reading the tokens of one AFF file (module-internal): numbers, counts and keywords, with
// every error naming the file and the line of the token at hand.

#include <string>
#include <string_view>

#include "lvbrt/base/error.h"
#include "lvbrt/geometry/vec.h"
#include "lvbrt/io/aff_lexer.h"

namespace lvbrt {

/// Whether a token starts like a number (a digit, sign or point): a value where a command or
/// keyword was expected means the previous command had too many values.
bool looks_numeric(std::string_view s);

class AffCursor {
 public:
  explicit AffCursor(const AffTokens& file) : file_(file) {}

  bool done() const { return pos_ >= file_.tokens.size(); }
  const AffToken& peek() const { return file_.tokens[pos_]; }
  const std::string& path() const { return file_.path; }
  int line() const;
  FileLoc loc() const { return FileLoc{file_.path, line()}; }
  FileLoc loc_of(const AffToken& t) const { return FileLoc{file_.path, static_cast<int>(t.line)}; }
  std::size_t remaining() const { return file_.tokens.size() - pos_; }

  [[noreturn]] void fail(const std::string& message) const { throw InputError(loc(), message); }
  [[noreturn]] void fail_at(const AffToken& t, const std::string& message) const { throw InputError(loc_of(t), message); }

  // `context` names the command being read, for end-of-file and syntax errors; `what` names
  // the value.
  const AffToken& next(std::string_view context);
  double number(std::string_view context, std::string_view what);  ///< finite, in range
  long integer(std::string_view context, std::string_view what);
  /// A non-negative count that cannot exceed the tokens left (each item takes `per_item`).
  std::size_t count(std::string_view context, std::string_view what, std::size_t per_item);
  Vec3d vec3(std::string_view context, std::string_view what);
  void keyword(std::string_view context, std::string_view expected);
  bool next_is_number() const { return !done() && looks_numeric(peek().text); }

 private:
  const AffToken& peek_or_fail(std::string_view context) const;

  const AffTokens& file_;
  std::size_t pos_ = 0;
};

}  // namespace lvbrt
