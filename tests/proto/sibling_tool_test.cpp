// Sibling tools (proto/sibling_tool.h): found on PATH, run with their output captured or
// their exit code passed through; a missing one is named with the places looked in.
#include "proto/sibling_tool.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace bathyray {
namespace {

using ::testing::HasSubstr;

TEST(SiblingToolTest, FindsToolsOnPathAndCapturesTheirOutput) {
  const std::string sh = FindSiblingTool("sh");
  ASSERT_FALSE(sh.empty());
  std::string out;
  EXPECT_EQ(RunToolCapture(sh, {"sh", "-c", "printf 'a\\0b'; exit 3"}, &out), 3);
  EXPECT_EQ(out, std::string("a\0b", 3));
  EXPECT_EQ(RunTool(sh, {"sh", "-c", "exit 7"}), 7);
  EXPECT_EQ(RunTool(sh, {"sh", "-c", "kill -TERM $$"}), 128 + 15);
}

TEST(SiblingToolTest, MissingToolIsNamedWithWhereItWasLookedFor) {
  EXPECT_EQ(FindSiblingTool("dynamics_client-no-such-tool"), "");
  try {
    RequireSiblingTool("dynamics_client-no-such-tool", "dynamics_client nothing");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("dynamics_client nothing needs the executable "
                                    "dynamics_client-no-such-tool"));
    EXPECT_THAT(e.what(), HasSubstr("PATH"));
  }
}

}  // namespace
}  // namespace bathyray
