// NEPTUNE's file language as the seed prints it, and its malformed variants.
#include "dynamics_client/import/neptune_text.h"

#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bathyray {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  try {
    (void)ParseNeptuneText(text, "X.UUV");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(NeptuneTextTest, ValuesNamedBlocksAndAnonymousValues) {
  const auto entries = ParseNeptuneText(
      "scale <0.0030>\nsensor <downward><\n  x_max <10.0>\n  position <0.5 0.25 0.5 0.0 -90.0 0.0>\n>\n"
      "world<\n  <water_tank.wrl>\n  scale <2.0>\n>\n",
      "X");
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].key, "scale");
  EXPECT_EQ(entries[0].line, 1);
  EXPECT_DOUBLE_EQ(NeptuneNumber(entries[0], "X"), 0.003);
  EXPECT_EQ(entries[1].key, "sensor");
  EXPECT_TRUE(entries[1].has_block);
  EXPECT_EQ(NeptuneWord(entries[1], "X"), "downward");
  ASSERT_EQ(entries[1].block.size(), 2u);
  EXPECT_EQ(entries[1].block[1].line, 4);
  EXPECT_EQ(NeptuneNumbers(entries[1].block[1], 6, "X")[4], -90.0);
  EXPECT_EQ(entries[2].key, "world");
  ASSERT_EQ(entries[2].block.size(), 2u);
  EXPECT_EQ(entries[2].block[0].key, "");
  EXPECT_EQ(NeptuneWord(entries[2].block[0], "X"), "water_tank.wrl");
}

TEST(NeptuneTextTest, MatrixWithItsFirstRowClosedEarlyAndSeveralEntriesOnALine) {
  std::string text = "Mf <1 0 0 0 0 0>\n";
  for (int r = 1; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      if (c > 0) text += ' ';
      text += r == c ? '2' : '0';
    }
    text += r == 5 ? ">\n" : "\n";
  }
  text += "motor <m><\nCTf <0.1> CTb <0.2>\n>\n";
  const auto entries = ParseNeptuneText(text, "X");
  ASSERT_EQ(entries.size(), 2u);
  const std::vector<double> m = NeptuneNumbers(entries[0], 36, "X");
  EXPECT_EQ(m[0], 1.0);
  EXPECT_EQ(m[7], 2.0);
  EXPECT_EQ(m[35], 2.0);
  ASSERT_EQ(entries[1].block.size(), 2u);
  EXPECT_EQ(entries[1].block[1].key, "CTb");
  EXPECT_EQ(entries[1].block[1].line, 8);
}

TEST(NeptuneTextTest, MalformedTextNamesFileAndLine) {
  EXPECT_THAT(ErrorOf("scale <1.0>\nx_max <10.0\nbeta <0.3>\n"), HasSubstr("X.UUV:2: missing '>'"));
  EXPECT_THAT(ErrorOf("sensor <a><\n x_max <1>\n"), HasSubstr("X.UUV:1: the block opened here is not closed"));
  EXPECT_THAT(ErrorOf("scale <1>\n>\n"), HasSubstr("X.UUV:2: stray '>'"));
  EXPECT_THAT(ErrorOf("Mf <1 2 3>\n4 5 6\nb <1>\n"), HasSubstr("X.UUV:2: 'Mf': rows continuing"));
  const auto entries = ParseNeptuneText("\n\nx_max <1O.0>\n", "X.UUV");
  try {
    (void)NeptuneNumber(entries[0], "X.UUV");
    FAIL() << "a bad number was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("X.UUV:3: x_max: '1O.0' is not a number"));
  }
  try {
    CheckNeptuneKey(entries[0], {"scale", "radius"}, "a .UUV file", "X.UUV");
    FAIL() << "an unknown key was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("X.UUV:3: unknown key 'x_max' in a .UUV file (known: scale, radius)"));
  }
}

}  // namespace
}  // namespace bathyray
