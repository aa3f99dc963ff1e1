// The run output's side-scan waterfall PNG: byte for byte what the log wrote with OpenCV.
#include "dynamics_client/output/sensor_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "proto/message_file.h"
#include "proto/proto_conversions.h"
#include "proto/random.h"
#include "render_server/acoustic/scanning_sonar.h"
#include "render_server/scene/scene_builder.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

TEST(SensorLogTest, SideScanWaterfallPngEqualsTheOpenCvOne) {
  const std::string dir = ::testing::TempDir() + "sensor_log_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  constexpr int kSamples = 64;
  constexpr double kMinDb = -60.0, kMaxDb = 0.0;
  v1::SensorConfig config;
  config.set_name("sss");
  v1::SideScanSpec* spec = config.mutable_side_scan();
  spec->set_samples_per_channel(kSamples);
  spec->mutable_signal()->set_quantisation_min_db(kMinDb);
  spec->mutable_signal()->set_quantisation_max_db(kMaxDb);
  const std::unique_ptr<SensorLog> log = MakeSensorLog(config, dir + "/sss");

  // The waterfall as the log built it before (rows of 8-bit grey, black for failed or
  // short pings), written by OpenCV's imwrite with its default PNG parameters.
  std::vector<uint8_t> old_rows;
  SplitMix64 rng(21);
  for (int p = 0; p < 40; ++p) {
    v1::RenderResult frame;
    frame.set_sequence(static_cast<uint64_t>(p));
    v1::SideScanResult* ping = frame.mutable_side_scan();
    ping->set_t_s(0.1 * p);
    const int n = p == 7 ? kSamples - 1 : kSamples;  // one ping short: a black row
    if (p == 11) frame.set_status_code(14);           // one failed: a black row
    for (int k = 0; k < n && p != 11; ++k) {
      // Levels around the range, some on whole dB (where rounding is most delicate), NaN.
      float port = static_cast<float>(-70.0 + 80.0 * rng.NextUniform());
      float starboard = static_cast<float>(-70.0 + 80.0 * rng.NextUniform());
      if (k % 5 == 0) port = std::round(port);
      if (k == 3) starboard = std::numeric_limits<float>::quiet_NaN();
      ping->add_port(port);
      ping->add_starboard(starboard);
    }
    const size_t row = old_rows.size();
    old_rows.resize(row + 2 * kSamples, 0);
    if (ping->port_size() == kSamples && ping->starboard_size() == kSamples) {
      const auto grey = [&](float db) {
        return static_cast<uint8_t>(
            std::lround(std::clamp((db - kMinDb) / (kMaxDb - kMinDb), 0.0, 1.0) * 255.0));
      };
      for (int k = 0; k < kSamples; ++k) {
        old_rows[row + kSamples - 1 - k] = grey(ping->port(k));
        old_rows[row + kSamples + k] = grey(ping->starboard(k));
      }
    }
    log->Add(frame, false);
  }
  const SensorSummary summary = log->Finish();
  EXPECT_EQ(summary.frames, 40u);
  EXPECT_EQ(summary.failed, 1u);
  const cv::Mat old_image(40, 2 * kSamples, CV_8UC1, old_rows.data());
  const std::string old_path = dir + "/old_waterfall.png";
  ASSERT_TRUE(cv::imwrite(old_path, old_image));
  const std::string png = ReadFileBytes(dir + "/sss_waterfall.png");
  EXPECT_FALSE(png.empty());
  EXPECT_EQ(png, ReadFileBytes(old_path));
}

}  // namespace
}  // namespace bathyray

namespace bathyray {
namespace {

// An MSIS in a run: the vehicle moves north at v during one turn inside a wall circle of
// radius R; the log's scan image draws each head angle's ping from where the vehicle
// was, so the wall is at R ahead (the first ping) and at R - v T just left of ahead (the
// last ping of the turn): the smear. The CSV has a row per ping with its profile point.
TEST(SensorLogTest, ScanImageOfAMovingVehicleIsSmearedByTheDistanceTravelled) {
  const std::string dir = ::testing::TempDir() + "sensor_log_scan_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  constexpr double kDeg = std::numbers::pi / 180.0;
  constexpr double kRadiusM = 10.0, kSpeedMps = 0.5, kRateHz = 40.0;
  const Eigen::Vector3d p0(200.0, 200.0, 20.0);
  v1::SceneDescription description = testing::FlatScene(30.0);
  v1::SceneObject* wall = description.add_objects();
  wall->set_id(7);
  wall->mutable_mesh()->set_name("wall.off");
  wall->mutable_mesh()->set_content(testing::CylinderWallOff(kRadiusM, 20.0, 720));
  *wall->mutable_pose_ned() = MakePoseProto({p0.x(), p0.y(), 30.0}, RollPitchYaw{});
  const auto scene = BuildScene(description);

  v1::SensorConfig config;
  config.set_name("scan");
  config.set_rate_hz(kRateHz);
  v1::ScanningSonarSpec* spec = config.mutable_msis();
  *spec->mutable_mount_body() = MakePoseProto(Eigen::Vector3d::Zero(), RollPitchYaw{});
  spec->set_step_angle_rad(0.9 * kDeg);
  spec->mutable_horizontal()->set_beamwidth_rad(1.8 * kDeg);
  spec->mutable_vertical()->set_beamwidth_rad(10.0 * kDeg);
  spec->set_elevation_rays(32);
  spec->set_max_range_m(20.0);
  spec->set_range_resolution_m(0.05);
  spec->mutable_signal()->set_frequency_hz(750e3);
  spec->mutable_signal()->set_source_level_db(200.0);
  spec->mutable_signal()->set_noise_floor_db(20.0);
  const ScanningSonarParams params = MakeScanningSonarParams(*spec);
  const std::unique_ptr<SensorLog> log = MakeSensorLog(config, dir + "/scan");
  ImagingScratch scratch;
  for (uint64_t ping = 0; ping < 400; ++ping) {
    const double t_s = static_cast<double>(ping) / kRateHz;
    v1::RenderResult frame;
    frame.set_sequence(ping);
    RenderScanningSonar(*scene,
                        MakeTransform(p0 + Eigen::Vector3d(kSpeedMps * t_s, 0.0, 0.0),
                                      Eigen::Quaterniond::Identity()),
                        params, ping, 1, t_s, &scratch, frame.mutable_scanning_sonar());
    log->Add(frame, false);
  }
  const SensorSummary summary = log->Finish();
  EXPECT_EQ(summary.kind, "msis");
  EXPECT_EQ(summary.frames, 400u);
  EXPECT_EQ(summary.returns, 400u);
  // Astern at ping 200 the vehicle had moved 2.5 m away from that side of the wall.
  EXPECT_NEAR(summary.max_range_m, kRadiusM + kSpeedMps * 200 / kRateHz, 0.1);
  EXPECT_NEAR(summary.min_range_m, kRadiusM - kSpeedMps * 399 / kRateHz, 0.1);

  const cv::Mat disc = cv::imread(dir + "/scan.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(disc.type(), CV_8UC1);
  ASSERT_EQ(disc.cols, 1024);
  const double px_per_m = 512.0 / 20.0;
  // Brightest pixel along a head angle (0 up, clockwise), and its range.
  const auto wall_range_m = [&](double angle_rad) {
    int best = -1;
    double best_m = 0.0;
    for (double r_m = 1.0; r_m < 19.5; r_m += 0.5 / px_per_m) {
      const int x = static_cast<int>(512.0 + r_m * px_per_m * std::sin(angle_rad));
      const int y = static_cast<int>(512.0 - r_m * px_per_m * std::cos(angle_rad));
      if (disc.at<uint8_t>(y, x) > best) {
        best = disc.at<uint8_t>(y, x);
        best_m = r_m;
      }
    }
    EXPECT_GT(best, 40) << angle_rad;
    return best_m;
  };
  EXPECT_NEAR(wall_range_m(0.2 * kDeg), kRadiusM, 0.1);  // ping 0, at p0
  const double travelled_m = kSpeedMps * 399 / kRateHz;  // ping 399, 0.9 deg left of ahead
  EXPECT_NEAR(wall_range_m(-0.9 * kDeg), kRadiusM - travelled_m, 0.1);
  // Abeam (ping 100) the vehicle had moved 1.25 m north of the wall's centre.
  EXPECT_NEAR(wall_range_m(90.0 * kDeg), std::sqrt(kRadiusM * kRadiusM - 1.25 * 1.25), 0.1);

  const std::string csv = ReadFileBytes(dir + "/scan.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), kScanCsvHeader);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 401);
}

}  // namespace
}  // namespace bathyray
