// CameraLog: numbered frame files in the folder, depth and mask beside them, and a CSV
// of times, statuses and camera poses.
#include "dynamics_client/output/camera_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "proto/proto_conversions.h"
#include "proto/random.h"

namespace bathyray {
namespace {

v1::RenderResult RawFrame(double t_s, uint8_t grey) {
  v1::RenderResult r;
  v1::CameraResult* c = r.mutable_camera();
  c->set_t_s(t_s);
  c->set_encoding(v1::IMAGE_ENCODING_RAW);
  c->set_width_px(4);
  c->set_height_px(3);
  c->set_image(std::string(4 * 3 * 3, static_cast<char>(grey)));
  std::vector<float> depth(12, 2.5f);
  depth[5] = 0.0f;
  c->set_depth(std::string(reinterpret_cast<const char*>(depth.data()), depth.size() * 4));
  std::vector<uint16_t> mask(12, 0);
  mask[7] = 3;
  c->set_mask(std::string(reinterpret_cast<const char*>(mask.data()), mask.size() * 2));
  ToProto(MakeTransform({1.0, 2.0, 3.5}, Eigen::Quaterniond::Identity()), c->mutable_camera_pose_ned());
  return r;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(CameraLogTest, WritesNumberedFramesAndCsv) {
  const std::string base = ::testing::TempDir() + "camera_log_test/front";
  std::filesystem::remove_all(::testing::TempDir() + "camera_log_test");
  v1::SensorConfig config;
  config.set_name("front");
  config.mutable_camera()->set_width_px(4);
  CameraLog log(config, base);
  log.Add(RawFrame(0.5, 40));
  v1::RenderResult failed;
  failed.set_status_code(8);
  failed.mutable_camera()->set_t_s(1.0);
  log.Add(failed);
  log.Add(RawFrame(1.5, 90));
  const SensorSummary summary = log.Finish();
  EXPECT_EQ(summary.kind, "camera");
  EXPECT_EQ(summary.frames, 3u);
  EXPECT_EQ(summary.returns, 2u);
  EXPECT_EQ(summary.failed, 1u);

  EXPECT_EQ(Read(base + "/000000.rgb"), std::string(36, static_cast<char>(40)));
  EXPECT_FALSE(std::filesystem::exists(base + "/000001.rgb"));
  EXPECT_EQ(Read(base + "/000002.rgb"), std::string(36, static_cast<char>(90)));
  const cv::Mat depth = cv::imread(base + "/000002_depth.tiff", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32F);
  EXPECT_EQ(depth.at<float>(0, 0), 2.5f);
  EXPECT_EQ(depth.at<float>(1, 1), 0.0f);  // index 5 = row 1, column 1
  const cv::Mat mask = cv::imread(base + "/000002_mask.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_16U);
  EXPECT_EQ(mask.at<uint16_t>(1, 3), 3);  // index 7 = row 1, column 3

  EXPECT_EQ(Read(base + ".csv"),
            std::string(kCameraCsvHeader) + "\n" +
                "000000,0.5,0,1,2,3.5,1,0,0,0,000000.rgb\n"
                "000001,1,8,0,0,0,0,0,0,0,\n"
                "000002,1.5,0,1,2,3.5,1,0,0,0,000002.rgb\n");
}

// The depth and mask files as OpenCV's imwrite wrote them before image_codec: byte for byte.
TEST(CameraLogTest, DepthAndMaskFilesEqualTheOpenCvOnes) {
  const std::string dir = ::testing::TempDir() + "camera_log_test_opencv/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  constexpr int kWidth = 161, kHeight = 120;
  SplitMix64 rng(8);
  std::vector<float> metres(kWidth * kHeight);
  std::vector<uint16_t> ids(kWidth * kHeight);
  for (size_t i = 0; i < metres.size(); ++i) {
    // Nothing (0), ordinary ranges, whole millimetres and half ones, beyond 65.535 m.
    metres[i] = static_cast<float>(80.0 * rng.NextUniform());
    if (i % 7 == 0) metres[i] = 0.0f;
    if (i % 11 == 0) metres[i] = static_cast<float>(std::round(metres[i] * 2000.0) / 2000.0);
    ids[i] = static_cast<uint16_t>(i % 13 == 0 ? 65535 : (i / 500) % 6);
  }
  const std::string depth(reinterpret_cast<const char*>(metres.data()), metres.size() * 4);
  const std::string mask(reinterpret_cast<const char*>(ids.data()), ids.size() * 2);
  WriteDepthImage(depth, kWidth, kHeight, dir + "depth.tiff");
  WriteDepthImage(depth, kWidth, kHeight, dir + "depth.TIF");
  WriteDepthImage(depth, kWidth, kHeight, dir + "depth.png");
  WriteMaskImage(mask, kWidth, kHeight, dir + "mask.png");

  cv::Mat cv_metres(kHeight, kWidth, CV_32F, metres.data());
  ASSERT_TRUE(cv::imwrite(dir + "cv_depth.tiff", cv_metres));
  cv::Mat cv_mm(kHeight, kWidth, CV_16U);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double value = std::round(1000.0 * cv_metres.at<float>(v, u));
      cv_mm.at<uint16_t>(v, u) = static_cast<uint16_t>(std::clamp(value, 0.0, 65535.0));
    }
  }
  ASSERT_TRUE(cv::imwrite(dir + "cv_depth.png", cv_mm));
  ASSERT_TRUE(cv::imwrite(dir + "cv_mask.png", cv::Mat(kHeight, kWidth, CV_16U, ids.data())));

  EXPECT_EQ(Read(dir + "depth.tiff"), Read(dir + "cv_depth.tiff"));
  EXPECT_EQ(Read(dir + "depth.TIF"), Read(dir + "cv_depth.tiff"));
  EXPECT_EQ(Read(dir + "depth.png"), Read(dir + "cv_depth.png"));
  EXPECT_EQ(Read(dir + "mask.png"), Read(dir + "cv_mask.png"));
  EXPECT_GT(Read(dir + "mask.png").size(), 100u);
}

TEST(CameraLogTest, RejectsOtherSensorsAndShortBuffers) {
  v1::SensorConfig config;
  config.set_name("echo");
  config.mutable_echo_sounder();
  EXPECT_THROW(CameraLog(config, ::testing::TempDir() + "not_a_camera"), std::invalid_argument);
  EXPECT_THROW(WriteMaskImage(std::string(10, '\0'), 4, 3, ::testing::TempDir() + "m.png"),
               std::runtime_error);
}

}  // namespace
}  // namespace bathyray
