#include "render_server/acoustic/speckle.h"

#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace bathyray {
namespace {

constexpr uint64_t kSeed = 20240611;
constexpr int kSamples = 10000;
constexpr int kBins = 20;
// 0.999 quantile of chi-square with kBins - 1 = 19 degrees of freedom.
constexpr double kChiSquare19At0999 = 43.82;

std::vector<double> RayleighSamples(uint64_t seed, double sigma, int n) {
  SplitMix64 rng(seed);
  std::vector<double> samples(n);
  for (double& r : samples) r = RayleighAmplitude(rng, sigma);
  return samples;
}

// Pearson's statistic of samples against the Rayleigh(sigma) CDF 1 - exp(-r^2 / 2 sigma^2)
// in kBins equiprobable bins.
double ChiSquareAgainstRayleigh(const std::vector<double>& samples, double sigma) {
  std::array<int, kBins> counts{};
  for (double r : samples) {
    const double cdf = 1.0 - std::exp(-r * r / (2.0 * sigma * sigma));
    counts[std::min(static_cast<int>(cdf * kBins), kBins - 1)] += 1;
  }
  const double expected = static_cast<double>(samples.size()) / kBins;
  double chi2 = 0.0;
  for (int count : counts) chi2 += (count - expected) * (count - expected) / expected;
  return chi2;
}

TEST(SpeckleTest, RayleighAmplitudesPassChiSquare) {
  const double sigma = 0.8;
  const std::vector<double> samples = RayleighSamples(kSeed, sigma, kSamples);
  const double chi2 = ChiSquareAgainstRayleigh(samples, sigma);
  EXPECT_LT(chi2, kChiSquare19At0999) << "seed " << kSeed;
  // The test has power: the same samples are far from a Rayleigh 10 % wider.
  EXPECT_GT(ChiSquareAgainstRayleigh(samples, 1.1 * sigma), 4.0 * kChiSquare19At0999) << "seed " << kSeed;
  for (double r : samples) {
    ASSERT_TRUE(std::isfinite(r));
    ASSERT_GE(r, 0.0);
  }
}

TEST(SpeckleTest, RayleighMeanMatchesTheory) {
  const double sigma = 1.7;
  const std::vector<double> samples = RayleighSamples(kSeed + 1, sigma, kSamples);
  double sum = 0.0;
  for (double r : samples) sum += r;
  const double mean = sum / kSamples;
  const double standard_error = sigma * std::sqrt((4.0 - std::numbers::pi) / 2.0 / kSamples);
  EXPECT_NEAR(mean, sigma * std::sqrt(std::numbers::pi / 2.0), 4.0 * standard_error);
}

// Exponential with unit mean: mean 1 (standard deviation 1) and mean square 2 (the square
// has variance 24 - 4 = 20), each within four standard errors.
TEST(SpeckleTest, IntensityFactorHasUnitMeanAndExponentialSpread) {
  SplitMix64 rng(kSeed);
  double sum = 0.0;
  double sum_squares = 0.0;
  double smallest = INFINITY;
  for (int i = 0; i < kSamples; ++i) {
    const double factor = SpeckleIntensityFactor(rng);
    ASSERT_TRUE(std::isfinite(factor));
    ASSERT_GE(factor, 0.0);
    sum += factor;
    sum_squares += factor * factor;
    smallest = std::min(smallest, factor);
  }
  EXPECT_NEAR(sum / kSamples, 1.0, 4.0 / std::sqrt(kSamples)) << "seed " << kSeed;
  EXPECT_NEAR(sum_squares / kSamples, 2.0, 4.0 * std::sqrt(20.0 / kSamples)) << "seed " << kSeed;
  EXPECT_LT(smallest, 0.01);
}

TEST(SpeckleTest, IntensityIsTheSquaredUnitPowerAmplitude) {
  SplitMix64 a(kSeed);
  SplitMix64 b(kSeed);
  for (int i = 0; i < 1000; ++i) {
    const double amplitude = RayleighAmplitude(a, 1.0 / std::sqrt(2.0));
    const double intensity = SpeckleIntensityFactor(b);
    EXPECT_NEAR(amplitude * amplitude, intensity, 1e-12 * std::max(1.0, intensity)) << i;
  }
}

TEST(SpeckleTest, SameSeedSameValuesAndSigmaScales) {
  SplitMix64 first(kSeed);
  SplitMix64 second(kSeed);
  SplitMix64 other(kSeed + 7);
  SplitMix64 scaled(kSeed);
  int differences = 0;
  for (int i = 0; i < 1000; ++i) {
    const double value = RayleighAmplitude(first, 2.0);
    EXPECT_EQ(value, RayleighAmplitude(second, 2.0)) << i;
    EXPECT_DOUBLE_EQ(value, 2.0 * RayleighAmplitude(scaled, 1.0)) << i;
    if (value != RayleighAmplitude(other, 2.0)) ++differences;
  }
  EXPECT_EQ(differences, 1000);

  SplitMix64 c(kSeed);
  SplitMix64 d(kSeed);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(SpeckleIntensityFactor(c), SpeckleIntensityFactor(d)) << i;
  }
}

}  // namespace
}  // namespace bathyray
