#include "proto/text_scan.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

TEST(LineScannerTest, SplitsLinesAndDropsCarriageReturns) {
  LineScanner lines("a b\r\n\nlast");
  std::string_view line;
  ASSERT_TRUE(lines.Next(&line));
  EXPECT_EQ(line, "a b");
  EXPECT_EQ(lines.line_number(), 1);
  EXPECT_EQ(lines.offset(), 5u);
  ASSERT_TRUE(lines.Next(&line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(lines.Next(&line));
  EXPECT_EQ(line, "last");
  EXPECT_FALSE(lines.Next(&line));
  // At the end the number stays on the last line, where truncation errors point.
  EXPECT_EQ(lines.line_number(), 3);
}

TEST(LineScannerTest, FinalNewlineEndsTheLastLineAndCountsFromFirstLineNumber) {
  LineScanner lines("x\ny\n", 10);
  std::string_view line;
  int count = 0;
  while (lines.Next(&line)) ++count;
  EXPECT_EQ(count, 2);
  EXPECT_EQ(lines.line_number(), 11);
}

TEST(SplitTokensTest, WhitespaceAndOptionalCommas) {
  std::vector<std::string_view> tokens;
  SplitTokens(" 1\t2,3 ,, 4 ", /*split_at_commas=*/true, &tokens);
  EXPECT_EQ(tokens, (std::vector<std::string_view>{"1", "2", "3", "4"}));
  SplitTokens("1,2 3", /*split_at_commas=*/false, &tokens);
  EXPECT_EQ(tokens, (std::vector<std::string_view>{"1,2", "3"}));
}

TEST(ParseNumberTest, WholeTokenOnly) {
  EXPECT_EQ(ParseDouble("-30.125"), -30.125);
  EXPECT_EQ(ParseDouble("+2e3"), 2000.0);
  EXPECT_FALSE(ParseDouble("1.5m"));
  EXPECT_FALSE(ParseDouble(""));
  EXPECT_FALSE(ParseDouble("+"));
  EXPECT_FALSE(ParseDouble("abc"));
  EXPECT_TRUE(std::isnan(*ParseDouble("nan")));
  EXPECT_TRUE(std::isinf(*ParseDouble("1e999")));  // overflow is reported as inf, not as garbage
  EXPECT_EQ(ParseDouble("1e-999"), 0.0);
  EXPECT_EQ(ParseInteger("42"), 42);
  EXPECT_EQ(ParseInteger("-7"), -7);
  EXPECT_FALSE(ParseInteger("4.0"));
  EXPECT_FALSE(ParseInteger("99999999999999999999"));
}

TEST(QuotedTest, CutsLongTokensAndHidesBinary) {
  EXPECT_EQ(Quoted("abc"), "'abc'");
  EXPECT_EQ(Quoted(std::string_view("a\0\xff", 3)), "'a?" "?'");
  EXPECT_EQ(Quoted(std::string(50, 'x')), "'" + std::string(40, 'x') + "...'");
}

TEST(FormatNumberTest, ShortAndExact) {
  EXPECT_EQ(FormatNumber(30.0), "30");
  EXPECT_EQ(FormatNumber(-0.125), "-0.125");
}

TEST(LowercaseExtensionTest, LastDotOfTheBaseName) {
  EXPECT_EQ(LowercaseExtension("wrecks.v2/Reef.OBJ"), ".obj");
  EXPECT_EQ(LowercaseExtension("bay.png.yaml"), ".yaml");
  EXPECT_EQ(LowercaseExtension("dir.d/noext"), "");
  EXPECT_EQ(LowercaseExtension(".hidden"), "");
}

}  // namespace
}  // namespace bathyray
