#include "dynamics_client/dataset/waterfall_image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "dynamics_client/dataset/npy_file.h"
#include "proto/message_file.h"
#include "proto/random.h"

namespace bathyray {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "waterfall_image_test_" + name;
}

std::vector<float> Ramp(uint32_t n, float scale) {
  std::vector<float> v(n);
  for (uint32_t k = 0; k < n; ++k) v[k] = scale * static_cast<float>(k);
  return v;
}

std::vector<uint16_t> IdRamp(uint32_t n, uint16_t base) {
  std::vector<uint16_t> v(n);
  for (uint32_t k = 0; k < n; ++k) v[k] = static_cast<uint16_t>(base + k);
  return v;
}

// A waterfall of random levels in [-10, 70] dB and ids, rows x 2 samples.
WaterfallBuilder RandomWaterfall(uint64_t seed, uint32_t samples, uint32_t rows) {
  SplitMix64 rng(seed);
  WaterfallBuilder builder(samples);
  std::vector<float> port(samples), starboard(samples);
  std::vector<uint16_t> port_ids(samples), starboard_ids(samples);
  for (uint32_t r = 0; r < rows; ++r) {
    for (uint32_t k = 0; k < samples; ++k) {
      port[k] = static_cast<float>(-10.0 + 80.0 * rng.NextUniform());
      starboard[k] = static_cast<float>(-10.0 + 80.0 * rng.NextUniform());
      port_ids[k] = static_cast<uint16_t>(rng.NextU64());
      starboard_ids[k] = static_cast<uint16_t>(rng.NextU64());
    }
    builder.AddPing(port, starboard, port_ids, starboard_ids);
  }
  return builder;
}

TEST(WaterfallImageTest, PortIsReversedStarboardInOrderSampleZeroAtTheCentre) {
  const uint32_t samples = 5;
  WaterfallBuilder builder(samples);
  builder.AddPing(Ramp(samples, 1.0f), Ramp(samples, 1.0f), IdRamp(samples, 10),
                  IdRamp(samples, 20));
  builder.AddPing(Ramp(samples, 2.0f), Ramp(samples, -1.0f), IdRamp(samples, 30),
                  IdRamp(samples, 40));
  EXPECT_EQ(builder.rows(), 2u);
  EXPECT_EQ(builder.width(), 10u);
  // Row 0 = first ping: port far range (4) at column 0, both samples 0 at columns 4 and 5.
  EXPECT_EQ(builder.db(), (std::vector<float>{4, 3, 2, 1, 0, 0,     1,  2,  3,  4,  //
                                              8, 6, 4, 2, 0, -0.0f, -1, -2, -3, -4}));
  EXPECT_EQ(builder.db()[samples - 1], 0.0f);
  EXPECT_EQ(builder.db()[samples], 0.0f);
  EXPECT_EQ(builder.ids(), (std::vector<uint16_t>{14, 13, 12, 11, 10, 20, 21, 22, 23, 24,  //
                                                  34, 33, 32, 31, 30, 40, 41, 42, 43, 44}));
}

TEST(WaterfallImageTest, QuantisationAtMinMaxMid) {
  EXPECT_EQ(QuantiseDb(10.0f, 10.0, 50.0, 8), 0);
  EXPECT_EQ(QuantiseDb(50.0f, 10.0, 50.0, 8), 255);
  EXPECT_EQ(QuantiseDb(30.0f, 10.0, 50.0, 8), 128);  // 127.5 rounds half away from zero
  EXPECT_EQ(QuantiseDb(10.0f, 10.0, 50.0, 16), 0);
  EXPECT_EQ(QuantiseDb(50.0f, 10.0, 50.0, 16), 65535);
  EXPECT_EQ(QuantiseDb(30.0f, 10.0, 50.0, 16), 32768);
  // Clamped outside the range; NaN and -inf are the floor, +inf the top.
  EXPECT_EQ(QuantiseDb(-100.0f, 10.0, 50.0, 8), 0);
  EXPECT_EQ(QuantiseDb(1e30f, 10.0, 50.0, 16), 65535);
  EXPECT_EQ(QuantiseDb(std::numeric_limits<float>::quiet_NaN(), 10.0, 50.0, 16), 0);
  EXPECT_EQ(QuantiseDb(-std::numeric_limits<float>::infinity(), 10.0, 50.0, 8), 0);
  EXPECT_EQ(QuantiseDb(std::numeric_limits<float>::infinity(), 10.0, 50.0, 8), 255);
  // Linear in dB: one 8-bit step is (max - min) / 255.
  EXPECT_EQ(QuantiseDb(10.0f + 40.0f * 100.0f / 255.0f, 10.0, 50.0, 8), 100);
  EXPECT_EQ(QuantiseDb(10.0f + 40.0f * 100.4f / 255.0f, 10.0, 50.0, 8), 100);
  EXPECT_EQ(QuantiseDb(10.0f + 40.0f * 100.6f / 255.0f, 10.0, 50.0, 8), 101);
  EXPECT_THROW(QuantiseDb(0.0f, 10.0, 10.0, 8), std::invalid_argument);
  EXPECT_THROW(QuantiseDb(0.0f, 0.0, 1.0, 12), std::invalid_argument);
  EXPECT_THROW(QuantiseDb(0.0f, -std::numeric_limits<double>::infinity(), 1.0, 8),
               std::invalid_argument);
}

TEST(WaterfallImageTest, PngsReadBackAsTheQuantisedLevelsAndTheIds) {
  const WaterfallBuilder builder = RandomWaterfall(5, 33, 17);
  for (const int bits : {8, 16}) {
    const std::string path = TempPath("grey" + std::to_string(bits) + ".png");
    builder.WritePng(path, bits, 0.0, 60.0);
    const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(image.rows, 17);
    ASSERT_EQ(image.cols, 66);
    ASSERT_EQ(image.type(), bits == 8 ? CV_8UC1 : CV_16UC1);
    for (int r = 0; r < image.rows; ++r) {
      for (int c = 0; c < image.cols; ++c) {
        const uint16_t want = QuantiseDb(
            builder.db()[static_cast<size_t>(r) * 66 + static_cast<size_t>(c)], 0.0, 60.0, bits);
        const uint16_t got = bits == 8 ? image.at<uint8_t>(r, c) : image.at<uint16_t>(r, c);
        ASSERT_EQ(got, want) << bits << " bits, pixel " << r << "," << c;
      }
    }
  }
  const std::string mask_path = TempPath("mask.png");
  builder.WriteMaskPng(mask_path);
  const cv::Mat mask = cv::imread(mask_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_16UC1);
  ASSERT_TRUE(mask.isContinuous());
  ASSERT_EQ(mask.total(), builder.ids().size());
  EXPECT_EQ(std::memcmp(mask.ptr<uint16_t>(0), builder.ids().data(), builder.ids().size() * 2), 0);

  const std::string npy_path = TempPath("db.npy");
  builder.WriteDbNpy(npy_path);
  const NpyFloat32Array npy = ReadNpyFloat32(npy_path);
  EXPECT_EQ(npy.rows, 17u);
  EXPECT_EQ(npy.cols, 66u);
  EXPECT_EQ(npy.data, builder.db());
}

TEST(WaterfallImageTest, SameInputGivesIdenticalPngBytes) {
  for (const int bits : {8, 16}) {
    const std::string a = TempPath("same_a.png"), b = TempPath("same_b.png"),
                      c = TempPath("other.png");
    RandomWaterfall(9, 64, 40).WritePng(a, bits, -5.0, 65.0);
    RandomWaterfall(9, 64, 40).WritePng(b, bits, -5.0, 65.0);
    RandomWaterfall(10, 64, 40).WritePng(c, bits, -5.0, 65.0);
    EXPECT_EQ(ReadFileBytes(a), ReadFileBytes(b));
    EXPECT_NE(ReadFileBytes(a), ReadFileBytes(c));
  }
  const std::string a = TempPath("mask_a.png"), b = TempPath("mask_b.png");
  RandomWaterfall(9, 64, 40).WriteMaskPng(a);
  RandomWaterfall(9, 64, 40).WriteMaskPng(b);
  EXPECT_EQ(ReadFileBytes(a), ReadFileBytes(b));
}

// The files as they were written with OpenCV (zlib level 6, default strategy) from the
// formula the datasets always used: byte for byte.
TEST(WaterfallImageTest, PngsEqualTheOpenCvOnes) {
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY,
                                   cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  const auto old_grey = [](float db, double min_db, double max_db, double top) -> uint16_t {
    if (std::isnan(db)) return 0;
    const double t = std::clamp((static_cast<double>(db) - min_db) * (1.0 / (max_db - min_db)), 0.0, 1.0);
    return static_cast<uint16_t>(std::lround(t * top));
  };
  const WaterfallBuilder builder = RandomWaterfall(31, 100, 50);
  const int rows = 50, cols = 200;
  for (const int bits : {8, 16}) {
    cv::Mat image(rows, cols, bits == 8 ? CV_8UC1 : CV_16UC1);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const uint16_t q = old_grey(builder.db()[static_cast<size_t>(r * cols + c)], 0.0, 60.0,
                                    bits == 8 ? 255.0 : 65535.0);
        if (bits == 8) {
          image.at<uint8_t>(r, c) = static_cast<uint8_t>(q);
        } else {
          image.at<uint16_t>(r, c) = q;
        }
      }
    }
    const std::string ours = TempPath("ours.png"), theirs = TempPath("opencv.png");
    ASSERT_TRUE(cv::imwrite(theirs, image, params));
    builder.WritePng(ours, bits, 0.0, 60.0);
    EXPECT_EQ(ReadFileBytes(ours), ReadFileBytes(theirs)) << bits << " bits";
  }
  const std::string ours = TempPath("ours_mask.png"), theirs = TempPath("opencv_mask.png");
  ASSERT_TRUE(cv::imwrite(theirs,
                          cv::Mat(rows, cols, CV_16UC1, const_cast<uint16_t*>(builder.ids().data())),
                          params));
  builder.WriteMaskPng(ours);
  EXPECT_EQ(ReadFileBytes(ours), ReadFileBytes(theirs));

  // The multibeam water column: rows = bins, columns = beams.
  const uint32_t beams = 32, bins = 90;
  SplitMix64 rng(4);
  std::vector<float> db(beams * bins);
  for (float& v : db) v = static_cast<float>(rng.NextUniform() * 80.0 - 10.0);
  cv::Mat column(static_cast<int>(bins), static_cast<int>(beams), CV_8UC1);
  for (uint32_t bin = 0; bin < bins; ++bin) {
    for (uint32_t beam = 0; beam < beams; ++beam) {
      column.at<uint8_t>(static_cast<int>(bin), static_cast<int>(beam)) =
          static_cast<uint8_t>(old_grey(db[beam * bins + bin], 0.0, 60.0, 255.0));
    }
  }
  ASSERT_TRUE(cv::imwrite(theirs, column, params));
  WriteWaterColumnPng(ours, beams, bins, db, 0.0, 60.0);
  EXPECT_EQ(ReadFileBytes(ours), ReadFileBytes(theirs));
}

TEST(WaterfallImageTest, WaterColumnRowsAreRangeBinsColumnsAreBeams) {
  const uint32_t beams = 3, bins = 4;
  std::vector<float> db(beams * bins);
  for (uint32_t beam = 0; beam < beams; ++beam) {
    for (uint32_t bin = 0; bin < bins; ++bin)
      db[beam * bins + bin] = static_cast<float>(10 * beam + bin);
  }
  const std::string path = TempPath("water_column.png");
  WriteWaterColumnPng(path, beams, bins, db, 0.0, 255.0);  // q = dB exactly
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.rows, 4);
  ASSERT_EQ(image.cols, 3);
  ASSERT_EQ(image.type(), CV_8UC1);
  for (int bin = 0; bin < 4; ++bin) {
    for (int beam = 0; beam < 3; ++beam) EXPECT_EQ(image.at<uint8_t>(bin, beam), 10 * beam + bin);
  }
  WriteWaterColumnPng(path, beams, bins, db, 0.0, 255.0, 16);
  EXPECT_EQ(cv::imread(path, cv::IMREAD_UNCHANGED).at<uint16_t>(3, 2),
            QuantiseDb(23.0f, 0.0, 255.0, 16));
  EXPECT_THROW(WriteWaterColumnPng(path, beams, bins + 1, db, 0.0, 255.0), std::invalid_argument);
  EXPECT_THROW(WriteWaterColumnPng(path, beams, bins, db, 5.0, 5.0), std::invalid_argument);
}

TEST(WaterfallImageTest, BadInputIsRejected) {
  EXPECT_THROW(WaterfallBuilder(0), std::invalid_argument);
  WaterfallBuilder builder(4);
  const std::vector<float> four(4, 1.0f), three(3, 1.0f);
  const std::vector<uint16_t> ids4(4, 0), ids3(3, 0);
  EXPECT_THROW(builder.AddPing(three, four, ids4, ids4), std::invalid_argument);
  EXPECT_THROW(builder.AddPing(four, four, ids4, ids3), std::invalid_argument);
  EXPECT_EQ(builder.rows(), 0u);
  EXPECT_THROW(builder.WritePng(TempPath("empty.png"), 8, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(builder.WriteMaskPng(TempPath("empty_mask.png")), std::invalid_argument);
  builder.AddPing(four, four, ids4, ids4);
  EXPECT_THROW(builder.WritePng(TempPath("bits.png"), 12, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(builder.WritePng("/nonexistent_dir/w.png", 8, 0.0, 1.0), std::runtime_error);
}

}  // namespace
}  // namespace bathyray
