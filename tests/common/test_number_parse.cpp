// The one numeric parser (tools/common/number_parse.hpp): whole text, decimal,
// one optional '+', range-checked into the destination type, no wrap, no
// saturation, no inf or 0 from a finite-looking non-zero; errors say
// "bad value 'TEXT' for WHAT: expected …". And the one escaping of user
// strings in error lines (tools/common/quoted_text.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "tools/common/number_parse.hpp"
#include "tools/common/quoted_text.hpp"

namespace imb::number {
namespace {

template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(NumberParse, IntegersAreExactDecimalsInTheDestinationType) {
  EXPECT_EQ(parse_integer<int>("42", "k"), 42);
  EXPECT_EQ(parse_integer<int>("-42", "k"), -42);
  EXPECT_EQ(parse_integer<int>("+42", "k"), 42);
  EXPECT_EQ(parse_integer<std::uint64_t>("18446744073709551615", "k"), 18446744073709551615ull);
  EXPECT_EQ(parse_integer<std::uint32_t>("4294967295", "k"), 4294967295u);
  EXPECT_EQ(parse_integer<std::int64_t>("-9223372036854775808", "k"), std::numeric_limits<std::int64_t>::min());
  for (const char* bad : {"", " 1", "1 ", "+", "-", "+-1", "-+1", "++1", "1e3", "1.0", "0x10", "1,,2", "nan", "inf",
                          "2147483648", "-2147483649", "99999999999999999999", "1_000"})
    EXPECT_THROW(parse_integer<int>(bad, "k"), std::invalid_argument) << "'" << bad << "'";
  // No wrap into an unsigned, no saturation.
  for (const char* bad : {"-1", "-0", "18446744073709551616", "4294967296", "1e23"})
    EXPECT_THROW(parse_integer<std::uint32_t>(bad, "k"), std::invalid_argument) << "'" << bad << "'";
  EXPECT_THROW(parse_integer<std::uint64_t>("18446744073709551616", "k"), std::invalid_argument);
}

TEST(NumberParse, IntegerBoundsAreChecked) {
  EXPECT_EQ(parse_integer<int>("1", "--jobs", 1, 16), 1);
  EXPECT_EQ(parse_integer<int>("16", "--jobs", 1, 16), 16);
  EXPECT_EQ(refusal([] { parse_integer<int>("-3", "--jobs", 1, 16); }),
            "bad value '-3' for --jobs: expected an integer in [1, 16]");
  EXPECT_THROW(parse_integer<int>("17", "--jobs", 1, 16), std::invalid_argument);
}

TEST(NumberParse, RealsAreFiniteAndFitTheirType) {
  EXPECT_EQ(parse_real<double>("0.25", "k"), 0.25);
  EXPECT_EQ(parse_real<double>("+.5", "k"), 0.5);
  EXPECT_EQ(parse_real<double>("-1e-3", "k"), -1e-3);
  EXPECT_EQ(parse_real<double>("1e300", "k"), 1e300);
  EXPECT_EQ(parse_real<float>("0.1", "k"), 0.1f);  // correctly rounded into float
  EXPECT_EQ(parse_real<float>("3.4028234e38", "k"), std::numeric_limits<float>::max());
  EXPECT_EQ(parse_real<float>("0", "k"), 0.0f);
  for (const char* bad : {"", "nan", "NaN", "-nan", "inf", "-inf", "infinity", "+-1", "++1", "1e", "1.5x", " 1",
                          "1,,2", "0x1p3", "1e309", "-1e309", "1e-400"})
    EXPECT_THROW(parse_real<double>(bad, "k"), std::invalid_argument) << "'" << bad << "'";
  // Finite-looking, but not a float: refused, not inf (or 0).
  for (const char* bad : {"1e39", "-1e39", "3.5e38", "1e-50"})
    EXPECT_THROW(parse_real<float>(bad, "k"), std::invalid_argument) << "'" << bad << "'";
  EXPECT_EQ(refusal([] { parse_real<float>("1e39", "td3.target_noise"); }),
            "bad value '1e39' for td3.target_noise: expected a finite number in the range of a float");
  EXPECT_EQ(refusal([] { parse_real<double>("-1", "--friction", 0.0); }),
            "bad value '-1' for --friction: expected a finite number >= 0");
}

TEST(NumberParse, ValuesAlreadyReadAreCheckedTheSameWay) {
  EXPECT_EQ(integer_in_range<std::uint16_t>(std::int64_t{65535}, "k"), 65535);
  EXPECT_THROW(integer_in_range<std::uint16_t>(std::int64_t{65536}, "k"), std::invalid_argument);
  EXPECT_THROW(integer_in_range<int>(std::int64_t{1} << 40, "k"), std::invalid_argument);
  EXPECT_EQ(real_in_range<float>(0.5, "0.5", "k"), 0.5f);
  EXPECT_EQ(real_in_range<float>(0.1, "0.1", "k"), static_cast<float>(0.1));  // the cast a reader always did
  EXPECT_THROW(real_in_range<float>(1e39, "1e39", "k"), std::invalid_argument);
  EXPECT_THROW(real_in_range<float>(1e-50, "1e-50", "k"), std::invalid_argument);
  EXPECT_THROW(real_in_range<double>(std::numeric_limits<double>::infinity(), "inf", "k"), std::invalid_argument);
  EXPECT_THROW(real_in_range<double>(std::numeric_limits<double>::quiet_NaN(), "nan", "k"), std::invalid_argument);
}

TEST(QuotedText, ControlAndNonAsciiBytesAreEscaped) {
  EXPECT_EQ(escaped("plain text, 1.5 'q' \\ ok"), "plain text, 1.5 'q' \\ ok");
  EXPECT_EQ(escaped("\x1b[31mred\r\n"), "\\x1B[31mred\\x0D\\x0A");
  EXPECT_EQ(escaped(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(escaped("\x7f\xc3\xa9"), "\\x7F\\xC3\\xA9");
  EXPECT_EQ(escaped(escaped("\x1b")), escaped("\x1b"));  // printable: escaping twice changes nothing
  EXPECT_EQ(quoted_text("\x1b"), "'\\x1B'");
  EXPECT_EQ(refusal([] { parse_real<double>("\x1b[2J", "column 1"); }),
            "bad value '\\x1B[2J' for column 1: expected a finite number");
}

}  // namespace
}  // namespace imb::number
