// The one parser of typed numbers: plain decimal, all of the text; each refusal says why.
#include "dofbox/base/strict_number.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace dofbox {
namespace {

using ::testing::HasSubstr;

TEST(StrictNumber, PlainDecimalNumbersAreTakenWhole) {
  for (const auto& [text, value] : std::vector<std::pair<const char*, double>>{
           {"7.5", 7.5}, {"-3", -3.0}, {"+2.25", 2.25}, {".5", 0.5}, {"5.", 5.0}, {"1e3", 1000.0},
           {"2.5E-3", 2.5e-3}, {"0", 0.0}, {"-0.0", 0.0}, {"1e308", 1e308}}) {
    const StrictNumber n = parse_strict_number(text);
    ASSERT_TRUE(n.ok()) << text << ": " << n.problem;
    EXPECT_DOUBLE_EQ(n.value, value) << text;
  }
}

TEST(StrictNumber, HexAndHexFloatsAreRefused) {
  for (const char* text : {"0x1p3", "0x10", "-0X1P-2", "0x1.8p1"}) {
    const StrictNumber n = parse_strict_number(text);
    EXPECT_FALSE(n.ok()) << text << " gave " << n.value;
    EXPECT_THAT(n.problem, HasSubstr("hexadecimal")) << text;
  }
}

TEST(StrictNumber, OverflowAndUnderflowAreNamedAsSuch) {
  EXPECT_THAT(parse_strict_number("1e309").problem, HasSubstr("overflow"));
  EXPECT_THAT(parse_strict_number("-1e400").problem, HasSubstr("overflow"));
  EXPECT_THAT(parse_strict_number("1e-400").problem, HasSubstr("underflow"));
  EXPECT_THAT(parse_strict_number("-2.5e-999").problem, HasSubstr("underflow"));
  // Zero written small is zero, not an underflow.
  EXPECT_TRUE(parse_strict_number("0e-400").ok());
}

TEST(StrictNumber, AnythingElseIsNotANumber) {
  for (const char* text : {"", " 1", "1 ", "1.5cm", "abc", "1e", "--1", "1,5", "e5", ".", "+", "1e+"}) {
    EXPECT_FALSE(parse_strict_number(text).ok()) << "'" << text << "'";
  }
  EXPECT_THAT(parse_strict_number("inf").problem, HasSubstr("not finite"));
  EXPECT_THAT(parse_strict_number("-NaN").problem, HasSubstr("not finite"));
  EXPECT_EQ(parse_strict_number("1.5cm").problem, "not a number");
}

TEST(StrictNumber, ANumberBeforeAUnitHasItsLength) {
  EXPECT_EQ(decimal_number_length("250ms"), 3u);
  EXPECT_EQ(decimal_number_length("-1.5e2 deg"), 6u);
  EXPECT_EQ(decimal_number_length("ms"), 0u);
  EXPECT_EQ(trim_blanks("  7.5\r\n"), "7.5");
}

}  // namespace
}  // namespace dofbox
