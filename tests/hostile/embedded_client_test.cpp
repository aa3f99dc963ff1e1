// The same hostile scene files through the embedded service: `dynamics_client render`
// (no --server) under the same 2 GiB address-space cap must refuse them as bad input
// (exit code 2) naming the file, never die of a signal or run away.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/hostile/hostile_inputs.h"
#include "tests/hostile/hostile_suite.h"

namespace bathyray::hostile {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

void WriteFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

struct EmbeddedCase {
  const char* name;            // for the table
  const char* file_name;       // the scene file (a bare terrain)
  const std::string* content;
  bool png;                    // needs the sidecar next to it
  const char* reason;          // what stderr must say after the file name
};

void RunEmbedded(const EmbeddedCase& c) {
  ASSERT_FALSE(Tools().dynamics_client.empty()) << "hostile_tests needs --dynamics-client PATH";
  const std::filesystem::path dir = CaseDir(std::string("embedded-") + c.file_name);
  const std::filesystem::path scene = dir / c.file_name;
  WriteFile(scene, *c.content);
  if (c.png) WriteFile(dir / (std::string(c.file_name) + ".yaml"), kSidecarYaml);
  const CommandResult result =
      RunCommand({"prlimit", "--as=" + std::to_string(kAddressSpaceCapBytes), "--", Tools().dynamics_client, "render",
                  "--scene", scene.string(), "--sensor", "echo", "--pose", "0,0,5,0,0,0", "--out",
                  (dir / "echo.json").string()},
                 dir, std::chrono::seconds(120));
  Env().Record(c.name, "exit " + std::to_string(result.exit_code), 0, result.peak_resident_bytes);
  EXPECT_FALSE(result.timed_out) << c.name;
  EXPECT_EQ(result.signal, 0) << c.name << ": killed by signal " << result.signal << "; stderr:\n" << result.err;
  EXPECT_EQ(result.exit_code, 2) << c.name << "; stderr:\n" << result.err;
  EXPECT_THAT(result.err, AllOf(HasSubstr(std::string(c.file_name) + ": "), HasSubstr(c.reason))) << c.name;
  EXPECT_LT(result.peak_resident_bytes, kAddressSpaceCapBytes) << c.name;
  EXPECT_FALSE(std::filesystem::exists(dir / "echo.json")) << c.name << ": no frame may be written";
  std::printf("hostile: %s (%.1f s): %s", c.name, result.seconds, result.err.c_str());
}

TEST(HostileEmbedded, BigPng) {
  RunEmbedded({"3a embedded big.png", "big.png", &Inputs().big_png, true, "10000 x 10000 cells need about"});
}

TEST(HostileEmbedded, ClaimedGigapixelPng) {
  RunEmbedded({"3b embedded 60000x60000 IHDR", "claim60k.png", &Inputs().claimed_60k_png, true,
               "60000 x 60000 cells need about"});
}

TEST(HostileEmbedded, AsciiHeaderOfATrillionCells) {
  RunEmbedded({"3d embedded asc 1e6 x 1e6", "huge.asc", &Inputs().huge_header_asc, false,
               "grid of 1000000 x 1000000 cells is larger than the limit of 100000000 cells"});
}

}  // namespace
}  // namespace bathyray::hostile
