// Determinism across threads and start-up errors of broken shaders.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/render_server/camera/camera_test_util.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

v1::CameraSpec NoisySpec() {
  v1::CameraSpec spec = testing::SmallCameraSpec(testing::ForwardLookingR_BC(), 160, 120);
  spec.set_want_depth(true);
  spec.set_want_mask(true);
  spec.set_encoding(v1::IMAGE_ENCODING_PNG);
  spec.mutable_noise()->set_gaussian_stddev_dn(3.0);
  spec.mutable_noise()->set_salt_pepper_fraction(0.01);
  spec.mutable_distortion()->set_k1(-0.1);
  v1::CameraLamp* lamp = spec.add_lamps();
  lamp->mutable_position_body_m()->set_y(0.3);
  lamp->mutable_direction_body()->set_x(1.0);
  lamp->set_cone_half_angle_rad(0.6);
  lamp->set_intensity(20.0);
  return spec;
}

RigidTransform PoseOf(int i) {
  return MakeTransform({190.0 + i, 195.0 + 0.5 * i, 26.0}, QuaternionFromRollPitchYaw({0.1 * i, -0.3, 0.4 + 0.2 * i}));
}

TEST(CameraConcurrencyTest, TwoThreadsGiveTheSameBytesAsOne) {
  const auto scene = BuildScene(testing::FlatSceneWithBox(30.0, 200.0, 200.0, 2.0, 1.5, 1.0));
  const v1::CameraSpec spec = NoisySpec();
  constexpr int kFrames = 6;
  std::vector<std::string> sequential(kFrames), parallel(kFrames);
  for (int i = 0; i < kFrames; ++i) {
    sequential[i] = testing::RenderFrame(*scene, PoseOf(i), spec, 100 + i).SerializeAsString();
  }
  auto worker = [&](int first) {
    for (int i = first; i < kFrames; i += 2) {
      parallel[i] = testing::RenderFrame(*scene, PoseOf(i), spec, 100 + i).SerializeAsString();
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(parallel[i], sequential[i]) << "frame " << i;
  }
  EXPECT_NE(sequential[0], sequential[1]);
}

class BrokenShaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("bathyray_shaders_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::copy(DefaultShadersDir(), dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(BrokenShaderTest, CompileErrorNamesFileAndLine) {
  // Replace line 5 of water.frag's body with something that does not compile.
  std::ifstream in(dir_ / "water.frag");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  size_t main_line = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("void main()", 0) == 0) main_line = i;
  }
  ASSERT_GT(main_line, 0u);
  lines.insert(lines.begin() + static_cast<long>(main_line) + 1, "  float broken = undefined_symbol;");
  {
    std::ofstream out(dir_ / "water.frag");
    for (const auto& line : lines) out << line << "\n";
  }
  const std::string expected = (dir_ / "water.frag").string() + ":" + std::to_string(main_line + 2) + ":";
  try {
    CameraContextPool pool(LoadShaderSources(dir_), 1);
    FAIL() << "a broken shader was accepted";
  } catch (const ShaderError& e) {
    EXPECT_THAT(e.what(), HasSubstr(expected));
    EXPECT_THAT(e.what(), HasSubstr("undefined_symbol"));
  }
}

TEST_F(BrokenShaderTest, MissingFileIsNamed) {
  std::filesystem::remove(dir_ / "bare.vert");
  try {
    (void)LoadShaderSources(dir_);
    FAIL() << "a missing shader was accepted";
  } catch (const ShaderError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "bare.vert").string()));
  }
}

TEST(ShaderLogTest, MesaLinesBecomeFileLineColumn) {
  EXPECT_EQ(FormatShaderLog("0:12(7): error: `x' undeclared\n", "s/a.frag"),
            "s/a.frag:12:7: error: `x' undeclared\n");
  EXPECT_EQ(FormatShaderLog("some other text", "b.vert"), "b.vert: some other text\n");
}

}  // namespace
}  // namespace bathyray
