#pragma once
// The one way lvbrt reads a decimal number from text (scene files, command-line options):
// the whole text must be the number, a leading '+' is allowed, and NaN, infinities and
// values outside double's range are refused.

#include <string>
#include <string_view>

namespace lvbrt {

enum class NumberStatus {
  kOk,
  kNotANumber,  ///< not (only) a decimal number
  kOutOfRange,  ///< overflows or underflows double
  kNonFinite,   ///< "nan", "inf", "infinity"
};

/// Parses all of `text`; `value` is set only for kOk.
NumberStatus parse_double(std::string_view text, double& value);

/// What is wrong with `text` for a message ("expected a number, found 'x'", "number out of
/// range '1e999'", "non-finite number 'nan'"); empty for kOk.
std::string number_problem(NumberStatus status, std::string_view text);

}  // namespace lvbrt
