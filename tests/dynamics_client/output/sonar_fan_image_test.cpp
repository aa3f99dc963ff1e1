#include "dynamics_client/output/sonar_fan_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace bathyray {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A fan of 3 beams over 60 deg, 10 bins of 1 m; one bright cell: beam 2 (+30 deg), bin 5.
TEST(SonarFanImageTest, ABrightCellIsDrawnAtItsRangeAndBearing) {
  std::vector<float> levels(3 * 10, 40.0f);
  levels[2 * 10 + 5] = 200.0f;
  PolarImage image{-30.0 * kDeg, 30.0 * kDeg, 3, 10, 1.0, levels};
  FanStyle style;
  style.range_px = 100;
  const FanPicture fan = DrawFan(image, style);
  // Width: sin(45 deg) of the range each side (the outer beams reach +-45 deg).
  EXPECT_EQ(fan.height, 100u);
  EXPECT_EQ(fan.width, 2u * static_cast<uint32_t>(std::ceil(std::sin(45.0 * kDeg) * 100)));
  const double apex_x = fan.width / 2.0;
  const auto at = [&](double range_m, double bearing_rad) {
    const double x = apex_x + range_m * 10.0 * std::sin(bearing_rad);
    const double y = 100.0 - range_m * 10.0 * std::cos(bearing_rad);
    return fan.grey[static_cast<size_t>(y) * fan.width + static_cast<size_t>(x)];
  };
  EXPECT_EQ(at(5.5, 30.0 * kDeg), 255);
  EXPECT_EQ(at(5.5, -30.0 * kDeg), 0);   // 40 dB is the bottom of the grey scale
  EXPECT_EQ(at(7.5, 30.0 * kDeg), 0);
  EXPECT_EQ(at(5.5, 60.0 * kDeg), 0);    // outside the fan
  EXPECT_EQ(fan.grey[0], 0);             // beyond the last bin
}

TEST(SonarFanImageTest, RangeRingsAreWhite) {
  std::vector<float> levels(3 * 10, 40.0f);
  PolarImage image{-30.0 * kDeg, 30.0 * kDeg, 3, 10, 1.0, levels};
  FanStyle style;
  style.range_px = 100;
  style.ring_spacing_m = 4.03;  // off the 0.1 m pixel grid, so each ring is one pixel thick
  const FanPicture fan = DrawFan(image, style);
  const size_t x = fan.width / 2;
  int white = 0;
  for (uint32_t y = 0; y < fan.height; ++y) white += fan.grey[y * fan.width + x] == 255;
  EXPECT_EQ(white, 2);  // 4.03 m and 8.06 m on the centre line
  EXPECT_EQ(fan.grey[59 * fan.width + x], 255);
  EXPECT_EQ(fan.grey[19 * fan.width + x], 255);
}

// The scan: a ping at head angle 90 deg (starboard) lands right of the centre; rows never
// filled stay black; a ping another turn later at the same angle replaces it.
TEST(SonarFanImageTest, ScanImageDrawsEachHeadAngleHeadCentred) {
  ScanImage scan(0.0, 90.0 * kDeg, 4, 1.0);
  std::vector<float> ping(4, 40.0f);
  ping[2] = 200.0f;
  EXPECT_TRUE(scan.AddPing(90.0 * kDeg, ping));
  EXPECT_FALSE(scan.AddPing(0.0, std::vector<float>(3, 0.0f)));
  FanStyle style;
  style.range_px = 40;
  FanPicture disc = DrawScan(scan.View(), style);
  ASSERT_EQ(disc.width, 80u);
  ASSERT_EQ(disc.height, 80u);
  EXPECT_EQ(disc.grey[40 * 80 + 40 + 25], 255);  // 2.5 m to starboard
  EXPECT_EQ(disc.grey[(40 - 25) * 80 + 40], 0);   // ahead: never pinged
  ping[2] = 40.0f;
  EXPECT_TRUE(scan.AddPing(90.0 * kDeg + 2 * std::numbers::pi, ping));
  disc = DrawScan(scan.View(), style);
  EXPECT_EQ(disc.grey[40 * 80 + 40 + 25], 0);
  EXPECT_EQ(scan.pings(), 2u);
}

// 0.9 deg written as 0.015707963 rad is a hair short: still 400 rows, none left empty.
TEST(SonarFanImageTest, AStepWrittenWithFewDigitsGivesTheWholeNumberOfRows) {
  EXPECT_EQ(ScanImage(0.0, 0.015707963, 4, 1.0).View().rows, 400u);
  EXPECT_EQ(ScanImage(0.0, 0.0157, 4, 1.0).View().rows, 401u);
}

TEST(SonarFanImageTest, BadImagesAreRefused) {
  std::vector<float> levels(5, 0.0f);
  EXPECT_THROW(DrawFan(PolarImage{0.0, 0.1, 3, 10, 1.0, levels}, FanStyle{}), std::invalid_argument);
  std::vector<float> wide(3 * 2, 0.0f);
  EXPECT_THROW(DrawFan(PolarImage{-2.0, 2.0, 3, 2, 1.0, wide}, FanStyle{}), std::invalid_argument);
  EXPECT_THROW(ScanImage(0.0, 0.0, 4, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
