// `dynamics_client render --sensor camera`: the image, depth and mask files it writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "dynamics_client/cmd/render_command.h"
#include "dynamics_client/sensors/default_specs.h"
#include "proto/proto_conversions.h"

namespace bathyray {
namespace {

using ::testing::HasSubstr;

RenderCommandOptions CameraOptions(const std::string& stem) {
  RenderCommandOptions options;
  options.scene_path = std::string(BATHYRAY_SOURCE_DIR) + "/terrains/flat_30m.asc";
  options.sensor = "camera";
  // 3 m above the 30 m flat seabed, level: the default camera looks straight down.
  options.pose = "100,100,27,0,0,0";
  options.out_path = ::testing::TempDir() + stem + ".png";
  return options;
}

TEST(RenderCommandCameraTest, DefaultCameraLooksStraightDown) {
  const v1::CameraSpec spec = DefaultCameraSpec();
  const Eigen::Matrix3d R_BC = ToEigen(spec.mount_body()).linear();
  EXPECT_TRUE((R_BC * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((R_BC * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(RenderCommandCameraTest, WritesImageDepthInMillimetresAndMask) {
  RenderCommandOptions options = CameraOptions("camera_png");
  options.depth_path = ::testing::TempDir() + "camera_depth.png";
  options.mask_path = ::testing::TempDir() + "camera_mask.png";
  auto connection = RenderConnection::Open("");
  RunRenderCommand(options, *connection);
  const cv::Mat image = cv::imread(options.out_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  EXPECT_EQ(image.channels(), 3);
  EXPECT_GT(cv::mean(image)[1], 5.0);  // lit by the lamps, not black
  const cv::Mat depth = cv::imread(options.depth_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16U);
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  // A flat seabed 3 m below a level camera is 3 m along the optical axis everywhere.
  EXPECT_NEAR(lo, 3000.0, 2.0);
  EXPECT_NEAR(hi, 3000.0, 2.0);
  const cv::Mat mask = cv::imread(options.mask_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_16U);
  cv::minMaxLoc(mask, &lo, &hi);
  EXPECT_EQ(hi, 0.0);  // all seabed
}

TEST(RenderCommandCameraTest, WritesJpegAndFloatTiffDepth) {
  RenderCommandOptions options = CameraOptions("camera_jpeg");
  options.out_path = ::testing::TempDir() + "camera.jpg";
  options.depth_path = ::testing::TempDir() + "camera_depth.tiff";
  auto connection = RenderConnection::Open("");
  RunRenderCommand(options, *connection);
  EXPECT_EQ(cv::imread(options.out_path).cols, 640);
  const cv::Mat depth = cv::imread(options.depth_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32F);
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_NEAR(lo, 3.0, 1e-3);
  EXPECT_NEAR(hi, 3.0, 1e-3);
}

TEST(RenderCommandCameraTest, BadFileNamesAreRejectedBeforeRendering) {
  auto connection = RenderConnection::Open("");
  RenderCommandOptions options = CameraOptions("camera_bad");
  options.out_path = ::testing::TempDir() + "camera.bmp";
  EXPECT_THAT([&] { RunRenderCommand(options, *connection); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("--out")));
  options = CameraOptions("camera_bad");
  options.depth_path = "depth.exr";
  EXPECT_THAT([&] { RunRenderCommand(options, *connection); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("--depth depth.exr")));
  options = CameraOptions("camera_bad");
  options.sensor = "echo";
  options.mask_path = "mask.png";
  EXPECT_THROW(RunRenderCommand(options, *connection), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
