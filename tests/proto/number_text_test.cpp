#include "proto/number_text.h"

#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

TEST(ExactNumberTest, ShortestTextThatReadsBackTheSameDouble) {
  EXPECT_EQ(ExactNumber(0.1), "0.1");
  EXPECT_EQ(ExactNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(ExactNumber(30.0), "30");
  EXPECT_EQ(ExactNumber(-0.0), "-0");
  EXPECT_EQ(ExactNumber(1e-5), "1e-05");
  EXPECT_EQ(ExactNumber(std::numeric_limits<double>::infinity()), "inf");
  for (const double v : {1.0 / 3.0, -123456.789e-12, std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::denorm_min()}) {
    EXPECT_EQ(std::strtod(ExactNumber(v).c_str(), nullptr), v) << ExactNumber(v);
  }
}

TEST(ExactNumberTest, FloatsAreWrittenAsFloats) {
  EXPECT_EQ(ExactNumber(1.1f), "1.1");
  EXPECT_EQ(ExactNumber(static_cast<double>(1.1f)), "1.100000023841858");
}

TEST(MessageNumberTest, TenSignificantDigits) {
  EXPECT_EQ(MessageNumber(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(MessageNumber(30.0), "30");
  EXPECT_EQ(MessageNumber(1e20), "1e+20");
  EXPECT_EQ(MessageNumber(1234567890.0), "1234567890");
  EXPECT_EQ(MessageNumber(12345678901.0), "1.23456789e+10");
}

TEST(MessageNumberTest, ListsAreBracketedAndCommaSeparated) {
  EXPECT_EQ(MessageNumbers({}), "[]");
  EXPECT_EQ(MessageNumbers({1.5}), "[1.5]");
  EXPECT_EQ(MessageNumbers({0.0, -2.0, 1.0 / 3.0}), "[0, -2, 0.3333333333]");
}

}  // namespace
}  // namespace bathyray
