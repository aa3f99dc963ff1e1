#include "dynamics_client/cmd/scene_bundle_command.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "dynamics_client/mission/scene_file.h"
#include "proto/message_file.h"
#include "proto/scene_upload.h"

namespace bathyray {
namespace {

TEST(SceneBundleCommandTest, BundleIsTheSceneWithItsFilesAndItsId) {
  const std::string scene_path = std::string(BATHYRAY_SOURCE_DIR) + "/terrains/sample_bay_scene.yaml";
  const std::string out = ::testing::TempDir() + "scene_bundle_test.pb";
  const SceneBundleFile written = WriteSceneBundle(scene_path, out);
  v1::SceneDescription bundle;
  ASSERT_TRUE(bundle.ParseFromString(ReadFileBytes(out)));
  EXPECT_EQ(written.bytes, ReadFileBytes(out).size());
  EXPECT_EQ(FindFileWithoutContent(bundle), "");
  EXPECT_EQ(written.scene_id, ComputeSceneId(bundle));
  EXPECT_EQ(written.scene_id, ComputeSceneId(LoadSceneFile(scene_path)));
  EXPECT_GT(bundle.objects_size(), 0);
}

TEST(SceneBundleCommandTest, MissingSceneIsNamed) {
  try {
    WriteSceneBundle("no_such_scene.yaml", ::testing::TempDir() + "none.pb");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bathyray
