#include "dynamics_client/cmd/render_spec.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "dynamics_client/sensors/default_specs.h"
#include "proto/message_file.h"

namespace bathyray {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RenderSpecTest, NoFileIsTheDefault) {
  EXPECT_EQ(ResolveMultibeamSpec("").SerializeAsString(),
            DefaultMultibeamSpec().SerializeAsString());
}

TEST(RenderSpecTest, FileFieldsAreMergedOverTheDefault) {
  const std::string path = WriteFile("render_spec_sss.yaml", "samples_per_channel: 512\n");
  const v1::SideScanSpec spec = ResolveSideScanSpec(path, /*truth=*/true);
  EXPECT_EQ(spec.samples_per_channel(), 512u);
  EXPECT_EQ(spec.max_range_m(), DefaultSideScanSpec().max_range_m());
  EXPECT_TRUE(spec.ground_truth());
  EXPECT_FALSE(ResolveSideScanSpec(path, false).ground_truth());
}

TEST(RenderSpecTest, CameraLampsInTheFileReplaceTheDefaultPair) {
  ASSERT_EQ(DefaultCameraSpec().lamps_size(), 2);
  const std::string path =
      WriteFile("render_spec_camera.yaml", "lamps:\n  - {direction_body: {z: 1}}\n");
  EXPECT_EQ(ResolveCameraSpec(path).lamps_size(), 1);
  const std::string no_lamps = WriteFile("render_spec_camera2.yaml", "width_px: 64\n");
  EXPECT_EQ(ResolveCameraSpec(no_lamps).lamps_size(), 2);
}

TEST(RenderSpecTest, WrittenSpecReadsBackAsTheResolvedOne) {
  const std::string spec_path = WriteFile("render_spec_echo.yaml", "ray_count: 64\n");
  const std::string pb = ::testing::TempDir() + "render_spec_echo.pb";
  WriteResolvedSpec("echo", spec_path, false, pb);
  EXPECT_EQ(ReadFileBytes(pb), ResolveEchoSounderSpec(spec_path).SerializeAsString());
  const std::string json = ::testing::TempDir() + "render_spec_echo.json";
  WriteResolvedSpec("echo", spec_path, false, json);
  v1::EchoSounderSpec from_json;
  LoadMessageFile(json, &from_json);
  EXPECT_EQ(from_json.SerializeAsString(), ResolveEchoSounderSpec(spec_path).SerializeAsString());
}

TEST(RenderSpecTest, UnknownKindAndFieldsAreNamed) {
  try {
    WriteResolvedSpec("sonar", "", false, ::testing::TempDir() + "x.pb");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'sonar'"), std::string::npos) << e.what();
  }
  const std::string bad = WriteFile("render_spec_bad.yaml", "max_rnage_m: 5\n");
  try {
    ResolveSideScanSpec(bad, false);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("max_rnage_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bathyray
