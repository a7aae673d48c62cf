#include "lvbrt/base/parse_number.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "lvbrt/base/error.h"

namespace lvbrt {

NumberStatus parse_double(std::string_view text, double& value) {
  // One '+' may lead; "+-1" and "++1" stay malformed.
  if (text.size() > 1 && text[0] == '+' && text[1] != '+' && text[1] != '-') text.remove_prefix(1);
  if (text.empty()) return NumberStatus::kNotANumber;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ptr != text.data() + text.size() || ec == std::errc::invalid_argument) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (!std::isfinite(v)) return NumberStatus::kNonFinite;
  value = v;
  return NumberStatus::kOk;
}

std::string number_problem(NumberStatus status, std::string_view text) {
  switch (status) {
    case NumberStatus::kOk: return {};
    case NumberStatus::kNotANumber: return "expected a number, found " + quote_text(text);
    case NumberStatus::kOutOfRange: return "number out of range " + quote_text(text);
    case NumberStatus::kNonFinite: return "non-finite number " + quote_text(text);
  }
  return "bad number " + quote_text(text);
}

}  // namespace lvbrt
