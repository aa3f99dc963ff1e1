// Seeded sensor noise: its statistics against the requested parameters, determinism.
#include "render_server/camera/sensor_effects.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bathyray {
namespace {

TEST(SensorEffectsTest, GaussianNoiseHasTheRequestedStandardDeviation) {
  std::vector<uint8_t> rgb(3 * 100000, 128);
  ApplySensorNoise(rgb, 3, 10.0, 0.0, 42);
  double sum = 0, sum2 = 0;
  for (uint8_t v : rgb) {
    sum += v - 128.0;
    sum2 += (v - 128.0) * (v - 128.0);
  }
  const double n = static_cast<double>(rgb.size());
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Rounding to integers adds 1/12 DN^2; the standard error of the mean is 10/sqrt(n).
  EXPECT_NEAR(mean, 0.0, 4.0 * 10.0 / std::sqrt(n));
  // Standard error of the variance ~ sigma^2 sqrt(2 / n) = 0.26; the table adds < 0.3 %.
  EXPECT_NEAR(var, 100.0 + 1.0 / 12.0, 1.5);
}

TEST(SensorEffectsTest, SaltAndPepperHitsTheRequestedFraction) {
  std::vector<uint8_t> rgb(3 * 200000, 100);
  ApplySensorNoise(rgb, 3, 0.0, 0.05, 7);
  int white = 0, black = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    if (rgb[i] == 255 && rgb[i + 1] == 255 && rgb[i + 2] == 255) ++white;
    if (rgb[i] == 0 && rgb[i + 1] == 0 && rgb[i + 2] == 0) ++black;
  }
  // Binomial(200000, 0.05): mean 10000, sd 97.5; white/black split Binomial(n, 1/2).
  EXPECT_NEAR(white + black, 10000, 4 * 97.5);
  EXPECT_NEAR(white, (white + black) / 2.0, 4 * std::sqrt((white + black) / 4.0));
}

TEST(SensorEffectsTest, SameSeedSameBytesOtherSeedOtherBytes) {
  std::vector<uint8_t> a(3000, 90), b(3000, 90), c(3000, 90);
  ApplySensorNoise(a, 3, 5.0, 0.01, 1);
  ApplySensorNoise(b, 3, 5.0, 0.01, 1);
  ApplySensorNoise(c, 3, 5.0, 0.01, 2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SensorEffectsTest, NoNoiseLeavesTheImageAlone) {
  std::vector<uint8_t> a(300, 17);
  ApplySensorNoise(a, 3, 0.0, 0.0, 1);
  EXPECT_EQ(a, std::vector<uint8_t>(300, 17));
}

}  // namespace
}  // namespace bathyray
