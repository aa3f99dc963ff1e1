// The run output's side-scan waterfall PNG: byte for byte what the log wrote with OpenCV.
#include "dynamics_client/output/sensor_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "proto/message_file.h"
#include "proto/random.h"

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
