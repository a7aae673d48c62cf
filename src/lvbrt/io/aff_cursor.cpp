#include "lvbrt/io/aff_cursor.h"

#include <charconv>

#include "lvbrt/base/parse_number.h"

namespace lvbrt {

bool looks_numeric(std::string_view s) {
  const char c = s.empty() ? ' ' : s.front();
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

int AffCursor::line() const {
  if (file_.tokens.empty()) return 1;
  return static_cast<int>(file_.tokens[pos_ < file_.tokens.size() ? pos_ : pos_ - 1].line);
}

const AffToken& AffCursor::next(std::string_view context) {
  if (done()) fail("unexpected end of file in " + quote_text(context));
  return file_.tokens[pos_++];
}

double AffCursor::number(std::string_view context, std::string_view what) {
  const AffToken& t = next(context);
  double value = 0;
  switch (parse_double(t.text, value)) {
    case NumberStatus::kOk: break;
    case NumberStatus::kNotANumber:
      fail_at(t, quote_text(context) + ": expected a number (" + std::string(what) + "), found " + quote_text(t.text));
    case NumberStatus::kOutOfRange: fail_at(t, quote_text(context) + ": number out of range " + quote_text(t.text));
    case NumberStatus::kNonFinite: fail_at(t, quote_text(context) + ": non-finite number " + quote_text(t.text));
  }
  return value;
}

long AffCursor::integer(std::string_view context, std::string_view what) {
  const AffToken& t = next(context);
  std::string_view s = t.text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
    fail_at(t, quote_text(context) + ": expected an integer (" + std::string(what) + "), found " +
                   quote_text(t.text));
  return value;
}

std::size_t AffCursor::count(std::string_view context, std::string_view what, std::size_t per_item) {
  const AffToken& t = peek_or_fail(context);
  const long value = integer(context, what);
  if (value < 0) fail_at(t, quote_text(context) + ": negative " + std::string(what) + " " + std::to_string(value));
  if (static_cast<unsigned long>(value) > remaining() / per_item)
    fail("unexpected end of file in " + quote_text(context) + " (" + std::string(what) + " " +
         std::to_string(value) + " exceeds the data that follows)");
  return static_cast<std::size_t>(value);
}

Vec3d AffCursor::vec3(std::string_view context, std::string_view what) {
  const double x = number(context, what);
  const double y = number(context, what);
  const double z = number(context, what);
  return {x, y, z};
}

void AffCursor::keyword(std::string_view context, std::string_view expected) {
  const AffToken& t = next(context);
  if (t.text != expected)
    fail_at(t, quote_text(context) + ": expected " + quote_text(expected) + ", found " +
                   quote_text(t.text));
}

const AffToken& AffCursor::peek_or_fail(std::string_view context) const {
  if (done()) fail("unexpected end of file in " + quote_text(context));
  return peek();
}

}  // namespace lvbrt
