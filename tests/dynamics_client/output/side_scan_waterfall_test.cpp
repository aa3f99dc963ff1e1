// The one waterfall layout and its grey levels, each equal to what its users (run
// output, datasets, console) computed before they shared it.
#include "dynamics_client/output/side_scan_waterfall.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>

#include "proto/random.h"

namespace bathyray {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(SideScanWaterfallTest, PortFarToNearThenStarboardNearToFar) {
  std::vector<int> row(6, -1);
  const int port[] = {1, 2, 3}, starboard[] = {4, 5, 6};
  FillWaterfallRow(std::span<int>(row), [&](size_t k) { return port[k]; },
                   [&](size_t k) { return starboard[k]; });
  EXPECT_EQ(row, (std::vector<int>{3, 2, 1, 4, 5, 6}));
}

TEST(SideScanWaterfallTest, ImageAppendsMappedAndBlankRows) {
  WaterfallImage<uint8_t> image(2);
  const float port[] = {10.0f, 20.0f}, starboard[] = {30.0f, 40.0f};
  image.AddPing(std::span<const float>(port), std::span<const float>(starboard),
                [](float db) { return static_cast<int>(db); });
  image.AddBlankRow();
  EXPECT_EQ(image.rows(), 2u);
  EXPECT_EQ(image.width(), 4u);
  EXPECT_EQ(image.pixels(), (std::vector<uint8_t>{20, 10, 30, 40, 0, 0, 0, 0}));
  const ImageView view = image.View();
  EXPECT_EQ(view.format, PixelFormat::kGray8);
  EXPECT_EQ(view.width, 4u);
  EXPECT_EQ(view.height, 2u);
  EXPECT_EQ(WaterfallImage<uint16_t>(1).View().format, PixelFormat::kGray16);
  const float one[] = {1.0f};
  EXPECT_THROW(image.AddPing(std::span<const float>(one), std::span<const float>(starboard),
                             [](float db) { return db; }),
               std::invalid_argument);
  EXPECT_THROW(WaterfallImage<float>(0), std::invalid_argument);
  EXPECT_THROW(WaterfallImage<float>(1u << 30), std::invalid_argument);
}

// The run output's grey level before the shared scale (output/sensor_log.cpp).
uint8_t OldRunOutputGrey(float db, double lo_db, double span_db) {
  return static_cast<uint8_t>(std::lround(std::clamp((db - lo_db) / span_db, 0.0, 1.0) * 255.0));
}

// The datasets' grey level before it (dataset/waterfall_image.cpp).
uint16_t OldDatasetGrey(float db, double min_db, double inv_span, double top) {
  if (std::isnan(db)) return 0;
  const double t = std::clamp((static_cast<double>(db) - min_db) * inv_span, 0.0, 1.0);
  return static_cast<uint16_t>(std::lround(t * top));
}

TEST(SideScanWaterfallTest, GreyScalesEqualTheFormulasTheyReplace) {
  SplitMix64 rng(3);
  const double ranges[][2] = {{10.0, 50.0}, {-60.0, 0.0}, {100.0, 190.0}, {0.0, 255.0}};
  for (const auto& range : ranges) {
    const double lo = range[0], span = range[1] - range[0];
    const DbGreyScale run(lo, span, 8, DbGreyScale::Fraction::kDivide);
    const DbGreyScale dataset8(lo, span, 8, DbGreyScale::Fraction::kTimesReciprocal);
    const DbGreyScale dataset16(lo, span, 16, DbGreyScale::Fraction::kTimesReciprocal);
    for (int i = 0; i < 20000; ++i) {
      // Levels around and beyond the range, and whole and half dB exactly.
      float db = static_cast<float>(lo - 0.2 * span + 1.4 * span * rng.NextUniform());
      if (i % 4 == 1) db = std::round(db);
      if (i % 4 == 2) db = std::round(2.0f * db) / 2.0f;
      ASSERT_EQ(run(db), OldRunOutputGrey(db, lo, span)) << db;
      ASSERT_EQ(dataset8(db), OldDatasetGrey(db, lo, 1.0 / span, 255.0)) << db;
      ASSERT_EQ(dataset16(db), OldDatasetGrey(db, lo, 1.0 / span, 65535.0)) << db;
    }
    EXPECT_EQ(run(kNaN), 0);
    EXPECT_EQ(dataset16(kNaN), 0);
    EXPECT_EQ(run(kInf), 255);
    EXPECT_EQ(dataset16(-kInf), 0);
  }
  // Why both spellings are kept: they part at exact levels.
  EXPECT_EQ(DbGreyScale(-60.0, 60.0, 8, DbGreyScale::Fraction::kDivide)(-14.0f), 196);
  EXPECT_EQ(DbGreyScale(-60.0, 60.0, 8, DbGreyScale::Fraction::kTimesReciprocal)(-14.0f), 195);
  EXPECT_THROW(DbGreyScale(0.0, 0.0, 8, DbGreyScale::Fraction::kDivide), std::invalid_argument);
  EXPECT_THROW(DbGreyScale(0.0, 1.0, 12, DbGreyScale::Fraction::kDivide), std::invalid_argument);
  EXPECT_THROW(DbGreyScale(kNaN, 1.0, 8, DbGreyScale::Fraction::kDivide), std::invalid_argument);
}

// The console's rows before LiveWaterfallRows (ui/console_model.cpp AddWaterfallRow).
struct OldConsoleRows {
  double db_lo = NAN, db_hi = NAN;
  std::vector<float> scratch;

  std::vector<uint8_t> Add(const std::vector<float>& port, const std::vector<float>& starboard,
                           int waterfall_samples) {
    const int samples = std::max(static_cast<int>(port.size()), static_cast<int>(starboard.size()));
    if (samples == 0) return {};
    const int width = std::min(samples, waterfall_samples);
    scratch.clear();
    for (float v : port) {
      if (std::isfinite(v)) scratch.push_back(v);
    }
    for (float v : starboard) {
      if (std::isfinite(v)) scratch.push_back(v);
    }
    if (!scratch.empty()) {
      const auto at = [&](double q) {
        const size_t k = static_cast<size_t>(q * static_cast<double>(scratch.size() - 1));
        std::nth_element(scratch.begin(), scratch.begin() + static_cast<long>(k), scratch.end());
        return double{scratch[k]};
      };
      const double lo = at(0.05), hi = at(0.995);
      if (std::isnan(db_lo)) {
        db_lo = lo;
        db_hi = hi;
      } else {
        db_lo += 0.1 * (lo - db_lo);
        db_hi += 0.1 * (hi - db_hi);
      }
    }
    const double span = std::max(1.0, db_hi - db_lo);
    std::vector<uint8_t> row(static_cast<size_t>(2 * width), 0);
    const auto pool = [&](const std::vector<float>& levels, int k) {
      const int n = static_cast<int>(levels.size());
      const int a = k * n / width, b = std::max(a + 1, (k + 1) * n / width);
      double best = -INFINITY;
      for (int s = a; s < b && s < n; ++s) {
        if (std::isfinite(levels[static_cast<size_t>(s)])) {
          best = std::max(best, double{levels[static_cast<size_t>(s)]});
        }
      }
      if (!std::isfinite(best)) return uint8_t{0};
      return cv::saturate_cast<uint8_t>(255.0 * (best - db_lo) / span);
    };
    for (int k = 0; k < width; ++k) {
      row[static_cast<size_t>(width - 1 - k)] = pool(port, k);
      row[static_cast<size_t>(width + k)] = pool(starboard, k);
    }
    return row;
  }
};

TEST(SideScanWaterfallTest, LiveRowsEqualTheConsoleRowsTheyReplace) {
  SplitMix64 rng(17);
  LiveWaterfallRows live;
  OldConsoleRows old;
  const int max_bins = 100;
  // Pings of several lengths (shorter and longer than the bins, channels of unequal
  // length, empty, all NaN), with NaN and infinite levels, dB on half-dB steps too.
  const int lengths[] = {256, 256, 80, 1000, 0, 333, 100, 7};
  for (int ping = 0; ping < 200; ++ping) {
    const int n = lengths[ping % 8];
    std::vector<float> port(static_cast<size_t>(n)), starboard(static_cast<size_t>(n / (ping % 3 == 0 ? 2 : 1)));
    for (std::vector<float>* channel : {&port, &starboard}) {
      for (float& v : *channel) {
        const double u = rng.NextUniform();
        v = static_cast<float>(40.0 + 30.0 * rng.NextUniform() + 5.0 * std::sin(0.1 * ping));
        if (ping % 5 == 0) v = std::round(2.0f * v) / 2.0f;
        if (u < 0.05) v = kNaN;
        if (u > 0.98) v = u > 0.99 ? kInf : -kInf;
        if (ping == 40) v = kNaN;
      }
    }
    const std::vector<uint8_t> want = old.Add(port, starboard, max_bins);
    const std::span<const uint8_t> got = live.AddPing(port, starboard, max_bins);
    ASSERT_EQ(std::vector<uint8_t>(got.begin(), got.end()), want) << "ping " << ping;
  }
}

}  // namespace
}  // namespace bathyray
