// Numbers and quoted text in messages: one parser for every reader and option, and no raw
// input bytes in a message.

#include <gtest/gtest.h>

#include "lvbrt/base/error.h"
#include "lvbrt/base/parse_number.h"

namespace lvbrt {
namespace {

TEST(ParseDouble, AcceptsDecimalNumbersOnly) {
  double v = 0;
  EXPECT_EQ(parse_double("1.5e3", v), NumberStatus::kOk);
  EXPECT_EQ(v, 1500);
  EXPECT_EQ(parse_double("+2", v), NumberStatus::kOk);
  EXPECT_EQ(v, 2);
  EXPECT_EQ(parse_double("-0.25", v), NumberStatus::kOk);
  EXPECT_EQ(v, -0.25);
  for (const char* bad : {"", "+", "abc", "1,5", "1.5x", "+-1", "++1", " 1", "0x10"})
    EXPECT_EQ(parse_double(bad, v), NumberStatus::kNotANumber) << bad;
  for (const char* big : {"1e400", "-1e400", "1e-400"}) EXPECT_EQ(parse_double(big, v), NumberStatus::kOutOfRange) << big;
  for (const char* inf : {"nan", "NaN", "inf", "-inf", "infinity", "+nan"})
    EXPECT_EQ(parse_double(inf, v), NumberStatus::kNonFinite) << inf;
}

TEST(QuoteText, EscapesBytesOutsidePrintableAscii) {
  EXPECT_EQ(quote_text("sphere"), "'sphere'");
  EXPECT_EQ(quote_text(std::string_view("\x7f" "ELF\x02\x01\x00", 7)), "'\\x7fELF\\x02\\x01\\x00'");
  EXPECT_EQ(quote_text("caf\xc3\xa9"), "'caf\\xc3\\xa9'");
  EXPECT_EQ(quote_text("a\nb\tc"), "'a\\x0ab\\x09c'");
  EXPECT_EQ(quote_text(std::string(100, 'x'), 5), "'xxxxx...'");
}

}  // namespace
}  // namespace lvbrt
