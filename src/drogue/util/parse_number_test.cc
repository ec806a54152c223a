#include "drogue/util/parse_number.h"

#include <limits>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

TEST(ParseDouble, ReadsDecimalAndExponentNotation) {
  EXPECT_EQ(ParseDouble("1226.6", "x"), 1226.6);
  EXPECT_EQ(ParseDouble("-3e-2", "x"), -3e-2);
  EXPECT_EQ(ParseDouble("7", "x", 0, 10), 7.0);
  EXPECT_EQ(ParseDouble("+0.5", "x"), 0.5);
}

TEST(ParseDouble, RefusesTrailingCharactersHexBlanksAndEmptyText) {
  for (const char* text : {"1226.6xyz", "0x4c2", " 1", "1 ", "", "+", "+-1", "nan", "inf", "1,5"}) {
    EXPECT_THROW(ParseDouble(text, "x"), InputError) << text;
  }
}

TEST(ParseDouble, RefusesOverflowAndValuesOutsideTheRange) {
  EXPECT_THROW(ParseDouble("1e999", "x"), InputError);
  EXPECT_THROW(ParseDouble("11", "x", 0, 10), InputError);
  EXPECT_THROW(ParseDouble("-0.5", "x", 0, 10), InputError);
}

TEST(ParseDouble, MessageNamesWhatAndTheText) {
  try {
    ParseDouble("12x", "calib.m: variable fc_left");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "calib.m: variable fc_left: '12x' is not a number");
  }
}

TEST(ParseInt, ReadsIntegersAtTheEndsOfTheRange) {
  EXPECT_EQ(ParseInt("0", 0, 5, "x"), 0);
  EXPECT_EQ(ParseInt("5", 0, 5, "x"), 5);
  EXPECT_EQ(ParseInt("+5", 0, 5, "x"), 5);
  EXPECT_EQ(ParseInt("-2147483648", std::numeric_limits<int>::min(), 0, "x"),
            std::numeric_limits<int>::min());
}

TEST(ParseInt, RefusesOverflowFractionsAndOutOfRange) {
  const long long int_max = std::numeric_limits<int>::max();
  for (const char* text : {"4294967296", "99999999999999999999", "1.0", "1e3", "0x10", "-1", ""}) {
    EXPECT_THROW(ParseInt(text, 0, int_max, "x"), InputError) << text;
  }
}

}  // namespace
}  // namespace drogue
